#include "sea/link/sim_transport.hpp"

namespace sea::link {

SimTransport::SimTransport(const plant::PlantConfig& plant, const device::DeviceConfig& device, uint64_t seed)
    : sea_(plant, device, seed) {
  sea_.set_tx_capacity(0);  // unbounded: the host drains it synchronously
}

Result<std::size_t> SimTransport::write(std::span<const std::uint8_t> data) {
  sea_.host_write(data.data(), data.size());
  return data.size();
}

Result<std::size_t> SimTransport::read(std::span<std::uint8_t> buffer, double timeout_s) {
  const double deadline_s = sea_.time_s() + timeout_s;
  while (sea_.tx_pending() == 0 && sea_.time_s() < deadline_s) sea_.step_sample();
  return sea_.host_read(buffer.data(), buffer.size());
}

}  // namespace sea::link
