#include "sea/link/serial_port.hpp"

#include <fcntl.h>
#include <poll.h>
#include <sys/file.h>
#include <termios.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstring>

namespace sea::link {

namespace {

std::string reason() { return std::strerror(errno); }

int poll_timeout_ms(double timeout_s) {
  if (timeout_s <= 0.0) return 0;
  return static_cast<int>(std::ceil(timeout_s * 1000.0));
}

}  // namespace

unsigned int baud_constant(std::uint32_t baud) {
  switch (baud) {
    case 9600: return B9600;
    case 19200: return B19200;
    case 38400: return B38400;
    case 57600: return B57600;
    case 115200: return B115200;
    case 230400: return B230400;
    case 460800: return B460800;
    case 500000: return B500000;
    case 576000: return B576000;
    case 921600: return B921600;
    case 1000000: return B1000000;
    case 1152000: return B1152000;
    case 1500000: return B1500000;
    case 2000000: return B2000000;
    case 2500000: return B2500000;
    case 3000000: return B3000000;
    case 3500000: return B3500000;
    case 4000000: return B4000000;
    default: return 0;
  }
}

Result<std::unique_ptr<SerialPort>> SerialPort::open(const std::string& path, std::uint32_t baud) {
  const unsigned int speed = baud_constant(baud);
  if (speed == 0) {
    return fail(ErrorCode::kInvalid, "baud " + std::to_string(baud) + " is not a standard rate (try 115200 or 921600)");
  }
  int fd = ::open(path.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) return fail(ErrorCode::kOpen, "cannot open port " + path + ": " + reason());
  if (!::isatty(fd)) {
    ::close(fd);
    return fail(ErrorCode::kOpen, "cannot open port " + path + ": not a serial port or terminal");
  }
  if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
    ::close(fd);
    return fail(ErrorCode::kBusy, "port " + path + " is in use by another program");
  }
  termios tio{};
  if (::tcgetattr(fd, &tio) != 0) {
    ::close(fd);
    return fail(ErrorCode::kOpen, "cannot configure port " + path + ": " + reason());
  }
  ::cfmakeraw(&tio);
  tio.c_cflag |= CLOCAL | CREAD;
  tio.c_cflag &= ~static_cast<tcflag_t>(CSTOPB | CRTSCTS | PARENB);
  tio.c_iflag &= ~static_cast<tcflag_t>(IXON | IXOFF | IXANY);
  tio.c_cc[VMIN] = 0;
  tio.c_cc[VTIME] = 0;
  ::cfsetispeed(&tio, speed);
  ::cfsetospeed(&tio, speed);
  if (::tcsetattr(fd, TCSANOW, &tio) != 0) {
    ::close(fd);
    return fail(ErrorCode::kOpen,
                "cannot configure port " + path + " at " + std::to_string(baud) + " baud: " + reason());
  }
  // Bytes queued before we opened (a device that was already talking) are stale.
  ::tcflush(fd, TCIOFLUSH);
  return std::unique_ptr<SerialPort>(new SerialPort(path, fd));
}

SerialPort::~SerialPort() {
  if (fd_ >= 0) ::close(fd_);
}

Result<std::size_t> SerialPort::write(std::span<const std::uint8_t> data) {
  std::size_t done = 0;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(write_timeout_s_);
  while (done < data.size()) {
    ssize_t n = ::write(fd_, data.data() + done, data.size() - done);
    if (n > 0) {
      done += static_cast<std::size_t>(n);
      continue;
    }
    if (n < 0 && errno == EINTR) continue;
    if (n < 0 && errno != EAGAIN) {
      if (errno == EIO || errno == ENXIO) {
        return fail(ErrorCode::kDisconnected, "port " + path_ + " disconnected");
      }
      return fail(ErrorCode::kIo, "write to " + path_ + " failed: " + reason());
    }
    const auto left = deadline - std::chrono::steady_clock::now();
    if (left <= std::chrono::steady_clock::duration::zero()) {
      return fail(ErrorCode::kTimeout, "write to " + path_ + " timed out (device not reading)");
    }
    pollfd p{fd_, POLLOUT, 0};
    ::poll(&p, 1, poll_timeout_ms(std::chrono::duration<double>(left).count()));
    if ((p.revents & (POLLHUP | POLLERR)) != 0) {
      return fail(ErrorCode::kDisconnected, "port " + path_ + " disconnected");
    }
  }
  return done;
}

Result<std::size_t> SerialPort::read(std::span<std::uint8_t> buffer, double timeout_s) {
  for (;;) {
    ssize_t n = ::read(fd_, buffer.data(), buffer.size());
    if (n > 0) return static_cast<std::size_t>(n);
    if (n == 0) {
      // A tty in raw mode with VMIN=0 reads 0 when empty, but after a hang-up it keeps reading 0:
      // poll tells the two apart below.
    } else if (errno == EINTR) {
      continue;
    } else if (errno == EIO || errno == ENXIO) {
      return fail(ErrorCode::kDisconnected, "port " + path_ + " disconnected");
    } else if (errno != EAGAIN) {
      return fail(ErrorCode::kIo, "read from " + path_ + " failed: " + reason());
    }
    pollfd p{fd_, POLLIN, 0};
    int r = ::poll(&p, 1, poll_timeout_ms(timeout_s));
    if (r < 0 && errno == EINTR) return std::size_t{0};
    if (r <= 0) return std::size_t{0};
    if ((p.revents & POLLIN) == 0 && (p.revents & (POLLHUP | POLLERR)) != 0) {
      return fail(ErrorCode::kDisconnected, "port " + path_ + " disconnected");
    }
    timeout_s = 0.0;  // data is ready: read it without waiting again
    if ((p.revents & POLLIN) != 0) {
      n = ::read(fd_, buffer.data(), buffer.size());
      if (n > 0) return static_cast<std::size_t>(n);
      if (n == 0 || errno == EIO || errno == ENXIO) {
        return fail(ErrorCode::kDisconnected, "port " + path_ + " disconnected");
      }
      if (errno == EAGAIN || errno == EINTR) return std::size_t{0};
      return fail(ErrorCode::kIo, "read from " + path_ + " failed: " + reason());
    }
    return std::size_t{0};
  }
}

}  // namespace sea::link
