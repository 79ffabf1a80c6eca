// The pseudo-terminal sea-sim serves: the master side stays with the simulator, the slave path (/dev/pts/N)
// is what a host tool opens as its serial port. Raw mode (no echo, no line editing, 8-bit clean) so frames
// pass unchanged; the master is non-blocking.
//
// Connection state is read from the master: while no program has the slave open, poll() reports POLLHUP and
// read() fails with EIO; the simulator treats that as "no host" (a host that closed the port disconnected).
// The optional symlink (sea-sim --link PATH) gives the PTY a stable name; it is removed on destruction.
#pragma once

#include <string>

#include "sea/sim/error.hpp"

namespace sea::sim {

class Pty {
 public:
  // Errors: kPty (the message names the failing call and the reason).
  static Result<Pty> open();
  Pty(Pty&& other) noexcept;
  Pty& operator=(Pty&& other) noexcept;
  Pty(const Pty&) = delete;
  Pty& operator=(const Pty&) = delete;
  ~Pty();

  int master_fd() const { return fd_; }
  const std::string& slave_path() const { return slave_path_; }

  // Makes `link_path` a symlink to the slave (replacing an existing symlink, never a regular file).
  // Errors: kLink.
  Result<void> make_link(const std::string& link_path);

  // True if a program has the slave open now (poll without POLLHUP).
  bool host_connected() const;

 private:
  Pty(int fd, std::string slave) : fd_(fd), slave_path_(std::move(slave)) {}
  int fd_ = -1;
  std::string slave_path_;
  std::string link_path_;
};

}  // namespace sea::sim
