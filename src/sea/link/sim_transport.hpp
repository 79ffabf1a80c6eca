// `--port sim`: the virtual SEA in this process, no PTY. Fast and deterministic: read() advances the
// simulation synchronously, one sample at a time, until the device has output (or until timeout_s of
// SIMULATED time passed with none), and now_s() is the simulated clock, so the session's timeouts,
// retries and heartbeat are all measured in device time. A run therefore gives the same log on every
// machine and takes only the CPU time of the simulation; nothing is ever dropped.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <string_view>

#include "sea/device/device.hpp"
#include "sea/link/transport.hpp"
#include "sea/plant/plant_config.hpp"
#include "sea/sim/virtual_sea.hpp"

namespace sea::link {

// Test hooks: a virtual device that misbehaves on cue, for the adversarial tests of the tools (the hidden flag
// --sim-misbehave of sea-chirp and sea-run). Times are simulated seconds from the start of an activity.
struct SimMisbehaviour {
  double stop_after_s = -1.0;    // a STOP from elsewhere (another host on the port) this long into an activity
  double silent_after_s = -1.0;  // from this long into an activity on, nothing the device sends arrives
  double deaf_after_s = -1.0;    // from this long into an activity on, nothing the host sends arrives (its
                                 // watchdog then stops the device on a fault)
  bool mute = false;             // the device never answers (nothing it sends arrives)
};
// "stop@S", "silent@S", "deaf@S" or "mute"; "" is none. Errors: kInvalid naming the text and the forms expected.
Result<SimMisbehaviour> parse_sim_misbehaviour(std::string_view text);

class SimTransport final : public Transport {
 public:
  SimTransport(const plant::PlantConfig& plant, const device::DeviceConfig& device, uint64_t seed);

  Result<std::size_t> write(std::span<const std::uint8_t> data) override;
  Result<std::size_t> read(std::span<std::uint8_t> buffer, double timeout_s) override;
  std::string describe() const override { return "sim"; }
  double now_s() const override { return sea_.time_s(); }

  sim::VirtualSea& sea() { return sea_; }
  void set_misbehaviour(const SimMisbehaviour& m) { misbehaviour_ = m; }

 private:
  // Applies the misbehaviour due at the current simulated time.
  void misbehave();
  sim::VirtualSea sea_;
  SimMisbehaviour misbehaviour_;
  bool was_active_ = false;
  bool activity_seen_ = false;
  double activity_start_s_ = 0.0;
  bool stop_sent_ = false;
};

}  // namespace sea::link
