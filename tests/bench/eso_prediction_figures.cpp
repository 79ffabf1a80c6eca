// The README's figures of the recommended design (configs/design-recommended.json) against the paper's
// (configs/design.json), as sea-design predicts them on the virtual SEA of configs/sim.json (its plant, noise
// 0.002 and 12-bit ADC, y measured): the d = 200 step over noise seeds, the plants that are not the model,
// smooth loads with and without the jump detector, and the paper's full-state simulation.
//   build/ci/tests/bench/eso_prediction_figures [SEEDS]    (default 10 seeds for the step, 3 elsewhere)
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <utility>
#include <vector>

#include "sea/design/design.hpp"
#include "sea/design/prediction.hpp"
#include "sea/io/design_config_json.hpp"
#include "sea/io/plant_config_json.hpp"
#include "sea/plant/plant.hpp"

namespace {

using namespace sea;

struct Spread {
  double worst_e1 = 0.0, mean_e1 = 0.0, worst_hf = 0.0, mean_hf = 0.0;
};

Spread over_seeds(const device::ControllerParams& p, const plant::PlantConfig& plant, int seeds,
                  const plant::DisturbanceConfig& load) {
  design::Scenario sc{.disturbance = load, .full_state = false};
  Spread s;
  for (int k = 1; k <= seeds; ++k) {
    sc.seed = static_cast<uint64_t>(k);
    const design::Metrics m = design::trace_metrics(design::simulate_loop(p, plant, sc));
    s.worst_e1 = std::max(s.worst_e1, m.max_abs_e);
    s.worst_hf = std::max(s.worst_hf, m.hf_rms_u);
    s.mean_e1 += m.max_abs_e / seeds;
    s.mean_hf += m.hf_rms_u / seeds;
  }
  return s;
}

// A shipped config's design for the virtual SEA's plant, with its sensor noise and ADC step (the sensor sea-design
// --sim-config takes for a model without a noise figure).
device::ControllerParams design_from(const std::string& config, const lti::TransferFunction& g,
                                     const plant::PlantConfig& sim) {
  auto cfg = io::read_design_config(std::string(SEA_SOURCE_DIR) + "/configs/" + config);
  if (!cfg) {
    std::fprintf(stderr, "eso_prediction_figures: %s\n", cfg.error().message.c_str());
    std::exit(1);
  }
  design::DesignOptions o = cfg->options;
  o.noise_std = sim.noise_std;
  if (sim.adc_bits > 0) o.adc_step = sim.adc_range / std::ldexp(1.0, sim.adc_bits);
  auto d = design::design_controller(g, o);
  if (!d) {
    std::fprintf(stderr, "eso_prediction_figures: %s: %s\n", config.c_str(), d.error().message.c_str());
    std::exit(1);
  }
  return d->params;
}

}  // namespace

int main(int argc, char** argv) {
  const int seeds = argc > 1 ? std::max(1, std::atoi(argv[1])) : 10;
  auto sim = io::read_plant_config(std::string(SEA_SOURCE_DIR) + "/configs/sim.json");
  if (!sim) {
    std::fprintf(stderr, "eso_prediction_figures: %s\n", sim.error().message.c_str());
    return 1;
  }
  const lti::TransferFunction g = plant::Plant(*sim).ideal_transfer_function();
  const device::ControllerParams paper = design_from("design.json", g, *sim);
  const device::ControllerParams rec = design_from("design-recommended.json", g, *sim);
  device::ControllerParams linear = rec;
  linear.glr_enabled = false;
  const plant::DisturbanceConfig step = design::Scenario{}.disturbance;

  std::printf("d = 200 step at 1 s, y measured, configs/sim.json's sensor; %d noise seeds\n", seeds);
  std::printf("  %-44s %9s %9s %9s %9s\n", "design", "worst e1", "mean e1", "worst HF", "mean HF");
  const std::pair<const char*, const device::ControllerParams*> designs[] = {
      {"paper's ISMC + DOB (design.json)", &paper},
      {"recommended (design-recommended.json)", &rec},
      {"recommended without the jump detector", &linear}};
  for (const auto& [name, p] : designs) {
    const Spread s = over_seeds(*p, *sim, seeds, step);
    std::printf("  %-44s %9.4f %9.4f %9.3f %9.3f\n", name, s.worst_e1, s.mean_e1, s.worst_hf, s.mean_hf);
  }

  const int few = std::min(seeds, 3);
  std::printf("\nrecommended on plants that are not the model (d = 200 step; worst of %d seeds)\n", few);
  std::vector<std::pair<std::string, plant::PlantConfig>> plants{{"nominal", *sim}};
  for (const double k : {1.3, 0.7}) {
    plant::PlantConfig p = *sim;
    p.stiffness_n_per_m *= k;
    plants.emplace_back(k > 1 ? "stiffness +30 %" : "stiffness -30 %", p);
  }
  plant::PlantConfig friction = *sim;
  friction.friction = sea::plant::FrictionLaw::coulomb(5.0);
  plants.emplace_back("Coulomb friction 5 N", friction);
  plant::PlantConfig mode = *sim;
  mode.fast_mode_hz = 35.0;
  mode.fast_mode_damping = 0.2;
  plants.emplace_back("35 Hz mode, zeta 0.2", mode);
  plant::PlantConfig delay = *sim;
  delay.one_sample_delay = true;
  plants.emplace_back("one sample of sensor delay", delay);
  std::printf("  %-44s %9s %9s %9s\n", "plant", "worst e1", "x nominal", "worst HF");
  double nominal_e1 = 0.0;
  for (const auto& [name, p] : plants) {
    const Spread s = over_seeds(rec, p, few, step);
    if (nominal_e1 == 0.0) nominal_e1 = s.worst_e1;
    std::printf("  %-44s %9.4f %9.2f %9.3f\n", name.c_str(), s.worst_e1, s.worst_e1 / nominal_e1, s.worst_hf);
  }

  std::printf("\nsmooth loads (sines from 1 s), recommended with and without the jump detector; worst of %d seeds\n",
              few);
  std::printf("  %-20s %12s %12s %12s %12s\n", "load", "e1 with", "e1 without", "HF with", "HF without");
  for (const auto& [amplitude, hz] : {std::pair{100.0, 0.5}, std::pair{100.0, 1.0}, std::pair{200.0, 1.0},
                                      std::pair{100.0, 2.0}, std::pair{50.0, 5.0}}) {
    const plant::DisturbanceConfig sine{plant::DisturbanceKind::kSine, amplitude, 1.0, 0.0, hz, 0.01};
    const Spread a = over_seeds(rec, *sim, few, sine);
    const Spread b = over_seeds(linear, *sim, few, sine);
    char load[32];
    std::snprintf(load, sizeof load, "%g at %g Hz", amplitude, hz);
    std::printf("  %-20s %12.4f %12.4f %12.3f %12.3f\n", load, a.worst_e1, b.worst_e1, a.worst_hf, b.worst_hf);
  }

  std::printf("\nthe paper's simulation (state measured, no noise; d = 200 step)\n");
  const plant::PlantConfig ideal = *design::plant_from_model(g);
  design::Scenario full;
  for (const auto& [name, p] : designs) {
    const design::Metrics m = design::trace_metrics(design::simulate_loop(*p, ideal, full));
    std::printf("  %-44s max|e1| %.4g  HF rms u %.4g\n", name, m.max_abs_e, m.hf_rms_u);
  }
  return 0;
}
