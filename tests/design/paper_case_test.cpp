// The paper's case at 1 kHz (x0 = 0, d = 200 from t = 1 s, 6 s, full state measured as in the paper's
// simulation), run through the device's own controller_step against sea::plant::Plant: the figures the issue
// expects. e1 = x1 minus the nominal closed-loop x1 (here 0: r = 0, x0 = 0).
#include <gtest/gtest.h>

#include "design_test_support.hpp"
#include "sea/design/design.hpp"
#include "sea/design/prediction.hpp"

namespace sea::design {
namespace {

Metrics run(const VariantSpec& v, const DesignOptions& o = {}) {
  auto d = design_controller(testing::paper_plant(), o);
  EXPECT_TRUE(d) << d.error().message;
  const auto plant = plant_from_model(testing::paper_plant());
  EXPECT_TRUE(plant.has_value());
  return trace_metrics(simulate_loop(variant_params(*d, v), *plant, paper_scenario()));
}

using device::DmaxPolicy;
using device::Switching;

TEST(PaperCase, StateFeedbackAloneLeavesTheStaticDeflection) {
  const Metrics m = run({"sf", false, false, Switching::kSign, DmaxPolicy::kFixed});
  EXPECT_NEAR(m.max_abs_e, 10.0, 0.05);  // d / (a0 + k1) = 200 / 20
  EXPECT_NEAR(m.steady_state_e, 10.0, 0.05);
}

TEST(PaperCase, IsmcWithDmax250HoldsTheNominalTrajectoryButChatters) {
  const Metrics m = run({"ismc", true, false, Switching::kSign, DmaxPolicy::kFixed});
  EXPECT_LE(m.max_abs_e, 0.016);
  EXPECT_NEAR(m.hf_rms_u, 140.0, 10.0);
}

TEST(PaperCase, IsmcDobWithThe015RuleLosesSlidingWhileTheEstimateRises) {
  const Metrics m = run({"ismc+dob", true, true, Switching::kSign, DmaxPolicy::kDobRatio});
  EXPECT_NEAR(m.max_abs_e, 0.55, 0.05);
  // The issue expects about 27-30; we get 26.3 (whole-record RMS above 20 Hz: the chattering of +-0.15 * 200
  // lasts 5 of the 6 s, 30 * sqrt(5/6) = 27.4, minus what the 4th-order zero-phase high-pass removes).
  EXPECT_GT(m.hf_rms_u, 24.0);
  EXPECT_LT(m.hf_rms_u, 31.0);
}

TEST(PaperCase, ImplicitLawKeepsAccuracyWithoutChattering) {
  const Metrics m = run({"ismc implicit", true, false, Switching::kImplicit, DmaxPolicy::kFixed});
  EXPECT_LE(m.max_abs_e, 0.02);
  EXPECT_LT(m.tv_u_per_s, 100.0);
}

// Issue 11's full-state aim: one design beats both paper variants at once (ISMC sign 0.0145 / 136, ISMC+DOB with
// the 0.15 rule 0.545 / 26). The implicit law with the fixed D of 250 plus the paper's DOB: the DOB takes the
// step out of the sliding variable's offset (s2 = (B_d)_n (d - d_e) under the implicit law alone), so the error
// the one-sample lag leaves decays instead of staying.
TEST(PaperCase, ImplicitLawWithTheDobAndAFixedDBeatsBothPaperVariantsWithTheStateMeasured) {
  const Metrics m = run({"ismc+dob implicit, D 250", true, true, Switching::kImplicit, DmaxPolicy::kFixed});
  const Metrics sign = run({"ismc", true, false, Switching::kSign, DmaxPolicy::kFixed});
  const Metrics paper = run({"ismc+dob", true, true, Switching::kSign, DmaxPolicy::kDobRatio});
  EXPECT_LE(m.max_abs_e, 0.016);
  EXPECT_LE(m.hf_rms_u, 5.0);
  EXPECT_LT(m.max_abs_e, sign.max_abs_e);
  EXPECT_LT(m.hf_rms_u, paper.hf_rms_u);
}

TEST(PaperCase, AFloorOnDmaxRestoresSlidingAtTheCostOfChattering) {
  DesignOptions o;
  o.d_floor = 250.0;
  const Metrics floor = run({"ismc+dob", true, true, Switching::kSign, DmaxPolicy::kDobRatio}, o);
  const Metrics pure = run({"ismc+dob", true, true, Switching::kSign, DmaxPolicy::kDobRatio});
  EXPECT_LT(floor.max_abs_e, 0.1 * pure.max_abs_e);
  EXPECT_GT(floor.hf_rms_u, pure.hf_rms_u);
}

TEST(PaperCase, ObserverWithDobStillRejectsTheDisturbance) {
  // On a real SEA only y is measured: the observer (predicting with u + d_e) keeps ISMC+DOB within 0.4 where
  // state feedback alone deviates by several units.
  auto d = design_controller(testing::paper_plant(), {});
  ASSERT_TRUE(d);
  Scenario s = paper_scenario();
  s.full_state = false;
  const auto plant = *plant_from_model(testing::paper_plant());
  const Metrics sf = trace_metrics(
      simulate_loop(variant_params(*d, {"sf", false, false, Switching::kSign, DmaxPolicy::kFixed}), plant, s));
  const Metrics both = trace_metrics(simulate_loop(d->params, plant, s));
  EXPECT_LT(both.max_abs_e, 0.4);
  EXPECT_GT(sf.max_abs_e, 10.0 * both.max_abs_e);
}

TEST(PaperCase, PredictionTableCoversEveryControllerOnEveryPlant) {
  DesignOptions o;
  o.sigmas = {{"b0", 0.01}, {"a1", 0.2}, {"a0", 0.5}};
  auto d = design_controller(testing::paper_plant(), o);
  ASSERT_TRUE(d);
  const auto plants = prediction_plants(*d);
  // nominal, -3 sigma, +3 sigma, stiffness +-30 %, friction, fast mode, +1 sample delay
  ASSERT_EQ(plants.size(), 8u);
  const auto rows = prediction_table(*d, plants, paper_scenario());
  EXPECT_EQ(rows.size(), plants.size() * (comparison_variants().size() + 1));
}

}  // namespace
}  // namespace sea::design
