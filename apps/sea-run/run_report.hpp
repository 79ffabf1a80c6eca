// sea-run's judgement of a finished run, without its printing: the metrics from the spool, the comparison with
// sea-design's prediction when the run is the predicted scenario, the summary lines the log closes with (and
// sea-run prints), and the one-line failure of a run that did not complete. sea-run's main and the Python
// module's Device.run (apps/python) both call these: the same summary, the same `# end:` line, the same exit
// code for the same ending.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "common/tool.hpp"
#include "controller_input.hpp"
#include "run_loop.hpp"
#include "run_store.hpp"
#include "run_summary.hpp"
#include "sea/device/reference.hpp"
#include "sea/link/session.hpp"
#include "sea/plant/plant_config.hpp"

namespace sea::run {

// What the run was asked for.
struct RunRequestSummary {
  const LoadedController* ctrl = nullptr;
  device::ReferenceParams reference{};
  double duration_s = 0.0;
  int decimate = 1;
  double tolerance = 0.25;
  const plant::DisturbanceConfig* sim_disturbance = nullptr;  // --port sim: what acts on the plant
};

struct RunReport {
  std::optional<RunMetrics> metrics;  // empty when the spool could not be read (outcome.end is then kLogFailed)
  std::vector<std::string> lines;     // the summary: metrics (against the prediction), notes, samples, link
  bool disagrees = false;             // outside the prediction's band or tolerance
  int band_seeds = 0;
};

// The metrics, the comparison and the summary lines; a spool that cannot be read turns `outcome.end` into a log
// failure. Then close the log with end_text(outcome.end) and `lines`.
RunReport report_run(RunOutcome& outcome, const SampleSpool& spool, const RunRequestSummary& request,
                     const link::Session& session);

// A run that did not end as completed: the message sea-run prints ("the device stopped on a fault: ...; the log
// is kept in run.csv", ...) and the exit code of its end (common/activity.hpp). An interrupted run's message is
// "interrupted: <reason>; the log is kept in ...", code 130.
apps::Failure run_failure(const RunOutcome& outcome, const std::string& output);

}  // namespace sea::run
