// sea-fw-plant-config, the firmware's build helper (apps/fw-plant-config/): the plant-in-the-loop constants come
// from a sim.json through the host's reader, and a config the firmware's float plant cannot simulate stops the
// build with one line naming the file and the key, leaving an existing header as it was.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "sea/io/input_file.hpp"
#include "support/process.hpp"

namespace {

using sea::test::run;
using sea::test::temp_dir;

std::string helper() { return std::string(SEA_BINARY_DIR) + "/apps/fw-plant-config/sea-fw-plant-config"; }

std::string write(const std::string& name, const std::string& text) {
  const std::string path = temp_dir() + "/" + name;
  std::ofstream(path) << text;
  return path;
}

std::string read(const std::string& path) {
  auto text = sea::io::read_file(path);
  return text ? *text : "(" + text.error().message + ")";
}

TEST(SeaFwPlantConfig, WritesTheConstantsOfTheShippedSimJsonWithSeaSimsDeviceLimits) {
  const std::string out = temp_dir() + "/plant_config.hpp";
  const auto r = run(helper(), {"configs/sim.json", "--seed", "7", "-o", out});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string h = read(out);
  EXPECT_NE(h.find("DisturbanceKind::kStep, 200, 1, 0, 0, 0.01, false"), std::string::npos) << h;
  EXPECT_NE(h.find("    7u};"), std::string::npos) << h;
  // configs/sim.json's "device" block: u_max 800, y_max 9 (over the virtual SEA's 1000 and half the ADC span).
  EXPECT_NE(h.find("kSimDeviceUMax = 800.000000f;"), std::string::npos) << h;
  EXPECT_NE(h.find("kSimDeviceYMax = 9.00000000f;"), std::string::npos) << h;
}

TEST(SeaFwPlantConfig, RefusesByKeyWhatTheFloatPlantCannotSimulateAndKeepsTheOldHeader) {
  struct Case {
    const char* name;
    const char* json;
    const char* expected;
  };
  const std::vector<Case> cases = {
      {"friction", R"({"actuator": {"coulomb_friction_n": 2}})",
       "key 'actuator.friction' (or 'actuator.coulomb_friction_n'): the firmware's float plant has no friction "
       "model (expected none, got Coulomb 2 / 2, stiction 0)"},
      {"stiction", R"({"actuator": {"friction": {"coulomb_positive_n": 2, "coulomb_negative_n": 1, "stiction_n": 3}}})",
       "key 'actuator.friction' (or 'actuator.coulomb_friction_n'): the firmware's float plant has no friction "
       "model (expected none, got Coulomb 2 / 1, stiction 3)"},
      {"backlash", R"({"actuator": {"backlash_m": 0.01}})",
       "key 'actuator.backlash_m': the firmware's float plant has no backlash (expected 0, got 0.01)"},
      {"drift", R"({"sensor": {"drift_std_y_per_sqrt_s": 0.5}})",
       "key 'sensor.drift_std_y_per_sqrt_s': the firmware's float plant has no sensor drift (expected 0, got 0.5)"},
      {"steps", R"({"sensor": {"steps": [{"t_s": 1, "size_y": 0.1}]}})",
       "key 'sensor.steps': the firmware's float plant has no sensor offset steps (expected none, got 1)"},
      {"fast_mode", R"({"actuator": {"fast_mode_hz": 40}})",
       "key 'actuator.fast_mode_hz': the firmware's float plant has no fast mode (expected 0, got 40)"},
      {"delay", R"({"actuator": {"input_delay_s": 0.01}})",
       "key 'actuator.input_delay_s': the firmware's float plant has no input delay (expected 0, got 0.01)"},
      // The host reader's own checks, with its message.
      {"adc_bits", R"({"sensor": {"adc_bits": 40}})", "key 'sensor.adc_bits': expected an integer 0..24, got 40"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    const std::string config = write(std::string(c.name) + ".json", c.json);
    const std::string out = write(std::string(c.name) + ".hpp", "// the header of an earlier build\n");
    const auto r = run(helper(), {config, "-o", out});
    EXPECT_EQ(r.exit_code, 3);
    EXPECT_EQ(r.err, "sea-fw-plant-config: error: " + config + ": " + c.expected + "\n");
    EXPECT_EQ(read(out), "// the header of an earlier build\n");
  }
}

}  // namespace
