// sea-sim's serving loop: one VirtualSea behind a Pty, paced by a SimClock, until asked to stop.
//
// Each turn it: notices a host connecting or leaving (a closed slave is a disconnect: the device keeps
// running on real-time pace with its output discarded, so its watchdog stops the actuator exactly as a board
// would when the cable is pulled; the next host that opens the PTY is served from there); passes host bytes
// to the device; runs the samples that are due; moves output to the PTY, at most baud/10 bytes per simulated
// second when a baud rate is set (the UART), and sleeps until the next sample is due or the host sends.
//
// Real time and sped up: the device's UART buffer is bounded (uart_buffer_bytes); a host that stops reading
// fills the PTY, then the buffer, then telemetry frames are dropped and counted: the sample loop never
// blocks. Fast: samples run only while the output is drained below a high-water mark (nothing dropped);
// baud pacing does not apply (there is no wall clock to pace against).
#pragma once

#include <atomic>
#include <cstdint>
#include <vector>

#include "sea/sim/error.hpp"
#include "sea/sim/pty.hpp"
#include "sea/sim/sim_clock.hpp"
#include "sea/sim/virtual_sea.hpp"

namespace sea::sim {

struct ServeOptions {
  ClockOptions clock;
  uint32_t baud = 0;                // 0: no UART pacing (bytes as fast as the PTY takes them)
  size_t uart_buffer_bytes = 1024;  // device transmit buffer in real-time modes (a typical MCU ring)
  size_t fast_high_water_bytes = 2048;  // fast mode: stop stepping while this much output waits
};

struct ServeStats {
  uint64_t connections = 0;
  uint64_t disconnects = 0;
  uint64_t bytes_in = 0;
  uint64_t bytes_out = 0;
  uint64_t samples = 0;
  uint64_t dropped_frames = 0;  // telemetry the device could not queue (host not reading / baud too low)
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
  Result<void> read_host();
  Result<void> write_host();
  double wait_s(double wall_s) const;

  VirtualSea* sea_;
  Pty* pty_;
  ServeOptions options_;
  SimClock clock_;
  ServeStats stats_;
  bool connected_ = false;
  double last_rx_sim_s_ = 0.0;
  double disconnected_wall_s_ = 0.0;  // pacing while nobody listens: real time from here
  double disconnected_sim_s_ = 0.0;
  double credit_bytes_ = 0.0;         // UART budget
  double credit_sim_s_ = 0.0;
  double target_sim_s_ = 0.0;
  std::vector<uint8_t> wire_;         // bytes taken from the device, not yet accepted by the PTY
  size_t wire_head_ = 0;
};

}  // namespace sea::sim
