// The jump-aware Kalman ESO against the paper's ISMC+DOB on the virtual SEA as sea-design predicts it: the
// plant and sensor of configs/sim.json (noise 0.002, 12-bit ADC over 20), y measured, the paper's test
// (d = 200 step at 1 s), the design of configs/design.json with the estimator, ISMC and D of
// the recommended design (kalman-eso with the jump detector, ISMC saturation, fixed D 60) and the
// perturbed plants of issue 11 (stiffness +-30 %, Coulomb friction, a 35 Hz mode with zeta 0.2, one sample of
// sensor delay). Worst case over noise seeds.
#include <gtest/gtest.h>

#include <algorithm>
#include <string>

#include "sea/design/design.hpp"
#include "sea/design/prediction.hpp"
#include "sea/io/design_config_json.hpp"
#include "sea/io/plant_config_json.hpp"
#include "support/paper.hpp"

namespace paper = sea::test::paper;

namespace sea {
namespace {

struct Worst {
  double max_e1 = 0.0;
  double hf_rms_u = 0.0;
};

Worst worst_over_seeds(const device::ControllerParams& p, const plant::PlantConfig& plant, int seeds,
                       const plant::DisturbanceConfig& load = design::Scenario{}.disturbance) {
  design::Scenario sc{.name = "paper, y measured", .disturbance = load, .full_state = false};
  Worst w;
  for (int s = 1; s <= seeds; ++s) {
    sc.seed = static_cast<uint64_t>(s);
    const design::Metrics m = design::trace_metrics(design::simulate_loop(p, plant, sc));
    w.max_e1 = std::max(w.max_e1, m.max_abs_e);
    w.hf_rms_u = std::max(w.hf_rms_u, m.hf_rms_u);
  }
  return w;
}

struct Fixture {
  plant::PlantConfig sim;
  device::ControllerParams paper;
  device::ControllerParams eso;
};

Fixture designs() {
  Fixture f;
  auto sim = io::read_plant_config(std::string(SEA_SOURCE_DIR) + "/configs/sim.json");
  EXPECT_TRUE(sim) << sim.error().message;
  f.sim = *sim;
  auto cfg = io::read_design_config(std::string(SEA_SOURCE_DIR) + "/configs/design.json");
  EXPECT_TRUE(cfg) << cfg.error().message;
  lti::TransferFunction g;
  g.num = Eigen::VectorXd::Constant(1, paper::kB0);
  g.den = Eigen::Vector3d(1.0, paper::kA1, paper::kA0);
  design::DesignOptions o = cfg->options;
  o.noise_std = f.sim.noise_std;  // what sea-identify reports as model.json's noise_std
  auto paper = design::design_controller(g, o);
  EXPECT_TRUE(paper) << paper.error().message;
  f.paper = paper->params;
  o.estimator = device::Estimator::kKalmanEso;
  o.dob = false;
  o.adc_step = f.sim.adc_range / 4096.0;
  o.eso_intensity = 10.0;
  o.switching = device::Switching::kSaturation;
  o.dmax_policy = device::DmaxPolicy::kFixed;
  o.d_max = 60.0;
  auto eso = design::design_controller(g, o);
  EXPECT_TRUE(eso) << eso.error().message;
  f.eso = eso->params;
  return f;
}

TEST(EsoPrediction, TheJumpAwareDesignBeatsThePapersIsmcDobOnBothAxes) {
  const Fixture f = designs();
  ASSERT_EQ(f.sim.adc_bits, 12);
  const Worst paper = worst_over_seeds(f.paper, f.sim, 5);
  const Worst eso = worst_over_seeds(f.eso, f.sim, 10);
  // Issue 11's aims: max|e1| <= 0.13 and HF-RMS u <= 11 (the paper's design: about 0.32 and 27).
  EXPECT_LE(eso.max_e1, 0.13);
  EXPECT_LE(eso.hf_rms_u, 11.0);
  EXPECT_LT(eso.max_e1, paper.max_e1 / 2.5);
  EXPECT_LT(eso.hf_rms_u, paper.hf_rms_u / 2.5);
}

TEST(EsoPrediction, TheJumpDetectorDoesNotDegradeASmoothLoad) {
  // Issue 11: the detector must not make a smooth load worse than the linear estimator (the same ESO without
  // it): sines of 100 at 1 Hz and 0.5 Hz and of 50 at 5 Hz, y measured. The slow ESO lags them, ISMC's D of 60
  // covers that error, and the detector leaves steps under D (glr_min_size) alone; at 5 Hz the sine's lasting
  // innovations raise the detector's level (its threshold is h max(S, level)). Without the minimum size it
  // corrected the 1 Hz sine in a staircase (max|e1| about 0.09, HF-RMS u 14 to 19 against 1.5 to 1.8), without the
  // level the 5 Hz sine (0.40 / 31 against 0.066 / 1.8). Not held (README; eso_prediction_figures): where the sine's
  // first rise looks like a step of more than D (200 at 1 Hz: 0.45 / 6.3 against 0.39 / 1.8; 100 at 2 Hz on one seed of
  // three: 0.24 / 2.8 against 0.20 / 1.8) the correction is right at the time, but the slow ESO keeps it as
  // the sine turns.
  const Fixture f = designs();
  ASSERT_TRUE(f.eso.glr_enabled);
  EXPECT_EQ(f.eso.glr_min_size, 60.0f);
  device::ControllerParams linear = f.eso;
  linear.glr_enabled = false;
  for (const auto& [amplitude, hz] : {std::pair{100.0, 1.0}, std::pair{100.0, 0.5}, std::pair{50.0, 5.0}}) {
    const plant::DisturbanceConfig sine{plant::DisturbanceKind::kSine, amplitude, 1.0, 0.0, hz, 0.01};
    const Worst g = worst_over_seeds(f.eso, f.sim, 3, sine);
    const Worst e = worst_over_seeds(linear, f.sim, 3, sine);
    EXPECT_LE(g.max_e1, 1.05 * e.max_e1) << amplitude << " at " << hz << " Hz";
    EXPECT_LE(g.hf_rms_u, 1.10 * e.hf_rms_u) << amplitude << " at " << hz << " Hz";
  }
}

TEST(EsoPrediction, StaysStableAndBoundedOnPlantsThatAreNotTheModel) {
  const Fixture f = designs();
  const Worst nominal = worst_over_seeds(f.eso, f.sim, 3);
  std::vector<std::pair<std::string, plant::PlantConfig>> plants;
  for (const double k : {1.3, 0.7}) {
    plant::PlantConfig p = f.sim;
    p.stiffness_n_per_m *= k;
    plants.emplace_back(k > 1 ? "stiffness +30 %" : "stiffness -30 %", p);
  }
  plant::PlantConfig friction = f.sim;
  friction.friction = sea::plant::FrictionLaw::coulomb(5.0);
  plants.emplace_back("Coulomb friction 5 N", friction);
  plant::PlantConfig mode = f.sim;
  mode.fast_mode_hz = 35.0;
  mode.fast_mode_damping = 0.2;
  plants.emplace_back("35 Hz mode, zeta 0.2", mode);
  plant::PlantConfig delay = f.sim;
  delay.one_sample_delay = true;
  plants.emplace_back("one sample of delay", delay);
  for (const auto& [name, p] : plants) {
    const Worst w = worst_over_seeds(f.eso, p, 3);
    EXPECT_LE(w.max_e1, 2.0 * nominal.max_e1) << name;
    EXPECT_LE(w.hf_rms_u, 30.0) << name;  // bounded: no chattering of the detector on the mismatch
  }
}

}  // namespace
}  // namespace sea
