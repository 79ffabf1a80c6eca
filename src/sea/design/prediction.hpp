// Closed-loop prediction: the device's own controller_step() against the simulated SEA (sea::plant::Plant).
//
// Each sample follows the contract's order: y = plant.measure(); out = controller_step(...) (or
// controller_step_full_state() with the plant's canonical state, as in the paper's simulation);
// plant.apply(out.u); plant.advance(T). The controller is enabled at t = 0 with controller_reset(y, 0).
// e = X - X_nominal in the paper's states, where X_nominal is the discrete nominal loop
// x+ = (A_d + B_d K) x + B_d N r started from the same state: what a perfect ISMC would give.
// Plants: the Plant models 2nd-order SEAs only, so a prediction needs a 2nd-order model (plant_from_model()
// says so otherwise). It does not choose controllers (design.hpp) or print.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "sea/design/design.hpp"
#include "sea/design/metrics.hpp"
#include "sea/device/controller.hpp"
#include "sea/plant/plant_config.hpp"

namespace sea::design {

struct Scenario {
  std::string name = "paper";
  double duration_s = 6.0;
  plant::DisturbanceConfig disturbance{plant::DisturbanceKind::kStep, 200.0, 1.0, 0.0, 0.0, 0.01};
  double reference_amplitude = 0.0;  // r step (y units) ...
  double reference_start_s = 0.0;    // ... from this time
  double noise_std = 0.0;            // added sensor noise (y units)
  bool full_state = true;            // the paper's simulation measures the whole state
  uint64_t seed = 1;
};

// The paper's test: x0 = 0, d = 200 step from t = 1 s, 6 s, full state measured.
Scenario paper_scenario();

struct Trace {
  double sample_time_s = 0.0;
  std::vector<double> t, r, y, u, u0, u_d, d_e, s2, d, x1, x2, x1_nominal, e1, e2;
  std::vector<uint8_t> saturated;  // 0 or 1
};

// A 2nd-order G = b0/(s^2 + a1 s + a0) as a PlantConfig (nullopt for other orders or a plant with zeros).
std::optional<plant::PlantConfig> plant_from_model(const lti::TransferFunction& g);

// Runs one scenario. params must be valid apart from the estimator (kFullState is allowed here).
Trace simulate_loop(const device::ControllerParams& params, const plant::PlantConfig& plant, const Scenario& scenario);

Metrics trace_metrics(const Trace& trace);

struct PlantCase {
  std::string name;
  plant::PlantConfig config;
};

struct PredictionRow {
  std::string plant;
  std::string controller;
  Metrics metrics;
};

// Nominal plant, the +-k sigma corners of the design's uncertainty and the nominal plant with one extra sample
// of delay; empty for a model the Plant cannot represent.
std::vector<PlantCase> prediction_plants(const Design& d);

// Every variant of comparison_variants() plus the selected design, on every plant.
std::vector<PredictionRow> prediction_table(const Design& d, const std::vector<PlantCase>& plants,
                                            const Scenario& scenario);

}  // namespace sea::design
