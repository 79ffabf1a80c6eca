// Identification under feedback with the built tools, as a user runs it (issue 21): sea-design's recommended
// design for the paper plant, `sea-run --port sim` on a virtual SEA with sensor noise 0.02 and a random load of
// std 20 held 10 ms, and sea-identify on the run's log as it is: it sees the log's r, says so, fits the plant by
// the two-stage method refined by the direct prediction-error method and records it in model.json; `--closed-loop
// no` gives the open-loop method's bias beside it. 30 s of log: the two-stage fit alone is off by b0 +23 %, a1 +20 %,
// a0 +25 % with a spurious 12 ms delay; the refinement (at no delay, by its criterion) gives b0 +0.1 %, a1 -0.03 %,
// a0 +0.01 % with sigma 6-7 % (this seed is lucky: the bench, tests/bench/closed_loop_identify_bench.cpp, runs the
// issue's 60 s over 30 seeds and has the spread, 3.5 % RMSE).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>
#include <regex>
#include <string>

#include "sea_run_support.hpp"
#include "support/paper.hpp"

namespace paper = sea::test::paper;

namespace sea::run_test {
namespace {

// b0, a1, a0 of "G(s) = (b0) / (s^2 + a1 s + a0)" in sea-identify's report.
bool parse_g(const std::string& out, double* b0, double* a1, double* a0) {
  std::smatch m;
  static const std::regex g(R"(G\(s\) = \(([-0-9.e+]+)\) / \(s\^2 \+ ([-0-9.e+]+) s \+ ([-0-9.e+]+)\))");
  if (!std::regex_search(out, m, g)) return false;
  *b0 = std::stod(m[1]), *a1 = std::stod(m[2]), *a0 = std::stod(m[3]);
  return true;
}

// The issue's run log: sea-design's recommended design for the paper plant, run by `sea-run --port sim` (seed 3,
// 30 s) with `reference` on a virtual SEA with sensor noise 0.02 and a random load of std 20 held 10 ms, in a
// fresh scratch directory `name`. Returns " <dir>/run.csv" (a leading space, to append to a command line).
std::string record_loaded_run(const std::string& name, const std::string& reference, std::string* dir_out) {
  const std::string dir = scratch_dir(name);
  *dir_out = dir;
  write_text(dir + "/model.json", R"({"format": "sea-model", "version": 1, )" + paper::kNumDenJson + R"(,
    "input_delay_s": 0, "sample_time_s": 0.001, "noise_std": 0.0025})");
  write_text(dir + "/sim.json", paper::sim_json(R"("sensor": {"noise_std_y": 0.02, "adc_bits": 12, "adc_range_y": 20},
                 "disturbance": {"kind": "random", "amplitude": 20, "hold_s": 0.01})"));
  const std::string run = " " + dir + "/run.csv";
  const Exec d = run_command(tool("sea-design") + " " + dir + "/model.json --config " + SEA_SOURCE_DIR +
                                 "/configs/design-recommended.json -o " + dir + "/ctrl.json",
                             dir);
  EXPECT_EQ(d.exit_code, 0) << d.err;
  const Exec r =
      run_command(tool("sea-run") + " --port sim " + dir + "/ctrl.json --sim-config " + dir +
                      "/sim.json --seed 3 --reference " + reference + " --duration-s 30 -o" + run + " --quiet",
                  dir);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  return run;
}

TEST(SeaIdentifyClosedLoop, FitsThePlantFromASeaRunLogWhereTheOpenLoopFitIsBiased) {
  std::string dir;
  const std::string run = record_loaded_run("identify_closed_loop", "square:0.5,0.5", &dir);
  ASSERT_FALSE(HasFailure());
  const Exec closed = run_command(tool("sea-identify") + run + " -o " + dir + "/cl.json", dir);
  ASSERT_EQ(closed.exit_code, 0) << closed.err;
  EXPECT_NE(closed.out.find("closed loop: yes (auto: the reference 'r' varies)"), std::string::npos) << closed.out;
  double b0 = 0, a1 = 0, a0 = 0;
  ASSERT_TRUE(parse_g(closed.out, &b0, &a1, &a0)) << closed.out;
  EXPECT_NEAR(b0, paper::kB0, 0.05 * paper::kB0) << closed.out;
  EXPECT_NEAR(a1, paper::kA1, 0.05 * paper::kA1) << closed.out;
  EXPECT_NEAR(a0, paper::kA0, 0.05 * paper::kA0) << closed.out;
  EXPECT_NE(closed.out.find("refined by the direct prediction-error method"), std::string::npos) << closed.out;
  // The refined fit's innovations against past u only (the loop answers them in future u), and its predictor's fit.
  EXPECT_NE(closed.out.find("independent of past u"), std::string::npos) << closed.out;
  EXPECT_NE(closed.out.find("one-step-ahead prediction by the innovations predictor"), std::string::npos) << closed.out;
  const auto model = nlohmann::json::parse(test::slurp(dir + "/cl.json"));
  EXPECT_TRUE(model["method"]["name"].get<std::string>().starts_with("two-stage(u on r)+")) << model.dump();
  EXPECT_TRUE(model["method"]["name"].get<std::string>().ends_with("+pem(kalman, input load)")) << model.dump();
  const Exec open = run_command(tool("sea-identify") + run + " --closed-loop no", dir);
  ASSERT_EQ(open.exit_code, 0) << open.err;
  EXPECT_NE(open.out.find("closed loop: no (--closed-loop no)"), std::string::npos) << open.out;
  ASSERT_TRUE(parse_g(open.out, &b0, &a1, &a0)) << open.out;
  EXPECT_LT(b0, 0.8 * paper::kB0) << "the open-loop method's bias under feedback\n" << open.out;
  const Exec loop = run_command(tool("sea-identify") + run + " --closed-loop-model reference", dir);
  ASSERT_EQ(loop.exit_code, 0) << loop.err;
  EXPECT_NE(loop.out.find("the closed loop r -> y is fitted"), std::string::npos) << loop.out;
  const Exec missing = run_command(tool("sea-identify") + run + " --reference-col ref", dir);
  EXPECT_EQ(missing.exit_code, 3) << missing.out;
  EXPECT_NE(missing.err.find("ref"), std::string::npos) << missing.err;
}

// A chirp reference under a large load (sea-run --reference chirp:0.5,0.5,5,4, 30 s, the load of std 20 held 10 ms):
// G alone simulated on the measured u fits 48.5 % (the load dominates y), though G is within 7 % of the truth. The
// low-fit warning and --min-fit judge the one-step-ahead prediction fit of the refinement's predictor (71.3 %): the
// good fit passes --min-fit 60 (before, exit 6 on the simulation fit) and --min-fit 75 refuses it by that name.
TEST(SeaIdentifyClosedLoop, JudgesARefinedChirpFitUnderALargeLoadByItsPredictionFit) {
  std::string dir;
  const std::string run = record_loaded_run("identify_closed_loop_chirp", "chirp:0.5,0.5,5,4", &dir);
  ASSERT_FALSE(HasFailure());
  const Exec judged = run_command(tool("sea-identify") + run + " --min-fit 60", dir);
  ASSERT_EQ(judged.exit_code, 0) << judged.err << judged.out;
  EXPECT_NE(judged.out.find("one-step-ahead prediction by the innovations predictor"), std::string::npos) << judged.out;
  EXPECT_EQ(judged.out.find("fit is only"), std::string::npos) << judged.out;
  EXPECT_NE(judged.out.find("independent of past u"), std::string::npos) << judged.out;
  double b0 = 0, a1 = 0, a0 = 0;
  ASSERT_TRUE(parse_g(judged.out, &b0, &a1, &a0)) << judged.out;
  EXPECT_NEAR(b0, paper::kB0, 0.10 * paper::kB0) << judged.out;
  EXPECT_NEAR(a1, paper::kA1, 0.10 * paper::kA1) << judged.out;
  EXPECT_NEAR(a0, paper::kA0, 0.10 * paper::kA0) << judged.out;
  const Exec refused = run_command(tool("sea-identify") + run + " --min-fit 75", dir);
  EXPECT_EQ(refused.exit_code, 6) << refused.out;
  EXPECT_NE(refused.err.find("one-step-ahead prediction fit"), std::string::npos) << refused.err;
}

// A real closed-loop log with its reference (data/real/README.md: UNDCMotor's angle under its PID, MIT). There
// is no published closed-loop model; the loop r -> y holds the PID's integrator (unit DC gain), fitted on the
// stairs log at 96.8 % and replayed on the profile log at 96.7 % (2 poles).
TEST(SeaIdentifyClosedLoop, FitsTheRealMotorsLoopFromReferenceToAngle) {
  const std::string dir = scratch_dir("identify_closed_loop_real");
  const std::string data = std::string(SEA_SOURCE_DIR) + "/data/real/";
  const Exec loop = run_command(tool("sea-identify") + " " + data + "dc_motor_stairs_closed.csv --closed-loop-model " +
                                    "reference --validate " + data + "dc_motor_profile_closed.csv",
                                dir);
  ASSERT_EQ(loop.exit_code, 0) << loop.err;
  std::smatch m;
  ASSERT_TRUE(std::regex_search(loop.out, m, std::regex(R"(fit: +([0-9.]+) % \(estimation\), ([0-9.]+) %)")))
      << loop.out;
  EXPECT_GT(std::stod(m[1]), 96.0) << loop.out;
  EXPECT_GT(std::stod(m[2]), 96.0) << loop.out;
  ASSERT_TRUE(std::regex_search(loop.out, m, std::regex(R"(DC gain: +([-0-9.e+]+))"))) << loop.out;
  EXPECT_NEAR(std::stod(m[1]), 1.0, 0.01) << loop.out;
  // The plant u -> y by the two-stage method and its refinement, 2 poles: one lands at the origin, the integrator of
  // angle = speed / s (-8e-14 rad/s measured; the two-stage fit alone: -0.057), the other at -34.5 rad/s (-29). Its
  // gain is not the published speed model's: the motor rests at -0.45 V (its dead zone), which a linear model cannot
  // hold.
  const Exec plant = run_command(tool("sea-identify") + " " + data + "dc_motor_stairs_closed.csv", dir);
  ASSERT_EQ(plant.exit_code, 0) << plant.err;
  ASSERT_TRUE(std::regex_search(plant.out, m, std::regex(R"(poles: +([-0-9.e+]+), ([-0-9.e+]+) rad/s)"))) << plant.out;
  EXPECT_LT(std::min(std::abs(std::stod(m[1])), std::abs(std::stod(m[2]))), 0.2) << plant.out;
}

}  // namespace
}  // namespace sea::run_test
