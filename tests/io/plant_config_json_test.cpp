#include "sea/io/plant_config_json.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>

#include "sea/io/atomic_file.hpp"
#include "support/paper.hpp"

namespace paper = sea::test::paper;

namespace sea::io {
namespace {

const std::string kShipped = std::string(SEA_SOURCE_DIR) + "/configs/sim.json";

Result<SimConfig> parse(const std::string& text) { return parse_sim_config(text, "test.json"); }

void expect_error(const std::string& text, ErrorCode code, const std::string& fragment) {
  const auto r = parse(text);
  ASSERT_FALSE(r) << text;
  EXPECT_EQ(r.error().code, code) << r.error().message;
  EXPECT_NE(r.error().message.find(fragment), std::string::npos) << r.error().message;
  EXPECT_EQ(r.error().message.rfind("test.json: ", 0), 0u) << r.error().message;
}

TEST(PlantConfigJson, ShippedSimJsonIsThePapersPlantWithRealisticSensor) {
  const auto r = read_sim_config(kShipped);
  ASSERT_TRUE(r) << r.error().message;
  const plant::PlantConfig& c = r->plant;
  EXPECT_NEAR(c.b0(), paper::kB0, 1e-12);
  EXPECT_NEAR(c.a1(), paper::kA1, 1e-12);
  EXPECT_NEAR(c.a0(), paper::kA0, 1e-12);
  EXPECT_EQ(c.adc_bits, 12);
  EXPECT_DOUBLE_EQ(c.adc_range, 20.0);
  EXPECT_GT(c.noise_std, 0.0);
  EXPECT_GT(c.u_max, 0.0);
  EXPECT_FALSE(c.friction.active());
  EXPECT_EQ(c.fast_mode_hz, 0.0);
  EXPECT_FALSE(c.one_sample_delay);
  EXPECT_EQ(c.disturbance.kind, plant::DisturbanceKind::kStep);
  EXPECT_DOUBLE_EQ(c.disturbance.amplitude, 200.0);
  EXPECT_DOUBLE_EQ(c.disturbance.start_s, 1.0);
  EXPECT_FALSE(c.disturbance.during_chirp);
  EXPECT_DOUBLE_EQ(r->device.u_max, 800.0);
  EXPECT_DOUBLE_EQ(r->device.y_max, 9.0);
  EXPECT_LT(r->device.u_max, c.u_max);
  EXPECT_LT(r->device.y_max, c.adc_range / 2.0);
  const auto p = read_plant_config(kShipped);
  ASSERT_TRUE(p);
  EXPECT_EQ(p->adc_bits, 12);
}

TEST(PlantConfigJson, EveryKeyInTheShippedFileIsDocumented) {
  const auto text = read_file(kShipped);
  ASSERT_TRUE(text);
  const nlohmann::json doc = nlohmann::json::parse(*text);
  int checked = 0;
  std::function<void(const nlohmann::json&, const std::string&)> walk = [&](const nlohmann::json& obj,
                                                                            const std::string& where) {
    ASSERT_TRUE(obj.contains("_doc")) << where << " has no _doc object";
    const nlohmann::json& docs = obj.at("_doc");
    for (auto it = obj.begin(); it != obj.end(); ++it) {
      if (it.key()[0] == '_') continue;
      ASSERT_TRUE(docs.contains(it.key())) << where << it.key() << " is not documented";
      EXPECT_TRUE(docs.at(it.key()).is_string());
      EXPECT_GT(docs.at(it.key()).get<std::string>().size(), 10u) << where << it.key();
      ++checked;
      if (it.value().is_object()) walk(it.value(), where + it.key() + ".");
    }
  };
  walk(doc, "");
  EXPECT_GT(checked, 25);
}

TEST(PlantConfigJson, EmptyObjectIsTheIdealPaperPlant) {
  const auto r = parse("{}");
  ASSERT_TRUE(r) << r.error().message;
  EXPECT_NEAR(r->plant.b0(), paper::kB0, 1e-12);
  EXPECT_EQ(r->plant.noise_std, 0.0);
  EXPECT_EQ(r->plant.adc_bits, 0);
  EXPECT_EQ(r->plant.disturbance.kind, plant::DisturbanceKind::kNone);
  EXPECT_EQ(r->device.u_max, 0.0);
}

TEST(PlantConfigJson, ReadsAnyTransferFunctionAndNormalizesTheDenominator) {
  const auto r = parse(R"({"model": {"num": [4.0], "den": [2.0, 10.0, 400.0]}})");
  ASSERT_TRUE(r) << r.error().message;
  EXPECT_NEAR(r->plant.b0(), 2.0, 1e-12);
  EXPECT_NEAR(r->plant.a1(), 5.0, 1e-12);
  EXPECT_NEAR(r->plant.a0(), 200.0, 1e-12);
}

TEST(PlantConfigJson, ReadsPhysicalParameters) {
  const auto r = parse(R"({"model": {"mass_kg": 2.0, "damping_n_s_per_m": 8.0, "stiffness_n_per_m": 50.0,
                                     "input_gain_n_per_u": 3.0, "output_gain_y_per_m": 1000.0}})");
  ASSERT_TRUE(r) << r.error().message;
  EXPECT_DOUBLE_EQ(r->plant.mass_kg, 2.0);
  EXPECT_DOUBLE_EQ(r->plant.b0(), 1500.0);
  EXPECT_DOUBLE_EQ(r->plant.a0(), 25.0);
}

TEST(PlantConfigJson, ReadsEveryNonIdeality) {
  const auto r = parse(R"({"actuator": {"u_max": 50, "coulomb_friction_n": 2.5, "friction_substep_s": 0.0002,
                                        "fast_mode_hz": 80, "fast_mode_damping": 0.3, "input_delay_s": 0.025},
                           "sensor": {"noise_std_y": 0.01, "adc_bits": 10, "adc_range_y": 4,
                                      "one_sample_delay": true},
                           "disturbance": {"kind": "random", "amplitude": 20, "hold_s": 0.05,
                                           "start_s": 0.5, "duration_s": 2, "during_chirp": true},
                           "device": {"u_max": 40, "y_max": 1.5, "watchdog_ms": 250,
                                      "max_sample_rate_hz": 2000}})");
  ASSERT_TRUE(r) << r.error().message;
  const plant::PlantConfig& c = r->plant;
  EXPECT_EQ(c.u_max, 50.0);
  EXPECT_EQ(c.friction.coulomb_positive, 2.5);
  EXPECT_EQ(c.friction.coulomb_negative, 2.5);
  EXPECT_EQ(c.friction_substep_s, 0.0002);
  EXPECT_EQ(c.fast_mode_hz, 80.0);
  EXPECT_EQ(c.fast_mode_damping, 0.3);
  EXPECT_EQ(c.input_delay_s, 0.025);
  EXPECT_EQ(c.noise_std, 0.01);
  EXPECT_EQ(c.adc_bits, 10);
  EXPECT_EQ(c.adc_range, 4.0);
  EXPECT_TRUE(c.one_sample_delay);
  EXPECT_EQ(c.disturbance.kind, plant::DisturbanceKind::kRandom);
  EXPECT_EQ(c.disturbance.amplitude, 20.0);
  EXPECT_EQ(c.disturbance.hold_s, 0.05);
  EXPECT_EQ(c.disturbance.start_s, 0.5);
  EXPECT_EQ(c.disturbance.duration_s, 2.0);
  EXPECT_TRUE(c.disturbance.during_chirp);
  EXPECT_EQ(r->device.u_max, 40.0);
  EXPECT_EQ(r->device.y_max, 1.5);
  EXPECT_EQ(r->device.watchdog_ms, 250);
  EXPECT_EQ(r->device.max_sample_rate_hz, 2000);
}

TEST(PlantConfigJson, ReadsTheFrictionLawBacklashAsymmetricDampingAndADriftingSensor) {
  const auto r = parse(R"({"actuator": {"friction": {"coulomb_positive_n": 15, "coulomb_negative_n": 12,
                                                     "stiction_n": 5, "stribeck_velocity_m_per_s": 0.02},
                                        "backlash_m": 0.004, "damping_negative_n_s_per_m": 40},
                           "sensor": {"drift_std_y_per_sqrt_s": 0.01,
                                      "steps": [{"t_s": 2.5, "size_y": 0.1}, {"t_s": 7, "size_y": -0.05}]}})");
  ASSERT_TRUE(r) << r.error().message;
  const plant::PlantConfig& c = r->plant;
  EXPECT_EQ(c.friction.coulomb_positive, 15.0);
  EXPECT_EQ(c.friction.coulomb_negative, 12.0);
  EXPECT_EQ(c.friction.stiction, 5.0);
  EXPECT_EQ(c.friction.stribeck_velocity, 0.02);
  EXPECT_EQ(c.backlash_m, 0.004);
  EXPECT_EQ(c.damping_negative_n_s_per_m, 40.0);
  EXPECT_EQ(c.drift_std_y_per_sqrt_s, 0.01);
  ASSERT_EQ(c.sensor_steps.size(), 2u);
  EXPECT_EQ(c.sensor_steps[1].t_s, 7.0);
  EXPECT_EQ(c.sensor_steps[1].size_y, -0.05);
  const auto sym = parse(R"({"actuator": {"friction": {"coulomb_n": 15}}})");
  ASSERT_TRUE(sym) << sym.error().message;
  EXPECT_EQ(sym->plant.friction.coulomb_positive, 15.0);
  EXPECT_EQ(sym->plant.friction.coulomb_negative, 15.0);
  EXPECT_EQ(sym->plant.friction.stiction, 0.0);
}

TEST(PlantConfigJson, ShippedBallScrewConfigHasFrictionWithStictionAndStribeckAndBacklash) {
  const auto r = read_sim_config(std::string(SEA_SOURCE_DIR) + "/configs/sim-ballscrew.json");
  ASSERT_TRUE(r) << r.error().message;
  const plant::PlantConfig& c = r->plant;
  EXPECT_NEAR(c.b0(), paper::kB0, 1e-12);
  EXPECT_EQ(c.friction.coulomb_positive, 15.0);
  EXPECT_EQ(c.friction.coulomb_negative, 15.0);
  EXPECT_GT(c.friction.stiction, 0.0);
  EXPECT_GT(c.friction.stribeck_velocity, 0.0);
  EXPECT_GT(c.backlash_m, 0.0);
  EXPECT_EQ(c.drift_std_y_per_sqrt_s, 0.0);
  EXPECT_TRUE(c.sensor_steps.empty());
}

TEST(PlantConfigJson, RefusesABadFrictionBacklashOrDriftKeyInOneLineNamingIt) {
  expect_error(R"({"actuator": {"coulomb_friction_n": 5, "friction": {"coulomb_n": 5}}})", ErrorCode::kInvalid,
               "key 'actuator.coulomb_friction_n': give friction either as coulomb_friction_n");
  expect_error(R"({"actuator": {"friction": {"coulomb_n": 5, "coulomb_positive_n": 5}}})", ErrorCode::kInvalid,
               "key 'actuator.friction.coulomb_positive_n': give either coulomb_n");
  expect_error(R"({"actuator": {"friction": {"coulomb_positive_n": 5}}})", ErrorCode::kInvalid,
               "key 'actuator.friction.coulomb_negative_n': missing");
  expect_error(R"({"actuator": {"friction": {"coulomb_n": -1}}})", ErrorCode::kInvalid,
               "key 'actuator.friction.coulomb_n': expected a number >= 0");
  expect_error(R"({"actuator": {"friction": {"coulomb_n": 5, "stribeck_velocity_m_per_s": 0.01}}})",
               ErrorCode::kInvalid, "key 'actuator.friction.stribeck_velocity_m_per_s': a Stribeck curve");
  expect_error(R"({"actuator": {"friction": {"coulomb": 5}}})", ErrorCode::kInvalid,
               "key 'actuator.friction.coulomb': unknown key");
  expect_error(R"({"actuator": {"backlash_m": -0.1}})", ErrorCode::kInvalid, "key 'actuator.backlash_m'");
  expect_error(R"({"actuator": {"damping_negative_n_s_per_m": -1}})", ErrorCode::kInvalid,
               "key 'actuator.damping_negative_n_s_per_m'");
  expect_error(R"({"sensor": {"drift_std_y_per_sqrt_s": -1}})", ErrorCode::kInvalid,
               "key 'sensor.drift_std_y_per_sqrt_s'");
  expect_error(R"({"sensor": {"steps": {"t_s": 1}}})", ErrorCode::kInvalid, "key 'sensor.steps': expected an array");
  expect_error(R"({"sensor": {"steps": [{"t_s": -1, "size_y": 1}]}})", ErrorCode::kInvalid,
               "key 'sensor.steps[0].t_s': expected a number >= 0");
  expect_error(R"({"sensor": {"steps": [{"t_s": 1}]}})", ErrorCode::kInvalid, "key 'sensor.steps[0].size_y': missing");
  expect_error(R"({"sensor": {"steps": [{"t_s": 1, "size": 1}]}})", ErrorCode::kInvalid, "key 'sensor.steps[0]");
}

TEST(PlantConfigJson, RefusesAnInputDelayOutsideWhatThePlantModelsByName) {
  for (const char* bad : {"-0.001", "11"}) {
    const auto r = parse(std::string(R"({"actuator": {"input_delay_s": )") + bad + "}}");
    ASSERT_FALSE(r) << bad;
    EXPECT_NE(r.error().message.find("actuator.input_delay_s"), std::string::npos) << r.error().message;
  }
}

TEST(PlantConfigJson, AcceptsOnlyTheWatchdogRangeSetLimitsAccepts) {
  // A 5 ms watchdog could be configured but never restored by SET_LIMITS: one range everywhere.
  expect_error(R"({"device": {"watchdog_ms": 5}})", ErrorCode::kInvalid, "device.watchdog_ms");
  expect_error(R"({"device": {"watchdog_ms": 10001}})", ErrorCode::kInvalid, "device.watchdog_ms");
  ASSERT_TRUE(parse(R"({"device": {"watchdog_ms": 10}})"));
  ASSERT_TRUE(parse(R"({"device": {"watchdog_ms": 10000}})"));
}

TEST(PlantConfigJson, IgnoresDocumentationKeys) {
  const auto r = parse(R"({"_about": "x", "_doc": {"sensor": "y"},
                           "sensor": {"_doc": {"adc_bits": "z"}, "adc_bits": 8, "adc_range_y": 2}})");
  ASSERT_TRUE(r) << r.error().message;
  EXPECT_EQ(r->plant.adc_bits, 8);
}

TEST(PlantConfigJson, RejectsAnUnknownKeyAndListsTheKnownOnes) {
  expect_error(R"({"sensor": {"noise_sdt_y": 0.1}})", ErrorCode::kInvalid,
               "key 'sensor.noise_sdt_y': unknown key (expected one of: noise_std_y, adc_bits");
  expect_error(R"({"plant": {}})", ErrorCode::kInvalid, "key 'plant': unknown key");
}

TEST(PlantConfigJson, RejectsAWrongTypeNamingTheKey) {
  expect_error(R"({"actuator": {"u_max": "big"}})", ErrorCode::kInvalid,
               "key 'actuator.u_max': expected a number >= 0, got \"big\"");
  expect_error(R"({"sensor": {"one_sample_delay": 1}})", ErrorCode::kInvalid,
               "key 'sensor.one_sample_delay': expected true or false");
  expect_error(R"({"sensor": 3})", ErrorCode::kInvalid, "key 'sensor': expected an object");
  expect_error(R"({"model": {"num": [1, "a"], "den": [1, 2, 3]}})", ErrorCode::kInvalid,
               "key 'model.num[1]': expected a number");
}

TEST(PlantConfigJson, RejectsOutOfRangeValuesNamingTheKey) {
  expect_error(R"({"sensor": {"adc_bits": 40, "adc_range_y": 1}})", ErrorCode::kInvalid,
               "key 'sensor.adc_bits': expected an integer 0..24, got 40");
  expect_error(R"({"sensor": {"adc_bits": 12}})", ErrorCode::kInvalid, "key 'sensor.adc_range_y'");
  expect_error(R"({"sensor": {"noise_std_y": -0.1}})", ErrorCode::kInvalid, "key 'sensor.noise_std_y'");
  expect_error(R"({"model": {"mass_kg": 0}})", ErrorCode::kInvalid, "key 'model.mass_kg'");
  expect_error(R"({"device": {"y_max": 0}})", ErrorCode::kInvalid, "key 'device.y_max'");
  expect_error(R"({"disturbance": {"kind": "sine", "amplitude": 5}})", ErrorCode::kInvalid,
               "key 'disturbance.frequency_hz'");
  expect_error(R"({"disturbance": {"kind": "ramp"}})", ErrorCode::kInvalid,
               "key 'disturbance.kind': expected \"none\", \"step\", \"sine\" or \"random\"");
}

TEST(PlantConfigJson, RejectsAModelTheSimulatorCannotRepresent) {
  expect_error(R"({"model": {"num": [1], "den": [1, 2, 3, 4]}})", ErrorCode::kInvalid,
               "key 'model.den': the simulated SEA is b0 / (s^2 + a1 s + a0)");
  expect_error(R"({"model": {"num": [1, 2, 3, 4], "den": [1, 2, 3]}})", ErrorCode::kInvalid, "improper");
  expect_error(R"({"model": {"num": [1], "den": [0, 2, 3]}})", ErrorCode::kInvalid, "leading coefficient");
  expect_error(R"({"model": {"num": [1], "den": [1, -2, 3]}})", ErrorCode::kInvalid, "a1 and a0 must be >= 0");
  expect_error(R"({"model": {"num": [1]}})", ErrorCode::kInvalid, "key 'model.den': missing");
  expect_error(R"({"model": {"num": [1], "den": [1, 2, 3], "mass_kg": 1}})", ErrorCode::kInvalid, "not both");
}

TEST(PlantConfigJson, RejectsAWrongFormatOrVersion) {
  expect_error(R"({"format": "sea-model"})", ErrorCode::kInvalid, "key 'format': expected \"sea-sim\"");
  expect_error(R"({"version": 2})", ErrorCode::kInvalid, "key 'version': this tool reads version 1");
}

TEST(PlantConfigJson, ReportsNonJsonWithLineAndColumn) {
  expect_error("{\n  \"sensor\": {\n    \"adc_bits\": 12,\n  }\n}", ErrorCode::kParse, "line 4, column 3");
  expect_error("[1, 2]", ErrorCode::kInvalid, "expected a JSON object");
}

// Regression (the bug tests/fuzz/chirp_config_fuzz found, in this reader too): an uncaught out_of_range
// from nlohmann for a number beyond a double aborted the tools.
TEST(PlantConfigJson, RefusesANumberTooLargeForADouble) {
  expect_error("{\"sensor\": {\"noise_std_y\": -4e4000}}", ErrorCode::kParse, "not valid JSON");
}

// Showing a 100000-deep value in the message used nlohmann's recursive dump(), which overflowed the stack.
TEST(PlantConfigJson, RefusesAVeryDeeplyNestedValueWithoutCrashing) {
  const std::string deep = std::string(100000, '[') + std::string(100000, ']');
  expect_error("{\"sensor\": {\"noise_std_y\": " + deep + "}}", ErrorCode::kInvalid,
               "key 'sensor.noise_std_y': expected a number >= 0, got [[[...]]]");
}

TEST(PlantConfigJson, MissingFileIsFileNotFoundNamingThePath) {
  const auto r = read_plant_config("/nonexistent/dir/sim.json");
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().code, ErrorCode::kFileNotFound);
  EXPECT_NE(r.error().message.find("/nonexistent/dir/sim.json"), std::string::npos);
}

TEST(PlantConfigJson, ErrorsFromAFileNameThatFile) {
  const std::string path = (std::filesystem::temp_directory_path() / "sea_plant_config_json_test.json").string();
  ASSERT_TRUE(write_file_atomic(path, R"({"actuator": {"fast_mode_damping": 0}})"));
  const auto r = read_sim_config(path);
  std::filesystem::remove(path);
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().message.rfind(path + ": key 'actuator.fast_mode_damping'", 0), 0u) << r.error().message;
}

}  // namespace
}  // namespace sea::io
