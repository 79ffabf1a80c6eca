// A serial port opened in raw mode through termios: a USB CDC/UART adapter (/dev/ttyACM0, /dev/ttyUSB0) or
// the PTY slave that sea-sim prints. 8N1, no flow control, no echo, no line editing, any standard baud rate
// up to 4000000 (921600 included). Reads are non-blocking with a poll() timeout.
//
// The port is locked with flock(LOCK_EX | LOCK_NB) while open, so two sea tools never share one port by
// accident (the lock is advisory: other programs may ignore it). A PTY ignores the baud rate; sea-sim
// paces bytes itself with --baud.
#pragma once

#include <cstdint>
#include <memory>
#include <string>

#include "sea/link/transport.hpp"

namespace sea::link {

// The termios speed constant for `baud`, or 0 if it is not a standard rate.
unsigned int baud_constant(std::uint32_t baud);

class SerialPort final : public Transport {
 public:
  // Errors: kInvalid (non-standard baud), kOpen (missing, permission, not a tty: the message names the path
  // and the system's reason), kBusy (locked by another program).
  static Result<std::unique_ptr<SerialPort>> open(const std::string& path, std::uint32_t baud);
  ~SerialPort() override;
  SerialPort(const SerialPort&) = delete;
  SerialPort& operator=(const SerialPort&) = delete;

  Result<std::size_t> write(std::span<const std::uint8_t> data) override;
  Result<std::size_t> read(std::span<std::uint8_t> buffer, double timeout_s) override;
  std::string describe() const override { return path_; }

  int fd() const { return fd_; }
  // Write timeout: how long write() waits for room before kTimeout.
  void set_write_timeout_s(double s) { write_timeout_s_ = s; }

 private:
  SerialPort(std::string path, int fd) : path_(std::move(path)), fd_(fd) {}
  std::string path_;
  int fd_ = -1;
  double write_timeout_s_ = 1.0;
};

}  // namespace sea::link
