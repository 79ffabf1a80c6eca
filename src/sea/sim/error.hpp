// Errors of the sim layer (the virtual SEA): creating the pseudo-terminal, serving it. Messages are one line
// and name what failed and the system's reason; sea-sim prints them and exits 4.
#pragma once

#include <expected>
#include <string>

namespace sea::sim {

enum class ErrorCode {
  kPty,   // posix_openpt / grantpt / unlockpt / ptsname / termios failed
  kIo,    // reading or writing the PTY master failed (other than a disconnect)
  kLink,  // the --link symlink cannot be made
};

struct Error {
  ErrorCode code;
  std::string message;
};

template <class T>
using Result = std::expected<T, Error>;

inline std::unexpected<Error> fail(ErrorCode code, std::string message) {
  return std::unexpected<Error>(Error{code, std::move(message)});
}

}  // namespace sea::sim
