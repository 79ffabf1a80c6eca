// Sensor drift (drift.hpp): the step and random-walk detector on residuals, the increments of the drift noise
// model, and identify()'s noise-model choice on a drifting-sensor log and on a white one.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>

#include "drift_data.hpp"
#include "sea/identify/drift.hpp"
#include "sea/identify/identify.hpp"
#include "sea/identify/oe_model.hpp"
#include "zoh_test_data.hpp"

namespace sea::identify {
namespace {

using namespace testing;

IdentifyOptions auto_options() {
  IdentifyOptions o;
  o.noise_model = NoiseModel::kAuto;
  return o;
}

Eigen::VectorXd white(Eigen::Index n, double sd, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> e(0.0, sd);
  Eigen::VectorXd v(n);
  for (Eigen::Index k = 0; k < n; ++k) v(k) = e(rng);
  return v;
}

TEST(DriftDetector, FindsNothingOnWhiteResiduals) {
  for (unsigned seed = 1; seed <= 5; ++seed) {
    const DriftFinding f = detect_drift(white(20000, 0.02, seed), 1e-3);  // W = 200
    EXPECT_TRUE(f.steps.empty()) << "seed " << seed << ": " << f.text();
    EXPECT_FALSE(f.walk_found) << "seed " << seed << ": " << f.text();
    EXPECT_NEAR(f.white_std, 0.02, 0.002);
    EXPECT_EQ(f.text(), "no level steps or drift found in the residuals");
  }
}

TEST(DriftDetector, FindsWhenAndHowFarTheLevelSteps) {
  Eigen::VectorXd r = white(18000, 0.05, 3);
  r.tail(18000 - 6300).array() += 0.52;
  r.tail(18000 - 11800).array() += 0.5;
  const DriftFinding f = detect_drift(r, 1e-3);
  ASSERT_EQ(f.steps.size(), 2U) << f.text();
  EXPECT_NEAR(f.steps[0].time_s, 6.3, 0.005);
  EXPECT_NEAR(f.steps[0].height, 0.52, 0.02);
  EXPECT_NEAR(f.steps[1].time_s, 11.8, 0.005);
  EXPECT_NEAR(f.steps[1].height, 0.5, 0.02);
  EXPECT_NE(f.text().find("the output steps by +0.5"), std::string::npos) << f.text();
  EXPECT_NE(f.text().find("at t = 6.3 s and by +0."), std::string::npos) << f.text();
  EXPECT_NE(f.text().find("at t = 11.8 s"), std::string::npos) << f.text();
  EXPECT_NEAR(f.level(17000) - f.level(1000), 1.02, 0.03);
}

// What a model's misfit leaves in a real log's residual (data/real/dc_motor_prbs: the speed dips for 0.6 s and
// comes back): a W-sample scan sees a step down and one up, but the level does not hold, so no step is reported.
TEST(DriftDetector, DropsAnExcursionThatReturnsToItsLevel) {
  Eigen::VectorXd r = white(20000, 0.05, 5);  // W = 200, a step must hold for 1000 samples each side
  r.segment(9000, 500).array() -= 0.5;        // 10 noise sigma for 0.5 s
  const DriftFinding f = detect_drift(r, 1e-3);
  EXPECT_TRUE(f.steps.empty()) << f.text();
  EXPECT_GE(f.transient_steps, 1);
  EXPECT_NE(f.text().find("did not hold its level"), std::string::npos) << f.text();
  // The same record with the level held after it: a step, found where it is.
  r.tail(20000 - 9500).array() -= 0.5;
  const DriftFinding g = detect_drift(r, 1e-3);
  ASSERT_EQ(g.steps.size(), 1U) << g.text();
  EXPECT_NEAR(g.steps[0].time_s, 9.0, 0.005);
  EXPECT_NEAR(g.steps[0].height, -0.5, 0.02);
}

// A stationary slow residual (AR(1) with a 0.2 s time constant, as a short structure's misfit leaves) has a
// short-lag variogram that rises like a walk's, then levels off: no drift is reported.
TEST(DriftDetector, DoesNotReportAWalkWhereTheVariogramLevelsOff) {
  std::mt19937 rng(11);
  std::normal_distribution<double> e(0.0, 1.0);
  Eigen::VectorXd r = white(20000, 0.01, 6);
  double x = 0.0;
  const double phi = std::exp(-1e-3 / 0.2);
  for (Eigen::Index k = 0; k < r.size(); ++k) {
    x = phi * x + 0.05 * std::sqrt(1.0 - phi * phi) * e(rng);
    r(k) += x;
  }
  const DriftFinding f = detect_drift(r, 1e-3);
  EXPECT_TRUE(f.walk_found) << f.text();  // the short-lag test alone would call it a walk
  EXPECT_FALSE(f.walk_reported()) << f.text();
  EXPECT_FALSE(f.found()) << f.text();
}

TEST(DriftDetector, EstimatesARandomWalkLevel) {
  std::mt19937 rng(9);
  std::normal_distribution<double> e(0.0, 1.0);
  const double t = 1e-3, walk = 0.05;
  Eigen::VectorXd r = white(20000, 0.01, 4);
  double level = 0.0;
  for (Eigen::Index k = 0; k < r.size(); ++k) {
    level += walk * std::sqrt(t) * e(rng);
    r(k) += level;
  }
  const DriftFinding f = detect_drift(r, t);
  EXPECT_TRUE(f.walk_found) << f.text();
  EXPECT_TRUE(f.walk_reported()) << f.text();
  EXPECT_NEAR(f.walk_std_per_sqrt_s, walk, 0.3 * walk);
  EXPECT_NE(f.text().find("drift (random-walk level)"), std::string::npos) << f.text();
}

TEST(DriftNoiseModel, Ma1CoefficientInvertsTheLagOneAutocorrelation) {
  EXPECT_DOUBLE_EQ(ma1_from_lag1(0.1), 0.0);
  EXPECT_NEAR(ma1_from_lag1(-0.4), 0.5, 1e-12);  // -0.5 / (1 + 0.25) = -0.4
  EXPECT_DOUBLE_EQ(ma1_from_lag1(-0.5), 0.95);
}

// The filtered increments of G's output are G's output of the filtered increments (a log that starts at rest), so
// the output-error fit of G on them is the drift model's fit; a level and a step drop out.
TEST(DriftNoiseModel, IncrementsCommuteWithTheModelAndDropTheLevel) {
  const Eigen::VectorXd u = linear_chirp(4000, 1e-3, 0.1, 20.0, 100.0);
  const OeStructure st{.poles = 2, .zeros = 0};
  const Eigen::Vector3d theta(paper::kB0, paper::kA1, paper::kA0);
  Dataset d{.u = u, .y = OeSimulator(st, u, 1e-3).simulate(theta), .sample_time_s = 1e-3};
  d.y.array() += 3.0;
  d.y.tail(1000).array() += 0.7;
  const Dataset inc = increments(d, 0.6, {LevelStep{.sample = 3000, .time_s = 3.0, .height = 0.7}});
  ASSERT_EQ(inc.size(), 3999);
  const Eigen::VectorXd y_inc = OeSimulator(st, inc.u, 1e-3).simulate(theta);
  EXPECT_LT((y_inc - inc.y).cwiseAbs().maxCoeff(), 1e-9 * inc.y.cwiseAbs().maxCoeff());
}

// The target: the paper plant's chirp on a sensor that wanders and steps. The drift model keeps the DC gain
// within 5 % where the white model is biased; the steps are found and reported.
TEST(IdentifyDrift, OnADriftingSensorLogKeepsTheDcGainWithinFivePercentAndReportsTheSteps) {
  const auto r = identify(drifting_paper_log(201), nullptr, auto_options());
  ASSERT_TRUE(r.has_value()) << r.error().message;
  EXPECT_EQ(r->noise_model, NoiseModel::kDrift);
  const double truth = paper::kB0 / paper::kA0;
  EXPECT_LT(std::abs(r->fit.tf.dc_gain() / truth - 1.0), 0.05);
  ASSERT_TRUE(r->other_fit.has_value());
  EXPECT_GT(std::abs(r->other_fit->tf.dc_gain() / truth - 1.0), 0.05);  // the white model beside it
  ASSERT_TRUE(r->drift.has_value());
  ASSERT_EQ(r->drift->steps.size(), 2U) << r->drift->text();
  EXPECT_NEAR(r->drift->steps[0].time_s + r->estimation.data.t0_s, 6.3, 0.02);
  EXPECT_NEAR(r->drift->steps[0].height, 0.3, 0.05);
  EXPECT_NEAR(r->drift->steps[1].time_s + r->estimation.data.t0_s, 11.8, 0.02);
  EXPECT_NEAR(r->drift->steps[1].height, -0.25, 0.05);
  const std::string rep = r->report();
  EXPECT_NE(rep.find("noise model: drift by BIC"), std::string::npos) << rep;
  EXPECT_NE(rep.find("drift:       the output steps by +0.3"), std::string::npos) << rep;
  EXPECT_NE(rep.find("white model's DC gain"), std::string::npos) << rep;
  EXPECT_NE(r->brief_report().find("noise model drift"), std::string::npos);
  EXPECT_FALSE(r->dc_gain_sign_differs);
}

// A seed of the same experiment where the white model's DC gain comes out negative (the real SEA log did
// that): the drift model's is kept, and the report and the brief report say loudly that the sign depends on it.
TEST(IdentifyDrift, WarnsLoudlyWhenTheDcGainChangesSignWithTheNoiseModel) {
  const auto r = identify(drifting_paper_log(213), nullptr, auto_options());
  ASSERT_TRUE(r.has_value()) << r.error().message;
  ASSERT_TRUE(r->other_fit.has_value());
  ASSERT_LT(r->other_fit->tf.dc_gain(), 0.0);  // the white model on this log
  EXPECT_EQ(r->noise_model, NoiseModel::kDrift);
  EXPECT_GT(r->fit.tf.dc_gain(), 0.0);
  EXPECT_TRUE(r->dc_gain_sign_differs);
  EXPECT_NE(r->report().find("DC GAIN SIGN DEPENDS ON THE NOISE MODEL"), std::string::npos);
  EXPECT_NE(r->brief_report().find("WARNING: THE DC GAIN CHANGES SIGN"), std::string::npos);
}

// The defaults (sea-identify without --noise-model): auto, which takes the drift model on the drifting log.
TEST(IdentifyDrift, TheDefaultIsAutoAndTakesTheDriftModelOnADriftingSensorLog) {
  const IdentifyOptions o;
  EXPECT_EQ(o.noise_model, NoiseModel::kAuto);
  const auto r = identify(drifting_paper_log(201), nullptr, o);
  ASSERT_TRUE(r.has_value()) << r.error().message;
  EXPECT_EQ(r->noise_model, NoiseModel::kDrift) << r->noise_model_note;
  EXPECT_LT(std::abs(r->fit.tf.dc_gain() / (paper::kB0 / paper::kA0) - 1.0), 0.05);
  ASSERT_TRUE(r->drift.has_value());
  EXPECT_EQ(r->drift->steps.size(), 2U) << r->drift->text();
}

// With an order range only the white model is ranked: auto (the default) is accepted and compares nothing, drift
// is refused.
TEST(IdentifyDrift, AnOrderRangeWithTheDefaultNoiseModelRanksTheWhiteModel) {
  IdentifyOptions o;
  o.orders = OrderRange{1, 2};
  EXPECT_FALSE(o.validate().has_value()) << *o.validate();
  ChirpLog c;
  c.duration_s = 10.0;
  const auto r = identify(make_chirp_log(paper_plant(), c), nullptr, o);
  ASSERT_TRUE(r.has_value()) << r.error().message;
  EXPECT_EQ(r->noise_model, NoiseModel::kWhite);
  EXPECT_FALSE(r->other_fit.has_value());
  o.noise_model = NoiseModel::kDrift;
  EXPECT_TRUE(o.validate().has_value());
}

TEST(IdentifyDrift, AWhiteNoiseLogKeepsTheWhiteModel) {
  ChirpLog c;
  c.duration_s = 20.0;
  c.seed = 77;
  const auto r = identify(make_chirp_log(paper_plant(), c), nullptr, auto_options());
  ASSERT_TRUE(r.has_value()) << r.error().message;
  EXPECT_EQ(r->noise_model, NoiseModel::kWhite);
  ASSERT_TRUE(r->drift.has_value());
  EXPECT_FALSE(r->drift->found()) << r->drift->text();
  EXPECT_NE(r->report().find("noise model: white: no level steps"), std::string::npos) << r->report();
  EXPECT_FALSE(r->other_fit.has_value());  // the screen kept the drift model from being fitted
}

TEST(IdentifyDrift, NoiseModelWhiteComparesNothing) {
  ChirpLog c;
  c.duration_s = 10.0;
  IdentifyOptions o;
  o.noise_model = NoiseModel::kWhite;
  const auto r = identify(make_chirp_log(paper_plant(), c), nullptr, o);
  ASSERT_TRUE(r.has_value()) << r.error().message;
  EXPECT_FALSE(r->other_fit.has_value());
  EXPECT_FALSE(r->drift.has_value());
  EXPECT_EQ(r->report().find("noise model:"), std::string::npos);
}

}  // namespace
}  // namespace sea::identify
