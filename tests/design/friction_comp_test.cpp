// Friction in the design (friction_comp.hpp): the compensation switch, the band from the estimator's noise, the
// prediction plants with the model's friction, and the compensated loop on a friction plant.
#include "sea/design/friction_comp.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "sea/design/design.hpp"
#include "sea/design/prediction.hpp"
#include "support/design_fixtures.hpp"
#include "support/plant_fixtures.hpp"

namespace sea::design {
namespace {

// The recommended design's estimator (Kalman ESO with the jump detector, ISMC saturation, fixed D 60) at the
// virtual SEA's sensor noise (configs/sim.json: 0.002, a 12-bit ADC over 20).
DesignOptions recommended(const plant::FrictionLaw& friction = {}) {
  DesignOptions o = sea::test::recommended_design_options();
  o.noise_std = 0.002;
  o.adc_step = 20.0 / 4096.0;
  o.friction = friction;
  return o;
}

Design designed(const DesignOptions& o) {
  auto d = design_controller(test::paper_plant(), o);
  EXPECT_TRUE(d) << d.error().message;
  return d ? *d : Design{};
}

TEST(FrictionDesign, AutoCompensatesTheModelsCoulombLevelsAndNothingWithoutFriction) {
  const Design with = designed(recommended(plant::FrictionLaw{15.0, 12.0, 3.0, 0.0}));
  EXPECT_TRUE(with.friction_compensated);
  EXPECT_EQ(with.params.coulomb_positive, 15.0f);
  EXPECT_EQ(with.params.coulomb_negative, 12.0f);
  EXPECT_GT(with.params.friction_band, 0.0f);
  EXPECT_EQ(device::validate(with.params), device::ParamError::kOk);
  // Every controller of the comparison table carries it, each with its own estimator's band.
  for (const auto& v : comparison_variants(with)) {
    const device::ControllerParams p = variant_params(with, v);
    EXPECT_EQ(p.coulomb_positive, 15.0f) << v.name;
    EXPECT_GT(p.friction_band, 0.0f) << v.name;
  }
  const Design without = designed(recommended());
  EXPECT_FALSE(without.friction_compensated);
  EXPECT_EQ(without.params.coulomb_positive, 0.0f);
  EXPECT_EQ(without.params.friction_band, 0.0f);
}

TEST(FrictionDesign, OffLeavesTheDeviceLinearButThePredictionPlantsKeepTheFriction) {
  DesignOptions o = recommended(plant::FrictionLaw::coulomb(15.0));
  o.friction_compensation = FrictionCompensation::kOff;
  const Design d = designed(o);
  EXPECT_FALSE(d.friction_compensated);
  EXPECT_EQ(d.params.coulomb_positive, 0.0f);
  const auto plants = prediction_plants(d);
  ASSERT_FALSE(plants.empty());
  for (const auto& pc : plants) {
    EXPECT_GE(pc.config.friction.coulomb_positive, 15.0) << pc.name;
  }
  // The plant that is not the model has more friction than the model.
  bool more = false;
  for (const auto& pc : plants)
    more = more || (pc.name == "friction +10" && pc.config.friction.coulomb_negative == 25.0);
  EXPECT_TRUE(more);
}

TEST(FrictionDesign, OnWithoutFrictionOrANegativeLevelIsRefusedByName) {
  DesignOptions on = recommended();
  on.friction_compensation = FrictionCompensation::kOn;
  auto v = on.validate();
  ASSERT_FALSE(v);
  EXPECT_EQ(v.error().message.rfind("friction_compensation: on, but the model has no Coulomb friction", 0), 0u);
  DesignOptions bad = recommended(plant::FrictionLaw{15.0, -1.0, 0.0, 0.0});
  v = bad.validate();
  ASSERT_FALSE(v);
  EXPECT_EQ(v.error().message, "model: friction.coulomb_negative: -1 must be a finite value >= 0");
}

// The band's noise figure against a Monte Carlo of the same estimator: the error e+ = (I - L c) A e - L w driven
// by white noise of the design's variance, 200 000 samples (a 1 % standard error on the variance).
TEST(FrictionDesign, TheVelocityNoiseIsTheEstimatorsErrorUnderTheSensorNoise) {
  const Design d = designed(recommended(plant::FrictionLaw::coulomb(15.0)));
  const device::ControllerParams& p = d.params;
  const double r = d.friction_measurement_var;
  const Eigen::Matrix3d a{{p.a_d[0][0], p.a_d[0][1], p.b_d[0]}, {p.a_d[1][0], p.a_d[1][1], p.b_d[1]}, {0, 0, 1}};
  const Eigen::RowVector3d c{p.c[0], 0.0, 0.0};
  const Eigen::Vector3d l{p.observer_l[0], p.observer_l[1], p.eso_l_d};
  const Eigen::Matrix3d f = (Eigen::Matrix3d::Identity() - l * c) * a;
  std::mt19937_64 rng(42);
  std::normal_distribution<double> w(0.0, std::sqrt(r));
  Eigen::Vector3d e = Eigen::Vector3d::Zero();
  double sum2 = 0.0;
  const int n = 200000;
  for (int k = 0; k < n + 5000; ++k) {
    e = f * e - l * w(rng);
    if (k >= 5000) sum2 += e(1) * e(1);
  }
  const double mc = std::fabs(static_cast<double>(p.c[0])) * std::sqrt(sum2 / n);
  EXPECT_NEAR(velocity_noise_std(p, r), mc, 0.02 * mc);
  EXPECT_NEAR(d.friction_band, kFrictionBandSigmas * d.friction_velocity_std, 1e-6 * d.friction_band);
  // Linear in the noise's std.
  EXPECT_NEAR(velocity_noise_std(p, 4.0 * r), 2.0 * velocity_noise_std(p, r), 1e-9);
}

TEST(FrictionDesign, TheFilteredDerivativesNoiseIsItsFiltersGain) {
  DesignOptions o;
  o.estimator = device::Estimator::kFilteredDerivative;
  o.noise_std = 0.002;
  o.friction = plant::FrictionLaw::coulomb(10.0);
  const Design d = designed(o);
  const double q = static_cast<double>(d.params.deriv_pole);
  EXPECT_NEAR(d.friction_velocity_std, 0.002 * 1000.0 * (1.0 - q) * std::sqrt(2.0 / (1.0 + q)), 1e-9);
}

// On the paper's plant with Coulomb friction 15 and the virtual SEA's sensor (y measured), true-state max|e1|
// (tests/bench/friction_compensation_figures.cpp has the figures): tracking a reference step, where friction
// holds the mass back, the compensated design follows the nominal loop closer than the uncompensated one; under
// the d = 200 load step (where friction damps the excursion, so compensating it costs a little) it stays within
// 1.15x of the linear design on the plant without friction.
TEST(FrictionDesign, CompensationHelpsTrackingAndCostsTheLoadStepLittle) {
  const DesignOptions on = recommended(plant::FrictionLaw::coulomb(15.0));
  DesignOptions off = on;
  off.friction_compensation = FrictionCompensation::kOff;
  const Design d_on = designed(on);
  const Design d_off = designed(off);
  const Design d_linear = designed(recommended());
  const auto plants = prediction_plants(d_on);
  ASSERT_FALSE(plants.empty());
  const auto linear_plants = prediction_plants(d_linear);
  Scenario step;
  step.full_state = false;
  step.noise_std = 0.002;
  step.adc_bits = 12;
  step.adc_range = 20.0;
  Scenario track = step;
  track.disturbance = {};
  track.reference_amplitude = 1.0;
  track.reference_start_s = 0.5;
  track.duration_s = 3.0;
  const auto max_e = [](const Design& d, const plant::PlantConfig& plant, const Scenario& sc) {
    return trace_metrics(simulate_loop(d.params, plant, sc)).max_abs_e;
  };
  EXPECT_LT(max_e(d_on, plants[0].config, track), 0.8 * max_e(d_off, plants[0].config, track));
  EXPECT_LT(max_e(d_on, plants[0].config, step), 1.15 * max_e(d_linear, linear_plants[0].config, step));
}

// choose_friction_share on the same plant and sensor: the feed-forward acts on an estimated velocity that lags the
// mass, so the whole F_c over-pushes at every stop and reversal and cancels the friction that damped the load step's
// excursion. The share kept (of 0.1..1) does better than the whole F_c on both the load step and a reference step,
// every controller of the table carries it, and the load step stays within 1.1x of the linear design on the plant
// without friction (the issue asks 1.15x).
TEST(FrictionDesign, TheChosenShareOfFcBeatsTheWholeFcOnTheLoadStepAndOnTracking) {
  Design d = designed(recommended(plant::FrictionLaw{15.0, 12.0, 0.0, 0.0}));
  const Design whole = d;
  const auto plants = prediction_plants(d);
  ASSERT_FALSE(plants.empty());
  Scenario step;
  step.full_state = false;
  step.noise_std = 0.002;
  step.adc_bits = 12;
  step.adc_range = 20.0;
  choose_friction_share(&d, plants[0].config, step);
  ASSERT_EQ(d.friction_trials.size(), static_cast<size_t>(kFrictionShareSteps));
  EXPECT_DOUBLE_EQ(d.friction_trials.front().share, 0.1);
  EXPECT_DOUBLE_EQ(d.friction_trials.back().share, 1.0);
  EXPECT_GT(d.friction_share, 0.0);
  EXPECT_LT(d.friction_share, 1.0);
  EXPECT_FLOAT_EQ(d.params.coulomb_positive, static_cast<float>(d.friction_share * 15.0));
  EXPECT_FLOAT_EQ(d.params.coulomb_negative, static_cast<float>(d.friction_share * 12.0));
  EXPECT_EQ(d.params.friction_band, whole.params.friction_band);
  EXPECT_EQ(device::validate(d.params), device::ParamError::kOk);
  for (const auto& v : comparison_variants(d)) {
    EXPECT_FLOAT_EQ(variant_params(d, v).coulomb_positive, d.params.coulomb_positive) << v.name;
  }
  // The kept trial is the least of load + tracking, and it beats the whole F_c on each.
  const FrictionShareTrial* kept = nullptr;
  for (const auto& t : d.friction_trials) {
    if (t.share == d.friction_share) kept = &t;
  }
  ASSERT_NE(kept, nullptr);
  for (const auto& t : d.friction_trials) EXPECT_LE(kept->cost(), t.cost()) << t.share;
  const FrictionShareTrial& full = d.friction_trials.back();
  EXPECT_LT(kept->load_max_e1, full.load_max_e1);
  EXPECT_LT(kept->track_max_e1, 0.9 * full.track_max_e1);
  // Against the linear design on the plant without friction, the same scenario and seeds.
  const Design linear = designed(recommended());
  double linear_e = 0.0;
  for (int i = 0; i < kFrictionShareSeeds; ++i) {
    Scenario sc = step;
    sc.seed = step.seed + static_cast<uint64_t>(i);
    linear_e += trace_metrics(simulate_loop(linear.params, prediction_plants(linear).at(0).config, sc)).max_abs_e;
  }
  EXPECT_LT(kept->load_max_e1, 1.1 * linear_e / kFrictionShareSeeds);
}

TEST(FrictionDesign, ChoosingAShareLeavesADesignWithoutCompensationAlone) {
  DesignOptions o = recommended(plant::FrictionLaw::coulomb(15.0));
  o.friction_compensation = FrictionCompensation::kOff;
  Design d = designed(o);
  Scenario step;
  step.full_state = false;
  choose_friction_share(&d, prediction_plants(d).at(0).config, step);
  EXPECT_TRUE(d.friction_trials.empty());
  EXPECT_EQ(d.friction_share, 1.0);
  EXPECT_EQ(d.params.coulomb_positive, 0.0f);
}

}  // namespace
}  // namespace sea::design
