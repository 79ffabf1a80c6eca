// configs/sim.json's reader (src/sea/io/plant_config_json.hpp) on any text. Properties: no crash or
// uncaught exception; an error is one line naming the origin; an accepted plant passes the plant layer's
// own validate() (so the virtual SEA never starts from a config it would reject), and its device limits
// are not negative.
#include <string>

#include "fuzz_check.hpp"
#include "sea/io/plant_config_json.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t n) {
  const std::string text(reinterpret_cast<const char*>(data), n);
  auto c = sea::io::parse_sim_config(text, "fuzz.json");
  if (!c) {
    FUZZ_CHECK(c.error().message.rfind("fuzz.json", 0) == 0, "error does not name the origin");
    FUZZ_CHECK(c.error().message.find('\n') == std::string::npos, "error message is not one line");
    return 0;
  }
  FUZZ_CHECK(c->plant.validate().has_value(), "accepted a plant the plant layer refuses");
  FUZZ_CHECK(
      c->device.u_max >= 0 && c->device.y_max >= 0 && c->device.watchdog_ms >= 0 && c->device.max_sample_rate_hz >= 0,
      "negative device limit accepted");
  return 0;
}
