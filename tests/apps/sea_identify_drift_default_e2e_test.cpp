// sea-identify's default noise model (--noise-model auto, issue 21 "Sensor drift") as a user meets it, no flag
// given: a real log that does not drift keeps the white model (data/real/dc_motor_prbs, the UNDCMotor's PRBS,
// voltage -> speed: its white model's residual has slow excursions that a short scan takes for steps and that the
// increments model absorbs, winning BIC by 680 while validating at -58 %), and the virtual SEA's drifting-sensor log
// gets the drift model, its DC gain within 5 % and its steps reported.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <regex>
#include <string>

#include "../identify/drift_data.hpp"
#include "sea/io/model_json.hpp"
#include "sea_run_support.hpp"
#include "support/paper.hpp"

namespace {

namespace fs = std::filesystem;

const fs::path kData = SEA_SOURCE_DIR "/data/real";

bool contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

class SeaIdentifyDriftDefault : public sea::run_test::ToolInScratchDir {
 protected:
  SeaIdentifyDriftDefault() : ToolInScratchDir("sea-identify") {}
};

TEST_F(SeaIdentifyDriftDefault, TheRealDcMotorPrbsLogKeepsTheWhiteModelWithTheDefaults) {
  if (!fs::exists(kData / "dc_motor_prbs_est.csv")) GTEST_SKIP() << "data/real not there";
  const auto r = run("'" + (kData / "dc_motor_prbs_est.csv").string() + "' --validate '" +
                     (kData / "dc_motor_prbs_val.csv").string() + "' -o '" + path("model.json") + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(contains(r.out, "noise model: white")) << r.out;
  EXPECT_FALSE(contains(r.out, "noise model: drift")) << r.out;
  // The drift model was fitted beside it (the scan saw steps), and its own residual showed none that persist.
  EXPECT_TRUE(contains(r.out, "drift not confirmed")) << r.out;
  EXPECT_TRUE(contains(r.out, "drift:       no level steps or drift found")) << r.out;
  // The white model as --noise-model white gives it: the reference's fit (expected.json: 81.05 / 80.50 %).
  const std::regex fit_line(R"(fit:\s+(-?[0-9.]+) % \(estimation\), (-?[0-9.]+) % \(validation)");
  std::smatch fit;
  ASSERT_TRUE(std::regex_search(r.out, fit, fit_line)) << r.out;
  EXPECT_GE(std::stod(fit[1].str()), 80.5) << r.out;
  EXPECT_GE(std::stod(fit[2].str()), 80.0) << r.out;
  auto m = sea::io::read_model(path("model.json"));
  ASSERT_TRUE(m) << m.error().message;
  ASSERT_EQ(m->den.size(), 3U);
  // The published model's gain: alpha = 1707.7 deg/s/V; the white fit gives 1575 (the drift model 1515).
  EXPECT_NEAR(m->num.back() / m->den.back(), 1575.0, 15.0) << r.out;
}

TEST_F(SeaIdentifyDriftDefault, AVirtualSeaDriftingSensorLogGetsTheDriftModelWithTheDefaults) {
  const std::string log = path("drift.csv");
  sea::identify::testing::write_log_csv(sea::identify::testing::drifting_paper_log(201), log);
  const auto r = run("'" + log + "' -o '" + path("model.json") + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(contains(r.out, "noise model: drift by BIC")) << r.out;
  EXPECT_TRUE(contains(r.out, "drift:       the output steps by +0.3")) << r.out;
  EXPECT_TRUE(contains(r.out, "at t = 6.3 s and by -0.2")) << r.out;
  EXPECT_TRUE(contains(r.out, "at t = 11.8 s")) << r.out;
  auto m = sea::io::read_model(path("model.json"));
  ASSERT_TRUE(m) << m.error().message;
  ASSERT_EQ(m->den.size(), 3U);
  const double truth = sea::test::paper::kB0 / sea::test::paper::kA0;
  EXPECT_LT(std::abs(m->num.back() / m->den.back() / truth - 1.0), 0.05) << r.out;
}

TEST_F(SeaIdentifyDriftDefault, AnExplicitFrictionModelOnADriftingLogIsFittedAsWithTheOldWhiteDefault) {
  // --friction coulomb is fitted on the levels, which the drift model does not have: auto yields to it instead of
  // choosing drift and then refusing the friction (exit 2), as it did once auto became the default.
  const std::string log = path("drift.csv");
  sea::identify::testing::write_log_csv(sea::identify::testing::drifting_paper_log(201), log);
  const auto r = run("'" + log + "' --friction coulomb -o '" + path("model.json") + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(contains(r.out, "noise model: white: --friction coulomb asks for a friction model")) << r.out;
  auto m = sea::io::read_model(path("model.json"));
  ASSERT_TRUE(m) << m.error().message;
  EXPECT_TRUE(m->friction) << r.out;
}

}  // namespace
