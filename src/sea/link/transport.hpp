// A byte stream to a device: a serial port (serial_port.hpp), a PTY served by sea-sim (also a SerialPort),
// or the in-process virtual SEA (sim_transport.hpp). The Session (session.hpp) speaks the wire protocol
// over any of them; open_port() (open_port.hpp) picks one from a --port string.
//
// What it does not do: framing. Bytes in, bytes out; frames are the session's business.
#pragma once

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>

#include "sea/link/error.hpp"

namespace sea::link {

class Transport {
 public:
  virtual ~Transport() = default;
  // Writes all of `data` (waiting for room up to an implementation timeout). Errors: kIo, kDisconnected,
  // kTimeout (the other side stopped reading).
  virtual Result<std::size_t> write(std::span<const std::uint8_t> data) = 0;
  // Reads what is available, waiting up to `timeout_s` for the first byte; returns 0 on timeout.
  // Errors: kIo, kDisconnected.
  virtual Result<std::size_t> read(std::span<std::uint8_t> buffer, double timeout_s) = 0;
  // For messages: the port path, "sim", ...
  virtual std::string describe() const = 0;
  // The clock the session measures timeouts and the heartbeat with: the wall clock for a real port, the
  // simulated clock for the in-process virtual SEA (so a run there is deterministic and never waits).
  virtual double now_s() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
  }
};

}  // namespace sea::link
