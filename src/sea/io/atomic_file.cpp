#include "sea/io/atomic_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace sea::io {
namespace {

std::string system_reason() { return std::strerror(errno); }

}  // namespace

Result<void> write_file_atomic(const std::string& path, const std::string& content) {
  const std::filesystem::path target(path);
  const std::filesystem::path dir = target.has_parent_path() ? target.parent_path() : ".";
  std::string tmpl = (dir / ("." + target.filename().string() + ".tmpXXXXXX")).string();
  const int fd = ::mkstemp(tmpl.data());
  if (fd < 0) {
    return fail(ErrorCode::kIo, path + ": cannot create a temporary file: " + system_reason());
  }
  size_t written = 0;
  while (written < content.size()) {
    const ssize_t n = ::write(fd, content.data() + written, content.size() - written);
    if (n < 0) {
      if (errno == EINTR) continue;
      const std::string reason = system_reason();
      ::close(fd);
      ::unlink(tmpl.c_str());
      return fail(ErrorCode::kIo, std::string(path).append(": write failed: ").append(reason));
    }
    written += static_cast<size_t>(n);
  }
  if (::fsync(fd) != 0 || ::fchmod(fd, 0644) != 0) {
    const std::string reason = system_reason();
    ::close(fd);
    ::unlink(tmpl.c_str());
    return fail(ErrorCode::kIo, path + ": sync failed: " + reason);
  }
  if (::close(fd) != 0) {
    const std::string reason = system_reason();
    ::unlink(tmpl.c_str());
    return fail(ErrorCode::kIo, path + ": close failed: " + reason);
  }
  if (std::rename(tmpl.c_str(), path.c_str()) != 0) {
    const std::string reason = system_reason();
    ::unlink(tmpl.c_str());
    return fail(ErrorCode::kIo, path + ": cannot replace the file: " + reason);
  }
  return {};
}

Result<std::string> read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    return fail(ErrorCode::kFileNotFound, path + ": cannot open: " + system_reason());
  }
  std::ostringstream buffer;
  buffer << in.rdbuf();
  if (in.bad()) {
    return fail(ErrorCode::kIo, path + ": read failed");
  }
  return buffer.str();
}

}  // namespace sea::io
