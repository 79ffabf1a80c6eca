// Opening a --port argument: "sim" makes the in-process virtual SEA (SimTransport) from the plant config
// the app parsed (read_plant_config on --sim-config); anything else is a serial device or PTY path opened
// with SerialPort at `baud`.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>

#include "sea/device/device.hpp"
#include "sea/link/sim_transport.hpp"
#include "sea/link/transport.hpp"
#include "sea/plant/plant_config.hpp"

namespace sea::link {

struct PortOptions {
  uint32_t baud = 921600;                                      // serial ports only (a PTY and USB CDC ignore it)
  plant::PlantConfig sim_plant = plant::PlantConfig::paper();  // "sim" only
  uint64_t sim_seed = 1;
  // "sim" only: the device limits (sim::device_config_with_limits of the sim config's "device" block);
  // unset = sim::default_device_config(sim_plant).
  std::optional<device::DeviceConfig> sim_device;
  // "sim" only, a test hook: the virtual device reports this protocol version in INFO.
  std::optional<uint16_t> sim_protocol_version;
  // "sim" only, a test hook: a device that misbehaves on cue (sim_transport.hpp).
  SimMisbehaviour sim_misbehaviour;
};

// Errors: those of SerialPort::open (kInvalid, kOpen, kBusy).
Result<std::unique_ptr<Transport>> open_port(const std::string& port, const PortOptions& options = {});

}  // namespace sea::link
