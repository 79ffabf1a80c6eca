#include "run_report.hpp"

#include "common/activity.hpp"
#include "common/exit_codes.hpp"
#include "common/link_summary.hpp"

namespace sea::run {

RunReport report_run(RunOutcome& outcome, const SampleSpool& spool, const RunRequestSummary& request,
                     const link::Session& session) {
  using apps::EndKind;
  const LoadedController& ctrl = *request.ctrl;
  const auto& params = ctrl.params;
  RunReport out;
  const double sample_time_s = static_cast<double>(request.decimate) / static_cast<double>(params.sample_rate_hz);
  auto metrics = run_metrics(spool, outcome.e_in_x1_units, sample_time_s);
  if (!metrics && outcome.end.kind != EndKind::kLogFailed) {
    outcome.end = {EndKind::kLogFailed, metrics.error().message, device::Fault::kNone};
  }
  if (metrics) {
    out.metrics = *metrics;
    std::optional<Prediction> prediction;
    std::string prediction_note;
    if (ctrl.prediction) {
      const std::string diff =
          scenario_difference(ctrl.scenario, request.reference, request.duration_s, request.sim_disturbance);
      if (!diff.empty()) {
        prediction_note = "not compared with the prediction: " + diff;
      } else if (!outcome.end.completed()) {
        prediction_note = "not compared with the prediction: the run did not complete";
      } else if (request.decimate != 1) {
        prediction_note = "not compared with the prediction: a decimated log changes the u metrics";
      } else {
        prediction = ctrl.prediction;
      }
    }
    const Comparison cmp = compare(*metrics, prediction, request.tolerance);
    out.lines = format_summary(*metrics, cmp, prediction);
    if (!prediction_note.empty()) out.lines.push_back("note: " + prediction_note);
    if (outcome.missing_samples > 0) {
      out.lines.push_back("note: " + std::to_string(outcome.missing_samples) +
                          " telemetry samples were lost on the link (the metrics use the samples received)");
    }
    if (cmp.any_disagreement) {
      out.lines.push_back(
          "warning: the run differs from sea-design's prediction beyond its band or tolerance (rows marked "
          "'<- differs'): the plant is not the model, or the scenario differs");
      out.disagrees = true;
      out.band_seeds = cmp.band_seeds;
    }
  }
  const uint64_t planned = device::reference_sample_count(
      device::ReferenceParams{.kind = request.reference.kind, .duration_s = static_cast<float>(request.duration_s)},
      params.sample_rate_hz);
  out.lines.push_back(
      apps::samples_line(outcome.samples, apps::planned_rows(planned, request.decimate), outcome.missing_samples));
  out.lines.push_back(apps::link_summary(session.stats()));
  if (outcome.wrong_hash_frames > 0) {
    out.lines.push_back("warning: " + std::to_string(outcome.wrong_hash_frames) +
                        " frames carried another parameter hash than the verified set");
  }
  return out;
}

apps::Failure run_failure(const RunOutcome& outcome, const std::string& output) {
  using apps::EndKind;
  const int code = apps::exit_code(outcome.end);
  const std::string kept = "; the log is kept in " + output;
  switch (outcome.end.kind) {
    case EndKind::kCompleted: return apps::Failure{"completed", code};
    case EndKind::kInterrupted: return apps::Failure{"interrupted: " + outcome.end.reason + kept, code};
    case EndKind::kLogFailed:
      return apps::Failure{"cannot write the log: " + outcome.end.reason + " (the device was stopped)", code};
    case EndKind::kFault: return apps::Failure{"the device stopped on a fault: " + outcome.end.reason + kept, code};
    case EndKind::kStoppedEarly: return apps::Failure{"the run did not complete: " + outcome.end.reason + kept, code};
    case EndKind::kSilent: return apps::Failure{"the device went silent: " + outcome.end.reason + kept, code};
    case EndKind::kLinkLost: return apps::Failure{outcome.end.reason + kept, code};
  }
  return apps::Failure{outcome.end.reason + kept, code};
}

}  // namespace sea::run
