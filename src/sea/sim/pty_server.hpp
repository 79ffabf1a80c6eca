// sea-sim's serving loop: one VirtualSea behind a Pty, paced by a SimClock, until asked to stop.
//
// Each turn it: notices a host connecting or leaving (a closed slave is a disconnect: the device keeps
// running on real-time pace with its output discarded, so its watchdog stops the actuator exactly as a board
// would when the cable is pulled; the next host that opens the PTY is served from there); passes host bytes
// to the device; runs the samples that are due; moves output to the PTY, at most baud/10 bytes per simulated
// second when a baud rate is set (the UART), and sleeps until the next sample is due or the host sends.
//
// Device time and host input are interleaved: the PTY is read before every sample tick (every
// kFastReadEvery ticks in fast mode), so a tick sees every host byte that had arrived when it ran, and
// a batch of samples never runs on stale input. Reading is bounded per call (read_budget_bytes, and by
// the room left for replies in the output queue) so a flooding host cannot keep the loop from stepping or
// writing, and a fresh command's reply is not lost behind the replies to a flood.
//
// Stalls (the process was stopped or not scheduled): a backlog of up to catch_up_max_s is caught up,
// host frame by frame (SimClock's lead limit); a larger one is skipped: sim time resumes from where it
// stood, as if the clock had paused, and the skip is counted (ServeStats::stalls_skipped, the device's
// overruns). Either way the device never sees a silence the host did not make.
//
// Output is always bounded: the device's transmit buffer holds uart_buffer_bytes in real time (a typical
// MCU ring; a host that stops reading fills the PTY, then the buffer, then frames are dropped and counted:
// the sample loop never blocks) and fast_queue_bytes in fast mode, where samples run only while the
// output is drained below a high-water mark (telemetry is never dropped; only replies to a host that
// floods commands without reading them can be). Baud pacing does not apply in fast mode (there is no wall
// clock to pace against).
#pragma once

#include <atomic>
#include <cstdint>
#include <optional>
#include <vector>

#include "sea/sim/error.hpp"
#include "sea/sim/pty.hpp"
#include "sea/sim/sim_clock.hpp"
#include "sea/sim/virtual_sea.hpp"

namespace sea::sim {

struct ServeOptions {
  ClockOptions clock;
  uint32_t baud = 0;                    // 0: no UART pacing (bytes as fast as the PTY takes them)
  size_t uart_buffer_bytes = 1024;      // device transmit buffer in real-time modes (a typical MCU ring)
  size_t fast_high_water_bytes = 2048;  // fast mode: stop stepping while this much output waits
  size_t fast_queue_bytes = 65536;      // fast mode: the device's transmit buffer
  size_t read_budget_bytes = 16384;     // most host bytes taken per read (then samples and output run)
  double catch_up_max_s = 0.025;        // larger backlogs are skipped (see above)
};

struct ServeStats {
  uint64_t connections = 0;
  uint64_t disconnects = 0;
  uint64_t bytes_in = 0;
  uint64_t bytes_out = 0;
  uint64_t samples = 0;
  uint64_t stalls_caught_up = 0;  // backlogs of more than two sample periods, caught up
  uint64_t stalls_skipped = 0;    // backlogs over catch_up_max_s, skipped
  double skipped_s = 0.0;         // sim time not simulated because of those skips
  // Watchdog faults, and the wall time from the last host byte the sim read to the latest of them: at
  // least the watchdog period when the host really went quiet; less would mean the sim faulted a host
  // that was sending (the sim reads the PTY every turn, and at once after a stall).
  uint64_t watchdog_faults = 0;
  double host_silence_at_fault_s = 0.0;
};

class PtyServer {
 public:
  PtyServer(VirtualSea* sea, Pty* pty, const ServeOptions& options);

  // Serves until `stop` becomes true. Errors: kIo (the PTY master failed in a way that is not a
  // disconnect).
  Result<void> serve(const std::atomic<bool>& stop);

  const ServeStats& stats() const { return stats_; }

 private:
  Result<void> turn(double wall_s);
  void on_connect(double wall_s);
  void run_samples(double wall_s);
  // Reads at most read_budget_bytes of host input (what is there; never blocks).
  Result<void> read_host();
  Result<void> write_host();
  double wait_s(double wall_s) const;
  size_t output_pending() const;   // queued in the device's buffer and not yet taken by the PTY
  size_t output_capacity() const;  // the device's transmit buffer in this mode
  size_t read_budget() const;

  VirtualSea* sea_;
  Pty* pty_;
  ServeOptions options_;
  SimClock clock_;
  ServeStats stats_;
  bool connected_ = false;
  double last_rx_sim_s_ = 0.0;  // sim and wall time of the last host byte
  double last_rx_wall_s_ = 0.0;
  double disconnected_wall_s_ = 0.0;  // pacing while nobody listens: real time from here
  double disconnected_sim_s_ = 0.0;
  double credit_bytes_ = 0.0;  // UART budget
  double credit_sim_s_ = 0.0;
  double target_sim_s_ = 0.0;
  bool late_ = false;                // in a caught-up backlog (counted once)
  std::optional<Error> read_error_;  // read_host failed inside a batch: reported by turn()
  std::vector<uint8_t> wire_;        // bytes taken from the device, not yet accepted by the PTY
  size_t wire_head_ = 0;
};

}  // namespace sea::sim
