#include "controller_input.hpp"

#include <cmath>

#include "sea/base/enum_names.hpp"
#include "sea/base/format.hpp"
#include "sea/io/controller_json.hpp"
#include "sea/io/json_reader.hpp"
#include "sea/plant/plant_config.hpp"

namespace sea::run {
namespace {

bool close(double a, double b) { return std::fabs(a - b) <= 1e-6 * std::max(1.0, std::fabs(b)); }

std::string num(double v) { return sea::strf("%g", v); }

}  // namespace

std::expected<LoadedController, std::string> load_controller(const std::string& path) {
  auto doc = io::read_controller(path);
  if (!doc) return std::unexpected(doc.error().message);
  LoadedController c;
  c.params = doc->params;
  c.watchdog_ms = doc->limits.watchdog_ms;
  c.design_args = doc->design_args;
  if (!doc->model_num.empty() && doc->model_den.size() >= 2) {
    DesignedFor f;
    f.num = doc->model_num;
    f.den = doc->model_den;
    f.model_file = doc->model_file;
    f.input_delay_s = doc->design.input_delay_s;
    f.computation_delay_s = doc->design.computation_delay_s;
    f.extra_delay_s = doc->design.extra_delay_s;
    f.delays_recorded = doc->design.delays_recorded;
    f.sample_rate_hz =
        doc->design.sample_rate_hz > 0.0 ? doc->design.sample_rate_hz : static_cast<double>(doc->params.sample_rate_hz);
    f.dob = doc->design.dob && doc->design.q_order > 0 && doc->design.q_cutoff_hz > 0.0;
    f.q_order = doc->design.q_order;
    f.q_cutoff_hz = doc->design.q_cutoff_hz;
    f.peak_delta_q = doc->design.peak_delta_q;
    f.estimator = doc->design.estimator;
    c.designed_for = std::move(f);
  }
  if (doc->has_prediction) {
    const io::PredictedRun& p = doc->predicted;
    Prediction pr;
    pr.metrics = p.metrics;
    pr.has_mean_d_e = true;
    pr.mean_d_e = p.mean_d_e;
    pr.controller = "selected (" + p.measurement + ", " + p.plant + " plant" +
                    (p.input_delay_s > 0.0 ? ", input delay " + num(p.input_delay_s) + " s" : "") + ")";
    if (p.seeds > 0) pr.band = PredictionBand{p.seeds, p.low, p.high, p.mean_d_e_low, p.mean_d_e_high};
    std::string text = p.scenario + ": " + p.disturbance;
    if (p.disturbance != "none")
      text += " " + num(p.disturbance_amplitude) + " at " + num(p.disturbance_start_s) + " s";
    if (p.reference_amplitude != 0.0)
      text += ", r step " + num(p.reference_amplitude) + " at " + num(p.reference_start_s) + " s";
    text += ", " + num(p.duration_s) + " s";
    pr.scenario = text;
    c.prediction = pr;
    c.scenario.duration_s = p.duration_s;
    if (p.reference_amplitude != 0.0) {
      c.scenario.reference.kind = device::ReferenceKind::kStep;
      c.scenario.reference.amplitude = static_cast<float>(p.reference_amplitude);
      c.scenario.reference.start_s = static_cast<float>(p.reference_start_s);
    }
    if (!base::parse_name(plant::kDisturbanceKindNames, p.disturbance, &c.scenario.disturbance.kind)) {
      return std::unexpected(io::field_error(path, "field", "predicted.scenario.disturbance",
                                             "expected " + base::joined_names(plant::kDisturbanceKindNames) +
                                                 ", got \"" + p.disturbance + "\"")
                                 .message);
    }
    c.scenario.disturbance.amplitude = p.disturbance_amplitude;
    c.scenario.disturbance.start_s = p.disturbance_start_s;
    c.scenario.disturbance.frequency_hz = p.disturbance_frequency_hz;
  }
  return c;
}

std::string scenario_difference(const PredictedScenario& predicted, const device::ReferenceParams& reference,
                                double duration_s, const plant::DisturbanceConfig* sim_disturbance) {
  const device::ReferenceParams& pr = predicted.reference;
  const bool same_reference =
      (pr.kind == device::ReferenceKind::kZero && reference.kind == device::ReferenceKind::kZero) ||
      (pr.kind == reference.kind &&
       close(static_cast<double>(pr.amplitude), static_cast<double>(reference.amplitude)) &&
       close(static_cast<double>(pr.start_s), static_cast<double>(reference.start_s)));
  if (!same_reference) return "the reference differs from the prediction's";
  if (duration_s == 0.0) return "the run lasts until stopped, the prediction " + num(predicted.duration_s) + " s";
  if (!close(duration_s, predicted.duration_s)) {
    return "the run lasts " + num(duration_s) + " s, the prediction " + num(predicted.duration_s) + " s";
  }
  if (sim_disturbance != nullptr) {
    const plant::DisturbanceConfig& a = *sim_disturbance;
    const plant::DisturbanceConfig& b = predicted.disturbance;
    const bool same =
        a.kind == b.kind && (a.kind == plant::DisturbanceKind::kNone ||
                             (close(a.amplitude, b.amplitude) && close(a.start_s, b.start_s) &&
                              (a.kind != plant::DisturbanceKind::kSine || close(a.frequency_hz, b.frequency_hz))));
    if (!same) return "the virtual SEA's disturbance differs from the prediction's";
  }
  return "";
}

}  // namespace sea::run
