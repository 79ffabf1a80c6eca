// sea-run's view of controller.json: the device parameter set to deploy and, when sea-design stored one,
// its prediction for the default scenario (the metrics the run is compared with). Reads the document with
// io/controller_json.hpp (sea-design's own reader and schema) and only picks what sea-run needs.
#pragma once

#include <expected>
#include <optional>
#include <string>

#include "run_summary.hpp"
#include "sea/device/controller.hpp"

namespace sea::run {

struct LoadedController {
  device::ControllerParams params{};
  std::optional<Prediction> prediction;  // for r = 0 over prediction_duration_s
  double prediction_duration_s = 0.0;
};

// Errors: one line naming the file and the problem (the io reader's message).
std::expected<LoadedController, std::string> load_controller(const std::string& path);

}  // namespace sea::run
