// The virtual SEA's pacing: how far the simulated clock may run at a given wall-clock time.
//
//   real time (speed 1)  sim time follows the wall clock;
//   sped up (speed X)    sim time runs X times faster than the wall clock;
//   fast                 while the device is active (exciting, running) no wall-clock pacing at all: the
//                        sim runs as fast as the host drains its output (the caller stops stepping while
//                        output is pending, so nothing is dropped); while idle it keeps real time (there
//                        is nothing to hurry, and a spinning idle sim would only burn a core).
//
// The watchdog problem and its answer: the device stops the actuator when no host frame arrived for
// watchdog_ms of DEVICE time. A host pings on its own (wall) clock and on the device time it sees in the
// telemetry, so whenever the sim runs more device time than wall time passes (speed > 1, fast, or a
// real-time sim catching up after the process was not scheduled) the device could see a silent host that
// is merely slower than the simulation. So while the device is active (exciting or running), in every
// mode, the sim may run at most lead_s of sim time past the last byte it received from the host; past that
// it runs on at wall-clock pace from the host's last byte. A host that pings every watchdog/4 never meets
// the limit; a host that went silent meets it and the watchdog fires watchdog_ms of wall time after its
// last frame, as on the bench. In plain real time (speed 1) the limit only binds after a stall: the sim then catches up
// on the wall clock as fast as the host's frames allow (lead_s per frame), instead of bursting past them.
//
// Pure arithmetic on times given by the caller (no clock reads), so it is tested with made-up times.
#pragma once

#include <algorithm>
#include <cstdint>
#include <limits>

namespace sea::sim {

enum class ClockMode : uint8_t { kRealTime, kFast };

struct ClockOptions {
  ClockMode mode = ClockMode::kRealTime;
  double speed = 1.0;    // kRealTime only: sim seconds per wall second (> 0)
  double lead_s = 0.05;  // most sim time past the last host byte while active (half the 100 ms watchdog)
};

class SimClock {
 public:
  explicit SimClock(const ClockOptions& options = {}) : options_(options) {}

  // Restarts wall-clock pacing from this pair of times (at start, after a reconnect).
  void anchor(double wall_s, double sim_s) {
    anchor_wall_s_ = wall_s;
    anchor_sim_s_ = sim_s;
    stalled_ = false;
  }

  // The sim time the simulation may reach at wall time `wall_s`. `sim_s` is where it is now, `active` whether
  // the device is exciting or running, `rx_sim_s` / `rx_wall_s` the sim and wall times of the last byte from
  // the host. +infinity in fast mode when nothing limits it.
  double target_sim_s(double wall_s, double sim_s, bool active, double rx_sim_s, double rx_wall_s) {
    if (options_.mode == ClockMode::kFast) {
      if (!active) {
        if (was_active_) anchor(wall_s, sim_s);
        was_active_ = false;
        return anchor_sim_s_ + (wall_s - anchor_wall_s_);
      }
      was_active_ = true;
    }
    const bool paced = options_.mode == ClockMode::kRealTime;
    const double target =
        paced ? anchor_sim_s_ + (wall_s - anchor_wall_s_) * options_.speed : std::numeric_limits<double>::infinity();
    const double limit = rx_sim_s + options_.lead_s;
    if (!active || target <= limit) {
      stalled_ = false;
      return target;
    }
    stalled_ = true;
    // Held at the limit; a host that stays silent sees the device clock run at wall-clock pace from its
    // last byte (never less than the lead), so the watchdog fires watchdog_ms of wall time after it.
    const double silent = rx_sim_s + (wall_s - rx_wall_s);
    const double allowed = std::min(silent > limit ? silent : limit, target);
    if (paced && options_.speed > 1.0) {
      // When the host catches up, sped-up pacing resumes from here instead of bursting to catch up.
      // (At speed 1 the anchor stays: the sim catches up with the wall clock, host frame by frame.)
      anchor_wall_s_ = wall_s;
      anchor_sim_s_ = allowed;
    }
    return allowed;
  }

  // True when the last target_sim_s() was held back by the lead limit.
  bool stalled() const { return stalled_; }
  const ClockOptions& options() const { return options_; }

 private:
  ClockOptions options_;
  double anchor_wall_s_ = 0.0;
  double anchor_sim_s_ = 0.0;
  bool stalled_ = false;
  bool was_active_ = false;
};

}  // namespace sea::sim
