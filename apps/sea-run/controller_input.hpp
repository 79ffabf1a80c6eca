// sea-run's view of controller.json: the device parameter set to deploy and, when sea-design stored one,
// its prediction for the default scenario (the metrics the run is compared with). Reads the document with
// io/controller_json.hpp (sea-design's own reader and schema, which also runs device::validate()) and keeps
// only what sea-run needs.
#pragma once

#include <expected>
#include <optional>
#include <string>
#include <vector>

#include "run_summary.hpp"
#include "sea/device/controller.hpp"
#include "sea/device/reference.hpp"
#include "sea/plant/plant_config.hpp"

namespace sea::run {

struct PredictedScenario {
  double duration_s = 0.0;
  device::ReferenceParams reference{};     // kZero, or the step the prediction used
  plant::DisturbanceConfig disturbance{};  // what the prediction assumed acts on the plant
};

// The plant the controller was designed for, as controller.json keeps it: "model" (num, den: the model sea-design
// designed from, the file's name and hash) and from "design" its input delay, rate and robustness test (the
// Butterworth DOB's Q, or none: the ESO's rule). sea-run re-identifies the plant against it (reidentify.hpp).
struct DesignedFor {
  std::vector<double> num, den;  // descending powers of s, as model.json's
  std::string model_file;        // model.file ("" when not named)
  double input_delay_s = 0.0;
  double computation_delay_s = 0.0;  // design.computation_delay_s / extra_delay_s: what the DOB test added to T/2
  double extra_delay_s = 0.0;
  bool delays_recorded = false;  // the file had them (a controller.json from before 2026-12-24 does not: 0 taken)
  double sample_rate_hz = 0.0;
  bool dob = false;  // design.dob: the Butterworth DOB (q_order, q_cutoff_hz) is the loop's disturbance estimate
  int q_order = 0;
  double q_cutoff_hz = 0.0;
  double peak_delta_q = 0.0;  // design.q.peak_delta_q: the design's own figure (its sigma grid and delay)
  std::string estimator;      // design.estimator ("observer", "kalman-eso", ...)
};

struct LoadedController {
  device::ControllerParams params{};
  int watchdog_ms = 0;                   // the limits block (0: not given)
  std::optional<Prediction> prediction;  // for `scenario`
  PredictedScenario scenario;
  std::optional<DesignedFor> designed_for;  // nullopt: a hand-written file without "model"
  // sea-design's arguments but model and outputs ([]: the default design; nullopt: not recorded)
  std::optional<std::vector<std::string>> design_args;
};

// Errors: one line naming the file and the problem (the io reader's message).
std::expected<LoadedController, std::string> load_controller(const std::string& path);

// Why a run with this reference, duration and (for --port sim, else nullptr) disturbance is not the
// predicted scenario; "" when it is.
std::string scenario_difference(const PredictedScenario& predicted, const device::ReferenceParams& reference,
                                double duration_s, const plant::DisturbanceConfig* sim_disturbance);

}  // namespace sea::run
