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
// telemetry, so when the sim runs ahead of the wall clock (speed > 1, fast) the device could see a silent
// host that is merely slower than the simulation. So while the device is active (exciting or running) and
// the sim is not in plain real time, the sim may run at most lead_s of sim time past the last byte it
// received from the host; past that it falls back to real-time pace. A host that pings every watchdog/4 of
// device time never meets the limit; a host that went silent meets it and then the watchdog fires after the
// usual watchdog_ms of real time, as on the bench. In plain real time the limit is not needed.
//
// Pure arithmetic on times given by the caller (no clock reads), so it is tested with made-up times.
#pragma once

#include <cstdint>
#include <limits>

namespace sea::sim {

enum class ClockMode : uint8_t { kRealTime, kFast };

struct ClockOptions {
  ClockMode mode = ClockMode::kRealTime;
  double speed = 1.0;   // kRealTime only: sim seconds per wall second (> 0)
  double lead_s = 0.05; // most sim time past the last host byte while active (half the 100 ms watchdog)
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
  // the device is exciting or running, `last_host_rx_sim_s` the sim time of the last byte from the host.
  // +infinity in fast mode when nothing limits it.
  double target_sim_s(double wall_s, double sim_s, bool active, double last_host_rx_sim_s) {
    if (options_.mode == ClockMode::kFast) {
      if (!active) {
        if (was_active_) anchor(wall_s, sim_s);
        was_active_ = false;
        return anchor_sim_s_ + (wall_s - anchor_wall_s_);
      }
      was_active_ = true;
    }
    const bool paced = options_.mode == ClockMode::kRealTime;
    double target = paced ? anchor_sim_s_ + (wall_s - anchor_wall_s_) * options_.speed
                          : std::numeric_limits<double>::infinity();
    const bool ahead_of_wall = !paced || options_.speed > 1.0;
    if (!active || !ahead_of_wall) {
      stalled_ = false;
      return target;
    }
    const double limit = last_host_rx_sim_s + options_.lead_s;
    if (target <= limit) {
      stalled_ = false;
      return target;
    }
    // Held at the limit: from the moment it was first met, continue at real-time pace.
    if (!stalled_ || stall_rx_s_ != last_host_rx_sim_s) {
      stalled_ = true;
      stall_rx_s_ = last_host_rx_sim_s;
      stall_wall_s_ = wall_s;
      stall_sim_s_ = sim_s > limit ? sim_s : limit;
    }
    const double real_time = stall_sim_s_ + (wall_s - stall_wall_s_);
    const double allowed = real_time > limit ? real_time : limit;
    if (paced) {
      // When the host catches up, sped-up pacing resumes from here instead of bursting to catch up.
      anchor_wall_s_ = wall_s;
      anchor_sim_s_ = allowed < target ? allowed : target;
    }
    return allowed < target ? allowed : target;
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
  double stall_rx_s_ = 0.0;
  double stall_wall_s_ = 0.0;
  double stall_sim_s_ = 0.0;
};

}  // namespace sea::sim
