// sea-identify's friction fit on the virtual SEA (sea::plant::Plant, an independent integrator) with friction, and
// on linear logs: the issue's aims with the defaults (--friction auto), the decision, and what the report says.
#include "sea/identify/friction_fit.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "chirp_data.hpp"
#include "friction_data.hpp"
#include "sea/identify/identify.hpp"
#include "support/paper.hpp"

namespace sea::identify {
namespace {

namespace paper = sea::test::paper;
using testing::FrictionLog;
using testing::make_friction_log;

bool contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

double rel(double est, double truth) { return std::abs(est - truth) / std::abs(truth); }

IdentifyResult identify_with(const Signals& s, FrictionChoice choice) {
  IdentifyOptions o;
  o.friction = choice;
  auto r = identify(s, nullptr, o);
  EXPECT_TRUE(r) << r.error().message;
  return r ? std::move(*r) : IdentifyResult{};
}

bool any_warning(const IdentifyResult& r, const std::string& part) {
  for (const auto& w : r.warnings) {
    if (contains(w, part)) return true;
  }
  return false;
}

TEST(FrictionFit, FindsCoulombFrictionOnTheVirtualSeaWithinTheIssuesAims) {
  // The issue's case: Coulomb 15 under sea-chirp's 60 s sweep at amplitude 50 (the linear fit's b0 is 33 % low).
  FrictionLog log;
  log.friction = plant::FrictionLaw::coulomb(15.0);
  const IdentifyResult r = identify_with(make_friction_log(log), FrictionChoice::kAuto);
  ASSERT_TRUE(r.friction.fit) << r.friction.decision;
  EXPECT_STREQ(r.friction.model(), "coulomb");
  EXPECT_LT(rel(r.fit.theta(0), paper::kB0), 0.03);
  EXPECT_LT(rel(r.fit.theta(1), paper::kA1), 0.03);
  EXPECT_LT(rel(r.fit.theta(2), paper::kA0), 0.03);
  const plant::FrictionLaw f = r.friction.fit->law();
  EXPECT_LT(rel(f.coulomb_positive, 15.0), 0.15);
  EXPECT_TRUE(f.symmetric());
  // Each estimate within 4 of its sigmas of the truth: the sigmas mean something.
  EXPECT_LT(std::abs(f.coulomb_positive - 15.0), 4.0 * r.friction.fit->law_std().coulomb_positive);
  EXPECT_LT(std::abs(r.fit.theta(0) - paper::kB0), 4.0 * r.fit.std(0));
  // The model explains the data: its residuals no longer correlate with the input, nothing blames order or delay.
  EXPECT_TRUE(r.residuals.cross_correlation_pass) << r.residuals.verdict();
  EXPECT_FALSE(any_warning(r, "(order, delay)"));
  const std::string report = r.report();
  EXPECT_TRUE(contains(report, "friction:    coulomb: a Coulomb friction model lowers BIC by")) << report;
  EXPECT_TRUE(contains(report, "  Fc ")) << report;
  EXPECT_TRUE(contains(r.brief_report(), "with coulomb friction F_c 1")) << r.brief_report();
}

TEST(FrictionFit, FindsStictionAndAStribeckCurveWithinTheIssuesAims) {
  // Stiction 8 above Coulomb 10 falling over v_s = 0.1 y/s: the chirp's speed is 0.4-1.6 y/s, so the curve shows
  // around each reversal. A 20 s sweep (the aims are the issue's 5 % / 25 %; friction_fit_bench runs the 60 s one).
  FrictionLog log;
  log.friction = {10.0, 10.0, 8.0, 0.1};
  log.duration_s = 20.0;
  const IdentifyResult r = identify_with(make_friction_log(log), FrictionChoice::kAuto);
  ASSERT_TRUE(r.friction.fit) << r.friction.decision;
  EXPECT_STREQ(r.friction.model(), "stribeck") << r.friction.decision;
  EXPECT_LT(rel(r.fit.theta(0), paper::kB0), 0.05);
  EXPECT_LT(rel(r.fit.theta(1), paper::kA1), 0.05);
  EXPECT_LT(rel(r.fit.theta(2), paper::kA0), 0.05);
  const plant::FrictionLaw f = r.friction.fit->law();
  EXPECT_LT(rel(f.coulomb_positive, 10.0), 0.25);
  EXPECT_LT(rel(f.stiction, 8.0), 0.25);
  EXPECT_LT(rel(f.stribeck_velocity, 0.1), 0.25);
  EXPECT_GT(r.friction.fit->law_std().stribeck_velocity, 0.0);
}

TEST(FrictionFit, DoesNotInventFrictionOnALinearPlant) {
  // The identification tests' chirp through the exact linear plant: auto keeps the linear model and says why.
  testing::ChirpLog c;
  const IdentifyResult r = identify_with(testing::make_chirp_log(testing::paper_plant(), c), FrictionChoice::kAuto);
  EXPECT_FALSE(r.friction.fit) << r.friction.decision;
  EXPECT_TRUE(contains(r.friction.decision, "none: a Coulomb friction model lowers BIC by")) << r.friction.decision;
  ASSERT_TRUE(r.friction.bic_gain);
  EXPECT_LT(*r.friction.bic_gain, 0.0);
  EXPECT_TRUE(contains(r.report(), "friction:    none:"));
}

TEST(FrictionFit, WithFrictionNoneTheReportNamesFrictionNotOrderOrDelay) {
  FrictionLog log;
  log.friction = plant::FrictionLaw::coulomb(15.0);
  log.duration_s = 20.0;
  const IdentifyResult r = identify_with(make_friction_log(log), FrictionChoice::kNone);
  EXPECT_FALSE(r.friction.fit);
  EXPECT_FALSE(r.residuals.cross_correlation_pass);
  EXPECT_TRUE(any_warning(r, "FRICTION explains it")) << r.report();
  EXPECT_TRUE(any_warning(r, "try --friction auto")) << r.report();
  EXPECT_FALSE(any_warning(r, "(order, delay)")) << r.report();
}

TEST(FrictionFit, ForcedCoulombOnALinearPlantFindsAlmostNone) {
  testing::ChirpLog c;
  c.duration_s = 20.0;
  const IdentifyResult r = identify_with(testing::make_chirp_log(testing::paper_plant(), c), FrictionChoice::kCoulomb);
  ASSERT_TRUE(r.friction.fit);
  const plant::FrictionLaw f = r.friction.fit->law();
  EXPECT_LT(f.coulomb_positive, 4.0 * r.friction.fit->law_std().coulomb_positive + 1e-9) << r.friction.decision;
  EXPECT_LT(rel(r.fit.theta(0), paper::kB0), 0.01);
}

TEST(FrictionFit, RefusesCoulombOrStribeckForAnotherStructure) {
  IdentifyOptions o;
  o.friction = FrictionChoice::kCoulomb;
  o.fit.poles = 3;
  ASSERT_TRUE(o.validate());
  EXPECT_TRUE(contains(*o.validate(), "--friction coulomb: the friction model is fitted for 2 poles and 0 zeros only"))
      << *o.validate();
  o.fit.poles = 2;
  o.friction = FrictionChoice::kStribeck;
  o.orders = OrderRange{1, 3};
  ASSERT_TRUE(o.validate());
  EXPECT_TRUE(contains(*o.validate(), "not with --orders"));
  o.friction = FrictionChoice::kAuto;
  EXPECT_FALSE(o.validate());
}

}  // namespace
}  // namespace sea::identify
