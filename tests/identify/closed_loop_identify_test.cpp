// Identification under feedback (issue 21): the paper's plant under a saturating PI loop (a controller the
// method does not know, and not linear), a random load at the plant input and sensor noise that the loop feeds
// back into u. The virtual SEA's own case (the recommended ISMC design) is the e2e test's and the bench's
// (tests/apps/sea_identify_closed_loop_e2e_test.cpp, tests/bench/closed_loop_identify_bench.cpp).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <string>

#include "sea/identify/closed_loop.hpp"
#include "sea/identify/closed_loop_pem.hpp"
#include "sea/identify/identify.hpp"
#include "support/paper.hpp"

namespace paper = sea::test::paper;

namespace sea::identify {
namespace {

bool contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

enum class Reference { kSquare, kSteps, kSine };

// 20 s at 500 Hz: r, then u = sat(kp e + ki int e) with e = r - y_measured (its integral cancels the load's slow
// part, as the ESO does on the virtual SEA), the plant x'' = -a1 x' - a0 x + b0 (u + d) by 20 Euler sub-steps per
// sample, d a Gaussian load of std 60 held 50 ms, y = x + noise 0.02.
Signals closed_loop_log(Reference kind, unsigned seed) {
  const double dt = 0.002;
  const int n = 10000;
  std::mt19937 rng(seed);
  std::normal_distribution<double> gauss(0.0, 1.0);
  std::uniform_real_distribution<double> level(-0.5, 0.5), hold(0.3, 1.5);
  Signals s;
  s.source = "loop.csv";
  double x = 0.0, v = 0.0, integral = 0.0, d = 0.0, r = 0.0, next_step = 0.0;
  for (int k = 0; k < n; ++k) {
    const double t = k * dt;
    switch (kind) {
      case Reference::kSquare: r = std::fmod(t, 2.0) < 1.0 ? 0.5 : -0.5; break;
      case Reference::kSine: r = 0.5 * std::sin(2.0 * std::numbers::pi * 0.5 * t); break;
      case Reference::kSteps:
        if (t >= next_step) r = level(rng), next_step = t + hold(rng);
        break;
    }
    if (k % 25 == 0) d = 60.0 * gauss(rng);
    const double y = x + 0.02 * gauss(rng);
    const double e = r - y;
    integral += e * dt;
    const double u = std::clamp(300.0 * e + 3000.0 * integral, -400.0, 400.0);
    s.t.push_back(t);
    s.r.push_back(r);
    s.u.push_back(u);
    s.y.push_back(y);
    const double h = dt / 20.0;
    for (int j = 0; j < 20; ++j) {
      const double acc = -paper::kA1 * v - paper::kA0 * x + paper::kB0 * (u + d);
      x += h * v;
      v += h * acc;
    }
  }
  return s;
}

double rel(double v, double truth) { return (v - truth) / truth; }

// The largest relative error of b0, a1, a0.
double worst(const Eigen::VectorXd& th) {
  return std::max(
      {std::abs(rel(th(0), paper::kB0)), std::abs(rel(th(1), paper::kA1)), std::abs(rel(th(2), paper::kA0))});
}

// Measured on these logs (seed 3): the open-loop method is off by 23 % (square) and up to 167 % (random steps) on
// b0, a1, a0; the two-stage fit by under 6 % (square) and 12 % (random steps: fewer, uneven steps in 20 s). The
// bench has the 60 s case and its spread.
TEST(ClosedLoopIdentify, FitsThePlantUnderFeedbackWhereTheOpenLoopMethodIsBiased) {
  for (const Reference kind : {Reference::kSquare, Reference::kSteps}) {
    const Signals s = closed_loop_log(kind, 3);
    IdentifyOptions two_stage_only;
    two_stage_only.closed_loop.refine = false;
    auto closed = identify(s, nullptr, two_stage_only);
    ASSERT_TRUE(closed) << closed.error().message;
    EXPECT_TRUE(closed->closed_loop.used);
    EXPECT_TRUE(closed->fit.method.starts_with("two-stage(u on r)+")) << closed->fit.method;
    EXPECT_TRUE(contains(closed->report(), "closed loop: yes (auto: the reference 'r' varies)"));
    EXPECT_LT(worst(closed->fit.theta), kind == Reference::kSquare ? 0.06 : 0.15) << closed->fit.theta.transpose();
    IdentifyOptions open_loop;
    open_loop.closed_loop.mode = ClosedLoop::kNo;
    auto open = identify(s, nullptr, open_loop);
    ASSERT_TRUE(open) << open.error().message;
    EXPECT_FALSE(open->closed_loop.used);
    EXPECT_GT(std::abs(rel(open->fit.theta(0), paper::kB0)), 0.15) << open->fit.theta.transpose();
    EXPECT_GT(worst(open->fit.theta), 3.0 * worst(closed->fit.theta));
  }
}

// The direct prediction-error refinement (closed_loop_pem.hpp) is the default after the two-stage start: the measured
// u with a Kalman predictor of an input load, its sigma from the joint information (valid under feedback).
TEST(ClosedLoopIdentify, RefinesTheTwoStageFitByThePredictionErrorMethodAndSaysSo) {
  const Signals s = closed_loop_log(Reference::kSquare, 3);
  auto refined = identify(s, nullptr, {});
  ASSERT_TRUE(refined) << refined.error().message;
  EXPECT_TRUE(refined->closed_loop.refined) << refined->closed_loop.refinement;
  EXPECT_TRUE(refined->fit.method.starts_with("two-stage(u on r)+")) << refined->fit.method;
  EXPECT_TRUE(refined->fit.method.ends_with("+pem(kalman, input load)")) << refined->fit.method;
  const std::string report = refined->report();
  EXPECT_TRUE(contains(report, "refined by the direct prediction-error method (measured u")) << report;
  EXPECT_TRUE(contains(refined->covariance_method, "prediction-error form under feedback"))
      << refined->covariance_method;
  for (int i = 0; i < 3; ++i) {
    EXPECT_TRUE(std::isfinite(refined->fit.std(i)) && refined->fit.std(i) > 0.0) << refined->fit.std.transpose();
  }
  EXPECT_LT(worst(refined->fit.theta), 0.15) << refined->fit.theta.transpose();  // 9.3 %
  IdentifyOptions two_stage_only;
  two_stage_only.closed_loop.refine = false;
  auto two_stage = identify(s, nullptr, two_stage_only);
  ASSERT_TRUE(two_stage) << two_stage.error().message;
  EXPECT_FALSE(two_stage->closed_loop.refined);
  EXPECT_FALSE(contains(two_stage->fit.method, "pem")) << two_stage->fit.method;
  EXPECT_TRUE(contains(two_stage->report(), "not asked: the two-stage fit stands")) << two_stage->report();
  // Random steps (20 s of a load held 50 ms: the input-load model's sigma is wide here; 25 % off, within 3 sigma).
  const Signals steps = closed_loop_log(Reference::kSteps, 3);
  auto on_steps = identify(steps, nullptr, {});
  ASSERT_TRUE(on_steps) << on_steps.error().message;
  EXPECT_TRUE(on_steps->closed_loop.refined) << on_steps->closed_loop.refinement;
  for (int i = 0; i < 3; ++i) {
    const double truth = i == 0 ? paper::kB0 : i == 1 ? paper::kA1 : paper::kA0;
    EXPECT_LT(std::abs(on_steps->fit.theta(i) - truth), 3.0 * on_steps->fit.std(i))
        << i << ": " << on_steps->fit.theta.transpose() << " +- " << on_steps->fit.std.transpose();
  }
}

// Issue 21's reporting of a refined fit: the innovations answer through the loop in future u, which is no model error,
// so independence is tested on past u only and the report says so; and a load that dominates y keeps G simulated on
// the measured u low, so the fit judged (the low-fit warning, --min-fit) is the one-step-ahead prediction fit of the
// innovations predictor, shown beside the simulation fit.
TEST(ClosedLoopIdentify, JudgesARefinedFitByItsPredictorAndTestsItsInnovationsOnPastInputsOnly) {
  const Signals s = closed_loop_log(Reference::kSquare, 3);
  IdentifyOptions strict;
  auto refined = identify(s, nullptr, strict);
  ASSERT_TRUE(refined) << refined.error().message;
  ASSERT_TRUE(refined->closed_loop.refined) << refined->closed_loop.refinement;
  EXPECT_TRUE(refined->residuals.one_sided);
  EXPECT_EQ(refined->residuals.first_lag, 1);  // G strictly proper, the PI acts on y(t) in the same sample
  EXPECT_TRUE(refined->residuals.cross_correlation_pass) << refined->residuals.verdict();
  const std::string report = refined->report();
  EXPECT_TRUE(contains(report, "independent of past u")) << report;
  EXPECT_TRUE(contains(report, "one-sided, lags k >= 1 only: under feedback u responds to past residuals")) << report;
  const double simulation = refined->metrics.fit_percent, prediction = refined->closed_loop.prediction_fit_percent;
  EXPECT_GT(prediction, simulation + 5.0) << simulation << " vs " << prediction;
  EXPECT_TRUE(contains(report, "one-step-ahead prediction by the innovations predictor")) << report;
  EXPECT_TRUE(contains(refined->brief_report(), "% one-step-ahead prediction)")) << refined->brief_report();
  // --min-fit between the two: the prediction fit is judged, so the good fit passes; above both it fails by name.
  strict.min_fit_percent = 0.5 * (simulation + prediction);
  auto judged = identify(s, nullptr, strict);
  EXPECT_TRUE(judged) << judged.error().message;
  strict.min_fit_percent = std::min(100.0, prediction + 1.0);
  auto refused = identify(s, nullptr, strict);
  ASSERT_FALSE(refused);
  EXPECT_EQ(refused.error().code, ErrorCode::kNoAcceptableModel);
  EXPECT_TRUE(contains(refused.error().message, "one-step-ahead prediction fit")) << refused.error().message;
  // The two-stage fit (input u_r, a function of r alone) keeps the two-sided test and the simulation fit.
  IdentifyOptions two_stage_only;
  two_stage_only.closed_loop.refine = false;
  auto two_stage = identify(s, nullptr, two_stage_only);
  ASSERT_TRUE(two_stage) << two_stage.error().message;
  EXPECT_FALSE(two_stage->residuals.one_sided);
  EXPECT_FALSE(contains(two_stage->report(), "one-step-ahead"));
}

// A load updated at a lower rate than the samples (this log's: a new value every 25 samples, as the virtual SEA's
// random load every 10) has an exact model, the load held over that many samples with its phase chosen by the
// criterion (ClosedLoopOptions::load_hold_samples): the periodic Kalman predictor knows when the load may jump. The
// refinement with it is used, names itself in the method and the report, and its G is no worse than the AR(1)'s.
TEST(ClosedLoopPem, ModelsALoadHeldOverKnownSamplesAndNamesIt) {
  const Signals s = closed_loop_log(Reference::kSquare, 3);
  auto ar1 = identify(s, nullptr, {});
  ASSERT_TRUE(ar1) << ar1.error().message;
  IdentifyOptions o;
  o.closed_loop.load_hold_samples = 25;
  auto held = identify(s, nullptr, o);
  ASSERT_TRUE(held) << held.error().message;
  ASSERT_TRUE(held->closed_loop.refined) << held->closed_loop.refinement;
  EXPECT_TRUE(held->fit.method.ends_with("+pem(kalman, input load held 25)")) << held->fit.method;
  EXPECT_TRUE(contains(held->closed_loop.refinement, "load held 25 samples (phase ")) << held->closed_loop.refinement;
  EXPECT_LT(worst(held->fit.theta), worst(ar1->fit.theta) + 0.01)
      << held->fit.theta.transpose() << " vs " << ar1->fit.theta.transpose();
  for (int i = 0; i < 3; ++i) {
    const double truth = i == 0 ? paper::kB0 : i == 1 ? paper::kA1 : paper::kA0;
    EXPECT_LT(std::abs(held->fit.theta(i) - truth), 3.0 * held->fit.std(i))
        << i << ": " << held->fit.theta.transpose() << " +- " << held->fit.std.transpose();
  }
  EXPECT_TRUE(held->residuals.one_sided);
  EXPECT_GT(held->closed_loop.prediction_fit_percent, held->metrics.fit_percent);
}

TEST(ClosedLoopPem, RefusesARecordTooShortForTheRefinement) {
  const Signals s = closed_loop_log(Reference::kSquare, 3);
  auto fit = identify(s, nullptr, {});
  ASSERT_TRUE(fit) << fit.error().message;
  const Eigen::VectorXd u = Eigen::Map<const Eigen::VectorXd>(s.u.data(), 200);
  const Eigen::VectorXd y = Eigen::Map<const Eigen::VectorXd>(s.y.data(), 200);
  auto short_log = refine_under_feedback(u, y, 100, 200, 0.002, fit->fit);
  ASSERT_FALSE(short_log);
  EXPECT_EQ(short_log.error().code, ErrorCode::kTooFewSamples);
  EXPECT_TRUE(contains(short_log.error().message, "too few for the prediction-error refinement"))
      << short_log.error().message;
}

TEST(ClosedLoopIdentify, FitsTheLoopFromReferenceToOutputWhenAsked) {
  const Signals s = closed_loop_log(Reference::kSquare, 4);
  IdentifyOptions o;
  o.closed_loop.model = ClosedLoopModel::kReference;
  o.fit.poles = 3;
  auto r = identify(s, nullptr, o);
  ASSERT_TRUE(r) << r.error().message;
  EXPECT_TRUE(r->fit.method.starts_with("closed-loop(r->y)+")) << r->fit.method;
  EXPECT_GT(r->metrics.fit_percent, 75.0);  // 79.9 %: the load of std 60 moves y too
  // The loop's DC gain is 1 (the PI's integrator), whatever the plant.
  EXPECT_NEAR(r->fit.tf.dc_gain(), 1.0, 0.05);  // 1.026
}

TEST(ClosedLoopIdentify, StaysOpenLoopWithAConstantReferenceAndSaysWhy) {
  Signals s = closed_loop_log(Reference::kSquare, 5);
  for (double& r : s.r) r = 0.25;
  auto r = identify(s, nullptr, {});
  ASSERT_TRUE(r) << r.error().message;
  EXPECT_FALSE(r->closed_loop.used);
  EXPECT_TRUE(contains(r->report(), "closed loop: no (auto: the reference 'r' is constant")) << r->report();
  IdentifyOptions yes;
  yes.closed_loop.mode = ClosedLoop::kYes;
  auto refused = identify(s, nullptr, yes);
  ASSERT_FALSE(refused);
  EXPECT_EQ(refused.error().code, ErrorCode::kBadData);
  EXPECT_TRUE(contains(refused.error().message, "loop.csv: --closed-loop yes needs a reference column that varies"))
      << refused.error().message;
  s.r.clear();
  auto none = identify(s, nullptr, yes);
  ASSERT_FALSE(none);
  EXPECT_TRUE(contains(none.error().message, "the log has no column 'r'")) << none.error().message;
}

TEST(ClosedLoopIdentify, RefusesASingleSineReferenceNamingIt) {
  const Signals s = closed_loop_log(Reference::kSine, 6);
  auto r = identify(s, nullptr, {});
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().code, ErrorCode::kNotExcited);
  EXPECT_TRUE(contains(r.error().message, "reference r has")) << r.error().message;
  EXPECT_TRUE(contains(r.error().message, "near 0.488")) << r.error().message;  // 0.5 Hz in the periodogram's bin
}

TEST(ReferenceProjection, KeepsThePartOfUThatTheReferenceExplains) {
  const Signals s = closed_loop_log(Reference::kSteps, 7);
  const Eigen::VectorXd u = Eigen::Map<const Eigen::VectorXd>(s.u.data(), static_cast<Eigen::Index>(s.u.size()));
  const Eigen::VectorXd r = Eigen::Map<const Eigen::VectorXd>(s.r.data(), static_cast<Eigen::Index>(s.r.size()));
  auto p = project_on_reference(u, r, 0.002);
  ASSERT_TRUE(p) << p.error().message;
  EXPECT_EQ(p->fir_taps, 500 + 62 + 1);  // 1 s of taps (more than a 100th of 20 s), an eighth ahead, the sample
  EXPECT_EQ(p->fit_from, 500);
  EXPECT_GT(p->explained_percent, 10.0);
  EXPECT_LT(p->explained_percent, 99.0);  // the load's share stays out
  auto few = project_on_reference(u.head(100), r.head(100), 0.002);
  ASSERT_FALSE(few);
  EXPECT_EQ(few.error().code, ErrorCode::kTooFewSamples);
}

}  // namespace
}  // namespace sea::identify
