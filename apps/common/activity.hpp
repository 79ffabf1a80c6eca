// How a device activity (sea-chirp's chirp, sea-run's run) ended: one rule for both tools.
//
// An activity is complete only when its last sample (kFlagLast) arrived. Any other end says why, from what the
// device reported: a FAULT frame or a ping reply in the fault state (which fault: the watchdog, the y limit,
// ...), a ping reply saying the device is idle before its last sample (it was stopped by a STOP from another
// program on the port, or ended the activity itself), or silence (no telemetry and no reply). That reason goes
// into the log's closing `# end: ...` line (sea-identify refuses a log whose end is not "completed"), into the
// report on stderr, and into the exit code:
//   completed 0; interrupted (Ctrl-C) 130; a fault (the watchdog included) 5; stopped before its end, silent,
//   or a lost link 4 (link or device failure: the activity did not give what was asked for); a log that cannot
//   be written 3 (an output that cannot be written).
// The missing-sample count of the closing line is the truth: the planned rows not in the log, the ones lost
// on the link and the ones never sent because the activity ended early.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include "sea/device/protocol.hpp"
#include "sea/link/session.hpp"

namespace sea::apps {

enum class EndKind { kCompleted, kInterrupted, kStoppedEarly, kFault, kSilent, kLinkLost, kLogFailed };

struct ActivityEnd {
  EndKind kind = EndKind::kCompleted;
  std::string reason;  // one line: what the device reported or what failed ("" when completed)
  device::Fault fault = device::Fault::kNone;
  bool completed() const { return kind == EndKind::kCompleted; }
};

// The text after "# end: " in a log: "completed", or the kind and its reason ("stopped early: ...").
std::string end_text(const ActivityEnd& end);
int exit_code(const ActivityEnd& end);

// The ending for a failed Session::poll() (a FAULT frame, a lost link).
ActivityEnd end_from_poll_error(const link::Error& error, const link::Session& session);

// Rows of a log: how many the device would send for `samples` samples logged every `decimate`-th (the last
// sample is always sent).
uint64_t planned_rows(uint64_t samples, uint64_t decimate);

// The closing count line: "samples: 1243 of 4000 planned in the log, 2757 missing (0 dropped by the link, 2757
// after the activity ended early)". planned_rows 0: an activity without a planned end.
std::string samples_line(uint64_t rows, uint64_t planned_rows, uint64_t lost_on_link);
// The rows missing: planned minus logged when the activity has a planned end, else those lost on the link.
uint64_t missing_rows(uint64_t rows, uint64_t planned_rows, uint64_t lost_on_link);

// The watch of a host loop over an activity: call sample() for each telemetry frame and check() after each
// successful poll. check() gives the ending once telemetry stopped for stall_s and a ping reply says the device
// left the activity (idle or fault), or once nothing arrived for silence_s. Times are the transport's clock
// (simulated for --port sim).
class ActivityMonitor {
 public:
  struct Options {
    double stall_s = 0.3;    // telemetry stopped this long: ask the ping replies why
    double silence_s = 2.0;  // nothing this long: the device went silent
    // An idle device whose last logged sample is within this many samples of the planned end completed, its
    // last frames lost on the link (0: the activity has no planned end, idle before kFlagLast is early).
    uint64_t planned_samples = 0;
    uint64_t tail_tolerance_samples = 0;
  };
  // The tolerance for an activity logged every `decimate`-th sample: its last kTailFrames frames. A STOP from
  // elsewhere within that many frames of the end is taken for a completed activity whose last frames were lost;
  // one earlier is "stopped early" (a tolerance of 0.3 s of samples hid a STOP 250 samples before the end).
  static constexpr uint64_t kTailFrames = 4;
  static uint64_t tail_tolerance(uint64_t decimate) { return kTailFrames * (decimate == 0 ? 1 : decimate); }
  ActivityMonitor(link::Session& session, const Options& options);
  // Starts the clocks now (call when the activity was started: its START command acknowledged).
  void started();
  void sample(uint32_t seq, bool last);
  bool last_seen() const { return last_seen_; }
  bool any_sample() const { return any_; }
  uint32_t last_seq() const { return last_seq_; }
  std::optional<ActivityEnd> check();

 private:
  link::Session& session_;
  Options options_;
  double last_data_s_ = 0.0;
  bool any_ = false;
  bool last_seen_ = false;
  uint32_t last_seq_ = 0;
};

}  // namespace sea::apps
