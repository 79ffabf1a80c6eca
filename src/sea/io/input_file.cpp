#include "sea/io/input_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

namespace sea::io {
namespace {

constexpr std::string_view kBom = "\xEF\xBB\xBF";
constexpr std::size_t kReadChunkBytes = std::size_t{1} << 16;

std::string size_text(std::uint64_t bytes) {
  if (bytes >= (std::uint64_t{1} << 30) && bytes % (std::uint64_t{1} << 30) == 0) {
    return std::to_string(bytes >> 30) + " GiB";
  }
  if (bytes >= (std::uint64_t{1} << 20) && bytes % (std::uint64_t{1} << 20) == 0) {
    return std::to_string(bytes >> 20) + " MiB";
  }
  return std::to_string(bytes) + " bytes";
}

// What a path that is not a readable file is, for the message.
const char* kind_text(mode_t mode) {
  if (S_ISDIR(mode)) return "is a directory";
  if (S_ISCHR(mode)) return "is a character device, not a file";
  if (S_ISBLK(mode)) return "is a block device, not a file";
  if (S_ISSOCK(mode)) return "is a socket, not a file";
  return "is not a regular file";
}

bool readable_kind(mode_t mode) { return S_ISREG(mode) || S_ISFIFO(mode); }

// Offset of the first byte that makes `probe` not UTF-8 text (NUL counts as binary), or npos. A sequence
// cut by the end of the probe is accepted: the probe boundary is arbitrary.
std::size_t first_binary_byte(std::string_view probe) {
  std::size_t i = 0;
  while (i < probe.size()) {
    const auto c = static_cast<unsigned char>(probe[i]);
    if (c == 0) return i;
    if (c < 0x80) {
      ++i;
      continue;
    }
    std::size_t extra = 0;
    if (c >= 0xC2 && c <= 0xDF) {
      extra = 1;
    } else if (c >= 0xE0 && c <= 0xEF) {
      extra = 2;
    } else if (c >= 0xF0 && c <= 0xF4) {
      extra = 3;
    } else {
      return i;
    }
    for (std::size_t k = 1; k <= extra; ++k) {
      if (i + k >= probe.size()) return std::string_view::npos;
      const auto cc = static_cast<unsigned char>(probe[i + k]);
      if ((cc & 0xC0) != 0x80) return i;
    }
    i += extra + 1;
  }
  return std::string_view::npos;
}

int line_of_offset(std::string_view text, std::size_t offset) {
  int line = 1;
  for (std::size_t i = 0; i < offset && i < text.size(); ++i) {
    if (text[i] == '\n') ++line;
  }
  return line;
}

}  // namespace

std::string_view skip_bom(std::string_view text) {
  if (text.starts_with(kBom)) text.remove_prefix(kBom.size());
  return text;
}

Result<void> check_text(std::string_view text, const std::string& path, const InputLimits& limits) {
  const std::size_t bad = first_binary_byte(text.substr(0, kTextProbeBytes));
  if (bad != std::string_view::npos) {
    return fail(ErrorCode::kParse, path + " line " + std::to_string(line_of_offset(text, bad)) +
                                       ": binary data (byte " + std::to_string(bad) + " is not UTF-8 text); expected " +
                                       limits.expected);
  }
  std::size_t start = 0;
  int line = 1;
  while (start < text.size()) {
    const void* nl = std::memchr(text.data() + start, '\n', text.size() - start);
    const std::size_t end =
        nl == nullptr ? text.size() : static_cast<std::size_t>(static_cast<const char*>(nl) - text.data());
    if (end - start > limits.max_line_bytes) {
      return fail(ErrorCode::kParse, path + " line " + std::to_string(line) + ": a line longer than " +
                                         size_text(limits.max_line_bytes) + "; expected " + limits.expected);
    }
    start = end + 1;
    ++line;
  }
  return {};
}

Result<std::string> read_file(const std::string& path, const InputLimits& limits) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) {
    return fail(ErrorCode::kFileNotFound, path + ": cannot open: " + std::strerror(errno));
  }
  // Refused before open(): opening a device may have effects, and reading /dev/zero would never end.
  if (!readable_kind(st.st_mode)) {
    return fail(ErrorCode::kFileNotFound, path + ": " + kind_text(st.st_mode) + " (expected " + limits.expected + ")");
  }
  const std::string too_large =
      path + ": larger than " + size_text(limits.max_bytes) + ", the most " + limits.expected + " may have";
  if (S_ISREG(st.st_mode) && static_cast<std::uint64_t>(st.st_size) > limits.max_bytes) {
    return fail(ErrorCode::kInvalid, too_large);
  }
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NOCTTY);
  if (fd < 0) return fail(ErrorCode::kFileNotFound, path + ": cannot open: " + std::strerror(errno));
  // The path may have changed between stat() and open(): what was opened is checked again.
  if (::fstat(fd, &st) != 0 || !readable_kind(st.st_mode)) {
    ::close(fd);
    return fail(ErrorCode::kFileNotFound, path + ": " + kind_text(st.st_mode) + " (expected " + limits.expected + ")");
  }
  std::string text;
  // The whole file and one chunk past it (the read that finds the end): one allocation, never a copy of a
  // 2 GiB buffer into a larger one.
  if (S_ISREG(st.st_mode)) text.reserve(static_cast<std::size_t>(st.st_size) + kReadChunkBytes);
  // Whatever the size missed (a pipe, a file still growing) is appended in chunks, up to the bound.
  std::size_t size = 0;
  for (;;) {
    if (text.size() < size + kReadChunkBytes) text.resize(size + kReadChunkBytes);
    const ssize_t n = ::read(fd, text.data() + size, kReadChunkBytes);
    if (n < 0) {
      if (errno == EINTR) continue;
      const std::string reason = std::strerror(errno);
      ::close(fd);
      return fail(ErrorCode::kIo, std::string(path).append(": read failed: ").append(reason));
    }
    if (n == 0) break;
    size += static_cast<std::size_t>(n);
    if (size > limits.max_bytes) {
      ::close(fd);
      return fail(ErrorCode::kInvalid, too_large);
    }
  }
  ::close(fd);
  text.resize(size);
  if (text.starts_with(kBom)) text.erase(0, kBom.size());
  if (auto checked = check_text(text, path, limits); !checked) return std::unexpected(checked.error());
  return text;
}

}  // namespace sea::io
