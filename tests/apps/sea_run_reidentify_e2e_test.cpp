// sea-run re-identifies the plant from its own chirp-reference run (--reidentify, reidentify.hpp) as a user runs it
// on `--port sim`: the virtual SEA richer than the fit (sensor noise, a 12-bit ADC, a random load of std 20 held
// 10 ms that reaches u through the loop), a 20 s sweep of amplitude 2 from 0.1 to 10 Hz. On the plant the controller
// was designed for it says no redesign; on a plant whose input gain b0 is 2.5 times the model's the DOB's test
// breaks (peak |Delta Q| about 1.5 > 1: a pure gain change Delta = 1.5 at low frequency, where |Q| = 1) and the ESO
// design's rule breaks on a b0 of 0.3 times the model's; the advice never changes the exit code.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <sstream>
#include <string>

#include "sea/io/controller_json.hpp"
#include "sea/io/model_json.hpp"
#include "sea_run_support.hpp"
#include "support/design_fixtures.hpp"
#include "support/paper.hpp"

namespace paper = sea::test::paper;

namespace sea::run_test {
namespace {

const std::string kChirp = " --reference chirp:2,0.1,10,20 --duration-s 20";

// The paper plant with its input gain scaled, the sensor and load as above.
std::string sim_with_b0(double factor) {
  char num[64];
  std::snprintf(num, sizeof num, "%.17g", factor * paper::kB0);
  return std::string("{\"format\": \"sea-sim\", \"version\": 1, \"model\": {\"num\": [") + num + "], \"den\": [1, " +
         paper::kA1Text + ", " + paper::kA0Text +
         "]}, \"sensor\": {\"noise_std_y\": 0.002, \"adc_bits\": 12, \"adc_range_y\": 20}, \"disturbance\": "
         "{\"kind\": \"random\", \"amplitude\": 20, \"hold_s\": 0.01}}";
}

struct Case {
  std::string dir, controller, sim_config, log;
};

Case setup(const std::string& name, double b0_factor, const design::DesignOptions& options = {}) {
  Case c;
  c.dir = scratch_dir(name);
  const auto d = paper_design(options);
  c.controller = c.dir + "/controller.json";
  EXPECT_TRUE(write_controller(d, d.params, c.controller));
  c.sim_config = write_text(c.dir + "/sim.json", sim_with_b0(b0_factor));
  c.log = c.dir + "/run.csv";
  return c;
}

Exec run(const Case& c, const std::string& extra) {
  return run_command(
      tool("sea-run") + " --port sim " + c.controller + " --sim-config " + c.sim_config + " -o " + c.log + " " + extra,
      c.dir);
}

// The re-identified value of a parameter row "  b0   design   re-identified   sigma ..." of the report.
double reidentified(const std::string& out, const std::string& name) {
  std::istringstream in(out);
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream row(line);
    std::string first;
    double design = 0.0, value = 0.0;
    if (row >> first && first == name && row >> design >> value) return value;
  }
  ADD_FAILURE() << "no row " << name << " in:\n" << out;
  return 0.0;
}

double after(const std::string& out, const std::string& key) {
  const auto at = out.find(key);
  if (at == std::string::npos) {
    ADD_FAILURE() << "no '" << key << "' in:\n" << out;
    return 0.0;
  }
  return std::stod(out.substr(at + key.size()));
}

TEST(SeaRunReidentify, OnThePlantItWasDesignedForSaysNoRedesign) {
  const Case c = setup("reid_nominal", 1.0);
  const Exec e = run(c, kChirp);
  ASSERT_EQ(e.exit_code, 0) << e.err;
  EXPECT_NE(e.out.find("re-identified (the reference is a chirp): the plant from "), std::string::npos) << e.out;
  // The fit it prints is the one the identification judged (the refined fit's prediction fit), and its sigma are
  // said to be the refined fit's.
  EXPECT_NE(e.out.find("closed loop by two stages refined by the prediction-error method"), std::string::npos) << e.out;
  EXPECT_GT(after(e.out, "zeros as designed for, one-step-ahead prediction fit "), 50.0) << e.out;
  EXPECT_NE(e.out.find("(the sigma are the prediction-error fit's, valid under feedback"), std::string::npos) << e.out;
  EXPECT_NEAR(reidentified(e.out, "b0"), paper::kB0, 0.05 * paper::kB0);
  EXPECT_NEAR(reidentified(e.out, "a1"), paper::kA1, 0.08 * paper::kA1);
  EXPECT_NEAR(reidentified(e.out, "a0"), paper::kA0, 0.05 * paper::kA0);
  EXPECT_LT(after(e.out, "no redesign needed: peak |Delta Q| = "), 0.2) << e.out;
  EXPECT_EQ(e.out.find("to redesign:"), std::string::npos) << e.out;
}

TEST(SeaRunReidentify, AnInputGainTwoAndAHalfTimesTheModelsBreaksTheDobTestAndWritesTheModel) {
  const Case c = setup("reid_b0x2.5", 2.5);
  // As sea-design records them: the arguments the design was made with, which the advice repeats (quoted).
  auto ctrl = io::read_controller(c.controller);
  ASSERT_TRUE(ctrl) << ctrl.error().message;
  ctrl->design_args = {"--config", "my designs/paper.json"};
  ASSERT_TRUE(io::write_controller(*ctrl, c.controller));
  const std::string model = c.dir + "/model.json";
  const Exec e = run(c, kChirp + " --reidentify-model " + model);
  ASSERT_EQ(e.exit_code, 0) << e.err;  // the advice never changes the exit code
  EXPECT_NEAR(reidentified(e.out, "b0"), 2.5 * paper::kB0, 0.05 * 2.5 * paper::kB0);
  EXPECT_GT(after(e.out, "redesign advised: peak |Delta Q| = "), 1.2) << e.out;
  EXPECT_NE(e.out.find("to redesign: sea-design " + model + " --config 'my designs/paper.json' -o controller.json"),
            std::string::npos)
      << e.out;
  EXPECT_EQ(e.out.find("its controller.json does not say"), std::string::npos) << e.out;
  auto doc = io::read_model(model);
  ASSERT_TRUE(doc.has_value()) << doc.error().message;
  ASSERT_EQ(doc->num.size(), 1u);
  EXPECT_NEAR(doc->num[0], reidentified(e.out, "b0"), 1e-5 * doc->num[0]);
  EXPECT_EQ(doc->method.name.rfind("two-stage", 0), 0u) << doc->method.name;
}

TEST(SeaRunReidentify, AnEsoDesignIsJudgedByItsBoundedAndWithinTwiceRule) {
  design::DesignOptions o = sea::test::recommended_design_options();  // the recommended design's estimator
  o.noise_std = 0.002;
  o.adc_step = 20.0 / 4096.0;
  const Case c = setup("reid_eso_b0x0.3", 0.3, o);
  const Exec e = run(c, kChirp);
  ASSERT_EQ(e.exit_code, 0) << e.err;
  EXPECT_NE(e.out.find("robustness (the ESO's rule"), std::string::npos) << e.out;
  EXPECT_GT(after(e.out, "redesign advised: on the re-identified plant max|e1| is "), 2.0) << e.out;
}

TEST(SeaRunReidentify, NoLeavesTheRunAsItWasAndAStepIsReidentifiedOnlyWhenAsked) {
  const Case c = setup("reid_no", 1.0);
  const Exec no = run(c, kChirp + " --reidentify no");
  ASSERT_EQ(no.exit_code, 0) << no.err;
  EXPECT_EQ(no.out.find("re-identified"), std::string::npos) << no.out;
  const Exec step = run(c, "--force --reference step:0.5@1 --duration-s 3");
  ASSERT_EQ(step.exit_code, 0) << step.err;
  EXPECT_EQ(step.out.find("re-identified"), std::string::npos) << step.out;
}

TEST(SeaRunReidentify, AnExplicitRequestThatFailsWarnsInOneLineAndKeepsTheRunsExitCode) {
  Case c = setup("reid_fails", 1.0);
  c.log = "/dev/null";  // a log that cannot be read back
  const std::string model = c.dir + "/model.json";
  const Exec e = run(c, kChirp + " --reidentify yes --reidentify-model " + model);
  EXPECT_EQ(e.exit_code, 0) << e.err;
  const auto at = e.err.find("sea-run: warning: not re-identified: cannot read the run's log back: ");
  ASSERT_NE(at, std::string::npos) << e.err;
  const std::string line = e.err.substr(at, e.err.find('\n', at) - at);
  EXPECT_NE(line.find(model + " was not written"), std::string::npos) << e.err;
  EXPECT_FALSE(io::read_model(model).has_value());
}

TEST(SeaRunReidentify, ARecordThatDoesNotDetermineThePlantIsShownButNotJudged) {
  const Case c = setup("reid_short", 1.0);
  // 0.3 s of a step: a1 comes out near 0 +- 6.5, and its peak |Delta Q| of about 48 is no evidence.
  const Exec e = run(c, "--reference step:0.5@0.1 --duration-s 0.3 --reidentify yes");
  EXPECT_EQ(e.exit_code, 0) << e.err;
  EXPECT_NE(e.out.find("re-identified (--reidentify yes)"), std::string::npos) << e.out;
  EXPECT_NE(e.out.find("redesign not judged: the re-identified plant is poorly determined ("), std::string::npos)
      << e.out;
  EXPECT_EQ(e.out.find("redesign advised"), std::string::npos) << e.out;
}

TEST(SeaRunReidentify, RefusesARequestThatCannotRunBeforeTheRun) {
  const Case c = setup("reid_refused", 1.0);
  const struct {
    const char* flags;
    const char* says;
  } cases[] = {
      {"--reference zero --reidentify yes", "--reidentify yes: the reference 'zero' is constant"},
      {"--reference step:0.5 --reidentify-model m.json", "--reidentify-model: no re-identification runs"},
  };
  for (const auto& k : cases) {
    const Exec e = run(c, std::string(k.flags) + " --duration-s 1");
    EXPECT_EQ(e.exit_code, 2) << k.flags << ": " << e.err;
    EXPECT_NE(e.err.find(k.says), std::string::npos) << e.err;
    EXPECT_EQ(std::count(e.err.begin(), e.err.end(), '\n'), 1) << e.err;
  }
  EXPECT_EQ(count_rows(c.log), 0u);  // no log made
}

}  // namespace
}  // namespace sea::run_test
