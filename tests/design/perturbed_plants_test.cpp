// Plants that are not the model: prediction_plants' cases carry the simulator's non-idealities, the margin
// against each linear one is the Q(s) small-gain margin on that plant, and the recommended design (implicit
// law, D floor, Q at 8.3 Hz) stays bounded on all of them with max|e1| within 2x of its nominal value.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <numbers>

#include "design_test_support.hpp"
#include "sea/design/dob_filter.hpp"
#include "sea/design/prediction.hpp"

namespace sea::design {
namespace {

DesignOptions recommended() {
  DesignOptions o;
  o.switching = device::Switching::kImplicit;
  o.d_floor = 57.0;
  o.q_cutoff_hz = 8.3;
  o.noise_std = 0.002;
  return o;
}

const PlantCase& find(const std::vector<PlantCase>& plants, const std::string& name) {
  for (const auto& p : plants) {
    if (p.name == name) return p;
  }
  ADD_FAILURE() << "no plant " << name;
  return plants.front();
}

TEST(PerturbedPlants, EachCaseIsTheNominalPlantWithOneNonIdealitySwitchedOn) {
  auto d = design_controller(testing::paper_plant(), recommended());
  ASSERT_TRUE(d);
  const auto plants = prediction_plants(*d);
  ASSERT_EQ(plants.size(), 6u);  // no sigmas: nominal, k +-30 %, friction, fast mode, delay
  const auto& nominal = plants.front().config;
  EXPECT_EQ(plants.front().name, "nominal");
  EXPECT_NEAR(find(plants, "k +30 %").config.stiffness_n_per_m, 1.3 * nominal.stiffness_n_per_m, 1e-9);
  EXPECT_NEAR(find(plants, "k -30 %").config.stiffness_n_per_m, 0.7 * nominal.stiffness_n_per_m, 1e-9);
  EXPECT_EQ(find(plants, "friction 10").config.friction.coulomb_positive, kCoulombFriction);
  EXPECT_EQ(find(plants, "mode 35 Hz z 0.2").config.fast_mode_hz, 35.0);
  EXPECT_EQ(find(plants, "mode 35 Hz z 0.2").config.fast_mode_damping, 0.2);
  EXPECT_TRUE(find(plants, "+1 sample delay").config.one_sample_delay);
  for (const auto& p : plants) EXPECT_TRUE(p.config.validate()) << p.name;
}

TEST(PerturbedPlants, TheMarginOnTheNominalPlantIsTheDesignsAndShrinksOnEachLinearChange) {
  auto d = design_controller(testing::paper_plant(), recommended());
  ASSERT_TRUE(d);
  const auto plants = prediction_plants(*d);
  // No parameter sigmas: the design's Delta is the sample-and-hold delay alone, as on the nominal plant.
  const double nominal = plant_peak_delta_q(*d, plants.front().config);
  EXPECT_NEAR(nominal, d->q_margins.peak_delta_q, 1e-6);
  for (const char* name : {"k +30 %", "k -30 %", "mode 35 Hz z 0.2", "+1 sample delay"}) {
    const double peak = plant_peak_delta_q(*d, find(plants, name).config);
    EXPECT_GT(peak, nominal) << name;
    EXPECT_LT(peak, 1.0) << name;  // small-gain robust stability of the DOB loop holds there
  }
  // A softer spring is the largest change to |Pn| at low frequency: |Delta| = 0.3 a0 / |s^2 + a1 s + 0.7 a0|.
  EXPECT_GT(plant_peak_delta_q(*d, find(plants, "k -30 %").config),
            plant_peak_delta_q(*d, find(plants, "k +30 %").config));
}

// The plant's own Delta = G_true e^{-s tau} / Pn - 1 times Q, on a grid five times finer than the tool's.
double reference_peak(const Design& d, const plant::PlantConfig& p) {
  const double t = 1.0 / d.options.sample_rate_hz;
  const double tau = 0.5 * t + (p.one_sample_delay ? t : 0.0);
  const auto q = butterworth_q(d.q_order, d.q_margins.cutoff_hz);
  double peak = 0.0;
  for (double f : log_spaced(0.01, 0.5 / t, 2000)) {
    const std::complex<double> s(0.0, 2.0 * std::numbers::pi * f);
    std::complex<double> g = p.b0() / (s * s + p.a1() * s + p.a0());
    if (p.fast_mode_hz > 0.0) {
      const double wn = 2.0 * std::numbers::pi * p.fast_mode_hz;
      g *= wn * wn / (s * s + 2.0 * p.fast_mode_damping * wn * s + wn * wn);
    }
    peak = std::max(peak, std::abs((g * std::exp(-s * tau) / d.nominal.plant.eval(s) - 1.0) * q.eval(s)));
  }
  return peak;
}

TEST(PerturbedPlants, TheMarginOnAPlantIsThatPlantsOwnDeltaNotTheDesignsCoveringMode) {
  // A covering mode in the design's Delta (configs' extra_mode_hz) that none of the plants has: it lowers the
  // design's margin, not the margin on a plant without it.
  DesignOptions o = recommended();
  const double wn = 2.0 * std::numbers::pi * 40.0;
  o.extra_dynamics.num = Eigen::VectorXd::Constant(1, wn * wn);
  o.extra_dynamics.den = Eigen::Vector3d(1.0, 2.0 * 0.1 * wn, wn * wn);
  auto covered = design_controller(testing::paper_plant(), o);
  auto plain = design_controller(testing::paper_plant(), recommended());
  ASSERT_TRUE(covered && plain);
  const auto plants = prediction_plants(*covered);
  EXPECT_GT(covered->q_margins.peak_delta_q, plain->q_margins.peak_delta_q + 0.05);
  EXPECT_NEAR(plant_peak_delta_q(*covered, plants.front().config), plain->q_margins.peak_delta_q, 1e-3);
  for (const auto& pc : plants) {
    if (pc.config.friction.active()) continue;
    const double ref = reference_peak(*covered, pc.config);
    EXPECT_NEAR(plant_peak_delta_q(*covered, pc.config), ref, 0.01 * ref) << pc.name;
  }
}

TEST(PerturbedPlants, TheRecommendedDesignStaysBoundedWithinTwiceItsNominalErrorOnEveryPlant) {
  auto d = design_controller(testing::paper_plant(), recommended());
  ASSERT_TRUE(d);
  const Scenario s{.noise_std = 0.002, .full_state = false};
  const auto margins = plant_margins(*d, prediction_plants(*d), s);
  ASSERT_EQ(margins.size(), 6u);
  EXPECT_LT(margins.front().metrics.max_abs_e, 0.2);
  for (const auto& m : margins) {
    EXPECT_TRUE(m.bounded) << m.plant;
    EXPECT_LT(m.e_ratio, 2.0) << m.plant;
    EXPECT_NEAR(m.e_ratio, m.metrics.max_abs_e / margins.front().metrics.max_abs_e, 1e-12) << m.plant;
    EXPECT_EQ(m.metrics.saturation_time_s, 0.0) << m.plant;
    EXPECT_EQ(m.nonlinear, m.plant == "friction 10");
  }
}

TEST(PerturbedPlants, AnUnboundedLoopIsReportedAsSuch) {
  // State feedback with poles far too fast for a one-sample sensor delay and no actuator limit to hold it: the
  // delayed plant runs away.
  DesignOptions o;
  o.poles = {-600.0, -700.0};
  o.u_max = 1e9;
  o.ismc = false;
  o.dob = false;
  o.dmax_policy = device::DmaxPolicy::kFixed;
  o.y_max = 100.0;
  auto d = design_controller(testing::paper_plant(), o);
  ASSERT_TRUE(d) << d.error().message;
  Scenario s = paper_scenario();
  s.full_state = false;
  const auto plants = prediction_plants(*d);
  const auto margins = plant_margins(*d, plants, s);
  EXPECT_TRUE(margins.front().bounded);
  EXPECT_FALSE(margins.back().bounded) << margins.back().plant << " max|e1| " << margins.back().metrics.max_abs_e;
}

}  // namespace
}  // namespace sea::design
