// sea-run's view of controller.json: the device parameter set to deploy and, when sea-design stored one,
// its prediction for the default scenario (the metrics the run is compared with). Reads the document with
// io/controller_json.hpp (sea-design's own reader and schema, which also runs device::validate()) and keeps
// only what sea-run needs.
#pragma once

#include <expected>
#include <optional>
#include <string>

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

struct LoadedController {
  device::ControllerParams params{};
  int watchdog_ms = 0;                   // the limits block (0: not given)
  std::optional<Prediction> prediction;  // for `scenario`
  PredictedScenario scenario;
};

// Errors: one line naming the file and the problem (the io reader's message).
std::expected<LoadedController, std::string> load_controller(const std::string& path);

// Why a run with this reference, duration and (for --port sim, else nullptr) disturbance is not the
// predicted scenario; "" when it is.
std::string scenario_difference(const PredictedScenario& predicted, const device::ReferenceParams& reference,
                                double duration_s, const plant::DisturbanceConfig* sim_disturbance);

}  // namespace sea::run
