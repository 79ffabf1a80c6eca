// configs/design.json's reader (src/sea/io/design_config_json.hpp) on any text. Properties: no crash or
// uncaught exception; an error is one line naming the origin; an accepted config has at least one
// prediction scenario (the default one sea-design stores in controller.json).
#include <string>

#include "fuzz_check.hpp"
#include "sea/io/design_config_json.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t n) {
  const std::string text(reinterpret_cast<const char*>(data), n);
  auto c = sea::io::parse_design_config(text, "fuzz.json");
  if (!c) {
    FUZZ_CHECK(c.error().message.rfind("fuzz.json", 0) == 0, "error does not name the origin");
    FUZZ_CHECK(c.error().message.find('\n') == std::string::npos, "error message is not one line");
    return 0;
  }
  FUZZ_CHECK(!c->scenarios.empty(), "accepted a config without a scenario");
  return 0;
}
