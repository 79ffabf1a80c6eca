// sea-chirp --amplitudes A1,A2[,...]: the linearity check's log. The same sweep (the config's chirp) once per
// amplitude, each one device chirp (CHIRP_START ... its last sample), the device idle --pause-s between them so
// each starts at rest, all into one log whose rows end with the sweep index (0-based, the amplitude's place in the
// list). The device's seq and t restart at 0 in each sweep: they are its own sample index and clock from the
// activity's start, so each sweep is a record of its own (sea-identify splits the log on the sweep column; a tool
// that ignores the column stops at the first row of sweep 1, where t goes back, instead of fitting across sweeps).
//
// The closing lines after `# end:` give one `# sweep_K: amplitude A; <end>; samples: ...` per sweep recorded,
// then the whole log's samples line and the link's summary. `# end:` is "completed" only when every sweep
// completed; else the first ending that was not, with "(in sweep K of N, amplitude A)". Exit codes as for one chirp.
#pragma once

#include <expected>
#include <vector>

#include "chirp_recorder.hpp"
#include "chirp_session.hpp"

namespace sea::chirp_app {

struct SweepRecord {
  float amplitude = 0.0f;
  RecorderStats stats;
  double achieved_rate_hz = 0.0;
  apps::ActivityEnd end;
};

struct SweepsRecording {
  ChirpRecording all;  // the log's ending (end, closing lines, rows, wall time), as for one chirp
  std::vector<SweepRecord> sweeps;
};

// Records plan.amplitudes (two or more) into `log` (open, with the sweep column: open_log), `pause_s` of rest before
// every sweep after the first. Errors: CHIRP_START failed or was refused (the log closed with that line).
std::expected<SweepsRecording, apps::Failure> record_sweeps(link::Session& session, apps::DeviceLog& log,
                                                            const Plan& plan, double pause_s, const ChirpHooks& hooks);

// The statistics of all sweeps together (counts summed, ranges and deviations over all).
RecorderStats combined(const std::vector<SweepRecord>& sweeps);

}  // namespace sea::chirp_app
