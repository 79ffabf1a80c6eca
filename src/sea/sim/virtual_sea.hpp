// The virtual SEA: the real device core (sea::device::Device, the same code as the firmware) driving the
// simulated plant (sea::plant::Plant) through a Hal, on a simulated clock, exposed as a byte stream.
//
//   VirtualSea sea(plant_config, default_device_config(plant_config), seed);
//   sea.host_write(bytes, n);   // what the host sends (frames are handled at once, replies queued)
//   sea.step_sample();          // one sample period: device.tick() (measure, control, apply, telemetry),
//                               // then plant.advance(T): the sample order of plant.hpp
//   n = sea.host_read(buf, cap);
//
// The device's transmit() goes into a tx buffer. With a capacity (the MCU's UART buffer; sea-sim always
// sets one) a frame that does not fit whole is refused and counted by the device as a dropped reply or
// telemetry frame, as on the board; with capacity 0 the buffer is unbounded and the caller keeps it
// drained (in-process --port sim). Pacing, the UART's baud rate and the PTY are the callers' business
// (sim_clock.hpp, pty_server.hpp, link/sim_transport.hpp). Each tick() is timed on the wall clock for
// STATS' worst tick time.
//
// Reproducible: the plant is reset to rest and its sensor-noise and disturbance streams are re-seeded at
// the start of every activity (chirp or run), from the seed and the activity's number since the last
// HELLO (activity_seed()). So a chirp or run depends only on the seed and on the commands of its own
// session, not on how long the device sat idle, how long the host took to connect, or what an earlier
// session did: the same commands give the same telemetry over a PTY and in-process.
//
// Simulated time is the sample count over the sample rate (exact: t_us of sample k at 1 kHz is 1000 k), the
// device's now_us() reads it. The plant's disturbance profile acts only during activities: it starts with
// each controller run (and each chirp when disturbance.during_chirp), so "a step of 200 at 1 s" means 1 s
// into the run, and it is removed when the activity ends (an idle device is not pushed into its y limit). A test hook
// rewrites the protocol version in INFO replies so hosts can be tested against an incompatible device.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <vector>

#include "sea/device/device.hpp"
#include "sea/device/hal.hpp"
#include "sea/plant/plant.hpp"
#include "sea/plant/plant_config.hpp"

namespace sea::sim {

// Device limits for a virtual SEA: name "virtual-sea", up to 10 kHz, 1 kHz default, watchdog 100 ms,
// u_max 1000 (or the plant's u_max when it saturates) and y_max 100 (or half the ADC span when quantized).
device::DeviceConfig default_device_config(const plant::PlantConfig& plant);
device::DeviceConfig default_device_config();

// The device limits of a sim config file's "device" block (io::SimDeviceLimits) over the defaults above:
// each value <= 0 keeps the default. Shared by sea-sim, --port sim in sea-chirp and sea-run.
device::DeviceConfig device_config_with_limits(const plant::PlantConfig& plant, double u_max, double y_max,
                                               int watchdog_ms, int max_sample_rate_hz);

// The noise/disturbance seed of activity `index` (0, 1, ...) since the last HELLO: index 0 uses `seed`
// itself, later ones a splitmix64 mix of both (independent streams for repeated activities).
uint64_t activity_seed(uint64_t seed, uint32_t index);

class VirtualSea {
 public:
  VirtualSea(const plant::PlantConfig& plant, const device::DeviceConfig& device, uint64_t seed);
  VirtualSea(const VirtualSea&) = delete;
  VirtualSea& operator=(const VirtualSea&) = delete;

  // Bytes from the host (any split); replies are queued for host_read() before this returns.
  void host_write(const uint8_t* data, size_t n);
  // Moves up to cap queued bytes to out; returns how many.
  size_t host_read(uint8_t* out, size_t cap);
  size_t tx_pending() const { return tx_.size() - tx_head_; }

  // One sample period at the device's current sample rate.
  void step_sample();
  double time_s() const { return static_cast<double>(now_us64()) * 1e-6; }
  double sample_period_s() const { return 1.0 / static_cast<double>(sample_rate_hz_); }
  uint32_t sample_rate_hz() const { return sample_rate_hz_; }
  // True while the device is exciting or running.
  bool active() const;

  // 0 = unbounded. Frames that do not fit are dropped whole and counted.
  void set_tx_capacity(size_t bytes) { tx_capacity_ = bytes; }
  // Frames refused because the buffer was full (the device's stats split them into replies and
  // telemetry).
  uint64_t tx_dropped_frames() const { return dropped_frames_; }
  // Forgets queued output (a host disconnected: nobody will read it).
  void discard_output() {
    tx_.clear();
    tx_head_ = 0;
  }
  // Test hook: INFO replies report this protocol version instead of the real one.
  void set_reported_protocol_version(std::optional<uint16_t> v) { reported_protocol_ = v; }

  device::Device& device() { return device_; }
  const device::Device& device() const { return device_; }
  plant::Plant& plant() { return plant_; }

 private:
  class Board final : public device::Hal {
   public:
    explicit Board(VirtualSea* sea) : sea_(sea) {}
    float read_sensor() override;
    void write_actuator(float u) override;
    uint32_t now_us() override;
    size_t transmit(const uint8_t* data, size_t n) override;
    bool set_sample_rate_hz(uint32_t hz) override;

   private:
    VirtualSea* sea_;
  };

  uint64_t now_us64() const;
  void begin_activity_streams();
  size_t queue(const uint8_t* data, size_t n);
  size_t queue_rewritten_info(const uint8_t* data, size_t n);
  void update_disturbance();

  plant::PlantConfig plant_config_;
  plant::Plant plant_;
  Board board_;
  device::Device device_;
  uint32_t max_rate_hz_;
  uint32_t sample_rate_hz_;
  uint64_t base_us_ = 0;        // time at the last rate change
  uint64_t ticks_at_rate_ = 0;  // samples since then
  std::vector<uint8_t> tx_;
  size_t tx_head_ = 0;
  size_t tx_capacity_ = 0;
  uint64_t dropped_frames_ = 0;
  device::State last_state_ = device::State::kIdle;
  uint64_t seed_;
  uint32_t activities_seen_ = 0;  // device activity count at the last look
  uint32_t sessions_seen_ = 0;    // device HELLO count at the last activity start
  uint32_t activity_index_ = 0;   // activities since the last HELLO
  std::optional<uint16_t> reported_protocol_;
};

}  // namespace sea::sim
