#include "sea/link/open_port.hpp"

#include "sea/link/serial_port.hpp"
#include "sea/link/sim_transport.hpp"
#include "sea/sim/virtual_sea.hpp"

namespace sea::link {

Result<std::unique_ptr<Transport>> open_port(const std::string& port, const PortOptions& options) {
  if (port == "sim") {
    auto t = std::make_unique<SimTransport>(
        options.sim_plant, options.sim_device ? *options.sim_device : sim::default_device_config(options.sim_plant),
        options.sim_seed);
    t->sea().set_reported_protocol_version(options.sim_protocol_version);
    t->set_misbehaviour(options.sim_misbehaviour);
    return std::unique_ptr<Transport>(std::move(t));
  }
  auto p = SerialPort::open(port, options.baud);
  if (!p) return std::unexpected(p.error());
  return std::unique_ptr<Transport>(std::move(*p));
}

}  // namespace sea::link
