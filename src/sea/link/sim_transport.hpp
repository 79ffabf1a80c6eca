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

#include "sea/device/device.hpp"
#include "sea/link/transport.hpp"
#include "sea/plant/plant_config.hpp"
#include "sea/sim/virtual_sea.hpp"

namespace sea::link {

class SimTransport final : public Transport {
 public:
  SimTransport(const plant::PlantConfig& plant, const device::DeviceConfig& device, uint64_t seed);

  Result<std::size_t> write(std::span<const std::uint8_t> data) override;
  Result<std::size_t> read(std::span<std::uint8_t> buffer, double timeout_s) override;
  std::string describe() const override { return "sim"; }
  double now_s() const override { return sea_.time_s(); }

  sim::VirtualSea& sea() { return sea_; }

 private:
  sim::VirtualSea sea_;
};

}  // namespace sea::link
