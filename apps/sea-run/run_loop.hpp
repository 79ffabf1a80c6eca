// sea-run's watch loop: from RUN_START to the end of the run, every telemetry frame into run.csv (flushed
// row by row), into the summary's spool and the plots' copy (run_store.hpp: memory bounded however long the
// run), a live status line on a terminal, and the ending (common/activity.hpp): the last sample, Ctrl-C, a
// device fault, a device that stopped before its end or went silent, a lost link, a log that cannot be written.
// Whatever the ending, the device is sent STOP (actuator to zero, ACK awaited) when the link still works, and
// every sample received is in the log.
#pragma once

#include <array>
#include <csignal>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "common/activity.hpp"
#include "common/device_log.hpp"
#include "run_store.hpp"
#include "sea/design/prediction.hpp"
#include "sea/device/controller.hpp"
#include "sea/device/protocol.hpp"
#include "sea/io/csv_writer.hpp"
#include "sea/link/session.hpp"

namespace sea::apps::view {
class LiveView;
}

namespace sea::run {

struct RunSample {
  uint32_t seq = 0;
  double t_s = 0.0;
  float r = 0.0f, y = 0.0f, u = 0.0f, u0 = 0.0f, u_d = 0.0f, d_e = 0.0f, s2 = 0.0f;
  uint8_t flags = 0;
};

// The nominal discrete closed loop the run's e is measured from (sea-design's prediction uses the same one).
using NominalLoop = design::NominalLoop;

struct RunOutcome {
  apps::ActivityEnd end;
  uint64_t samples = 0;            // frames received (rows in the log unless it failed)
  RunSample last;                  // the last one
  double first_t_s = 0.0;          // device time of the first one
  uint64_t missing_samples = 0;    // telemetry gaps counted by the session
  uint32_t wrong_hash_frames = 0;  // frames stamped with another parameter hash than ours
  bool stop_acked = false;         // STOP sent and acknowledged at the end
  bool e_in_x1_units = true;
};

struct RunLoopOptions {
  double duration_s = 0.0;         // 0: until Ctrl-C
  uint32_t sample_rate_hz = 1000;  // for the status line's dropped count and the silence limit
  uint16_t decimate = 1;
  uint32_t param_hash = 0;          // the verified set's hash: every frame must carry it
  bool status_line = false;         // draw the live line on stderr
  double silence_limit_s = 1.0;     // no telemetry for this long (link clock) while running: device silent
  uint64_t stop_after_samples = 0;  // testing: Ctrl-C after this many frames (0: never)
  const volatile std::sig_atomic_t* interrupted = nullptr;  // set by the SIGINT handler
  apps::view::LiveView* view = nullptr;  // --view: gets every sample and the status; its stop button = Ctrl-C
};

// Records a run. Construct it BEFORE start_run(): it installs the session's telemetry callbacks, so the
// frames that arrive in the same read as RUN_START's ACK are not lost. Then watch() runs until the end,
// writing rows to `log` as they arrive.
class RunWatcher {
 public:
  RunWatcher(link::Session& session, apps::DeviceLog& log, SampleSpool& spool, PlotCopy* plots,
             const device::ControllerParams& params, const RunLoopOptions& options);
  ~RunWatcher();
  RunWatcher(const RunWatcher&) = delete;
  RunWatcher& operator=(const RunWatcher&) = delete;
  RunOutcome watch();

 private:
  void on_frame(const device::TelemetryRunMsg& m);
  link::Session& session_;
  apps::DeviceLog& log_;
  SampleSpool& spool_;
  PlotCopy* plots_;
  NominalLoop nominal_;
  RunLoopOptions options_;
  apps::ActivityMonitor monitor_;
  RunOutcome out_;
  std::optional<io::Error> spool_error_;
  uint64_t wraps_ = 0;
  uint32_t last_t_us_ = 0;
};

// The run log's columns: seq,t,r,y,u,u0,u_d,d_e,s2,flags.
std::vector<io::CsvColumn> run_log_columns();

}  // namespace sea::run
