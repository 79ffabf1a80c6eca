#include "sea/sim/pty.hpp"

#include <fcntl.h>
#include <poll.h>
#include <stdlib.h>
#include <sys/stat.h>
#include <termios.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <utility>

namespace sea::sim {

namespace {
std::string reason() { return std::strerror(errno); }
}  // namespace

Result<Pty> Pty::open() {
  int fd = ::posix_openpt(O_RDWR | O_NOCTTY | O_CLOEXEC);
  if (fd < 0) return fail(ErrorCode::kPty, "posix_openpt failed: " + reason());
  if (::grantpt(fd) != 0 || ::unlockpt(fd) != 0) {
    const std::string why = reason();
    ::close(fd);
    return fail(ErrorCode::kPty, "grantpt/unlockpt failed: " + why);
  }
  char name[128] = {};
  if (::ptsname_r(fd, name, sizeof name) != 0) {
    const std::string why = reason();
    ::close(fd);
    return fail(ErrorCode::kPty, "ptsname failed: " + why);
  }
  // The line discipline's settings belong to the pair; setting them through the master makes the slave raw
  // before any host opens it (a host that does not set raw mode itself still gets clean bytes).
  termios tio{};
  if (::tcgetattr(fd, &tio) == 0) {
    ::cfmakeraw(&tio);
    ::tcsetattr(fd, TCSANOW, &tio);
  }
  // Until a slave has been opened once, the master does not report POLLHUP, so "no host yet" would look
  // like a connected host that says nothing. Opening and closing the slave here puts the pair in the
  // hung-up state that a host leaving produces, so both look the same.
  int slave = ::open(name, O_RDWR | O_NOCTTY | O_CLOEXEC);
  if (slave >= 0) ::close(slave);
  int flags = ::fcntl(fd, F_GETFL);
  if (flags < 0 || ::fcntl(fd, F_SETFL, flags | O_NONBLOCK) != 0) {
    const std::string why = reason();
    ::close(fd);
    return fail(ErrorCode::kPty, "cannot make the PTY master non-blocking: " + why);
  }
  return Pty(fd, name);
}

Pty::Pty(Pty&& other) noexcept
    : fd_(std::exchange(other.fd_, -1)),
      slave_path_(std::move(other.slave_path_)),
      link_path_(std::move(other.link_path_)) {
  other.link_path_.clear();
}

Pty& Pty::operator=(Pty&& other) noexcept {
  if (this != &other) {
    this->~Pty();
    fd_ = std::exchange(other.fd_, -1);
    slave_path_ = std::move(other.slave_path_);
    link_path_ = std::move(other.link_path_);
    other.link_path_.clear();
  }
  return *this;
}

Pty::~Pty() {
  if (!link_path_.empty()) ::unlink(link_path_.c_str());
  if (fd_ >= 0) ::close(fd_);
}

Result<void> Pty::make_link(const std::string& link_path) {
  struct stat st {};
  if (::lstat(link_path.c_str(), &st) == 0) {
    if (!S_ISLNK(st.st_mode)) {
      return fail(ErrorCode::kLink, link_path + " exists and is not a symlink; not replacing it");
    }
    ::unlink(link_path.c_str());
  }
  if (::symlink(slave_path_.c_str(), link_path.c_str()) != 0) {
    return fail(ErrorCode::kLink, "cannot create symlink " + link_path + ": " + reason());
  }
  link_path_ = link_path;
  return {};
}

bool Pty::host_connected() const {
  pollfd p{fd_, POLLIN, 0};
  if (::poll(&p, 1, 0) < 0) return false;
  return (p.revents & POLLHUP) == 0;
}

}  // namespace sea::sim
