#include "sea/io/atomic_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <string_view>
#include <utility>

namespace sea::io {
namespace {

// A symlink chain longer than this is a loop (Linux's own limit is 40).
constexpr int kMaxLinkHops = 40;

std::string system_reason() { return std::strerror(errno); }

std::string parent_of(const std::string& path) {
  const std::filesystem::path p(path);
  return p.has_parent_path() ? p.parent_path().string() : std::string(".");
}

// How a message names the output: the path given, and where a link led.
std::string shown(const std::string& given, const std::string& target) {
  return target == given ? given : given + " (a link to " + target + ")";
}

std::string mode_text(mode_t mode) {
  char buf[8];
  std::snprintf(buf, sizeof buf, "%04o", static_cast<unsigned>(mode & 07777));
  return buf;
}

Result<void> write_all(int fd, std::string_view content, const std::string& path) {
  std::size_t written = 0;
  while (written < content.size()) {
    const ssize_t n = ::write(fd, content.data() + written, content.size() - written);
    if (n < 0) {
      if (errno == EINTR) continue;
      return fail(ErrorCode::kIo, path + ": write failed: " + system_reason());
    }
    written += static_cast<std::size_t>(n);
  }
  return {};
}

// A character device or a FIFO, opened for writing where it is. A FIFO without a reader would block the
// open forever: it is refused instead.
Result<int> open_in_place(const OutputTarget& t, const std::string& given) {
  const int fd = ::open(t.path.c_str(), O_WRONLY | O_NOCTTY | O_CLOEXEC | O_NONBLOCK);
  if (fd < 0) {
    if (errno == ENXIO) {
      return fail(ErrorCode::kIo,
                  shown(given, t.path) + ": a FIFO without a reader; not written (start what reads it first)");
    }
    return fail(ErrorCode::kIo, shown(given, t.path) + ": cannot open for writing: " + system_reason());
  }
  const int flags = ::fcntl(fd, F_GETFL);
  if (flags >= 0) (void)::fcntl(fd, F_SETFL, flags & ~O_NONBLOCK);  // blocking writes from here on
  return fd;
}

// A new file beside `target` that no other process has: O_EXCL on a fresh name, mode 0666 minus the umask
// (the kernel applies it, so a new output gets the mode any other new file would).
Result<std::pair<int, std::string>> create_temporary(const std::string& target, const std::string& given) {
  static std::atomic<unsigned> counter{0};
  const std::filesystem::path t(target);
  const std::string dir = parent_of(target);
  for (int attempt = 0; attempt < 100; ++attempt) {
    const std::string name =
        (std::filesystem::path(dir) / ("." + t.filename().string() + ".tmp" + std::to_string(::getpid()) + "-" +
                                       std::to_string(counter.fetch_add(1))))
            .string();
    const int fd = ::open(name.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
    if (fd >= 0) return std::pair<int, std::string>{fd, name};
    if (errno != EEXIST) break;
  }
  return fail(ErrorCode::kIo,
              shown(given, target) + ": cannot create a temporary file in '" + dir + "': " + system_reason());
}

// The rename is durable once the directory entry is: fsync the directory too (best effort; some file
// systems refuse to sync a directory).
void sync_directory(const std::string& dir) {
  const int fd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) return;
  (void)::fsync(fd);
  ::close(fd);
}

}  // namespace

Result<OutputTarget> resolve_output(const std::string& path) {
  if (path.empty()) return fail(ErrorCode::kIo, "an empty output path");
  std::string current = path;
  for (int hop = 0;; ++hop) {
    struct stat st {};
    if (::lstat(current.c_str(), &st) != 0) {
      const int err = errno;
      if (err == ENOENT) {
        const std::string dir = parent_of(current);
        struct stat ds {};
        if (::stat(dir.c_str(), &ds) != 0 || !S_ISDIR(ds.st_mode)) {
          return fail(ErrorCode::kIo, shown(path, current) + ": the directory '" + dir + "' does not exist");
        }
        return OutputTarget{current, OutputTarget::kAbsent, 0, 0, 0};
      }
      if (err == ENOTDIR) {
        return fail(ErrorCode::kIo, shown(path, current) + ": a component of the path is not a directory");
      }
      return fail(ErrorCode::kIo, shown(path, current) + ": cannot inspect: " + std::strerror(err));
    }
    if (S_ISLNK(st.st_mode)) {
      if (hop >= kMaxLinkHops) return fail(ErrorCode::kIo, path + ": too many levels of symbolic links");
      std::string target(4096, '\0');
      const ssize_t n = ::readlink(current.c_str(), target.data(), target.size());
      if (n < 0 || static_cast<std::size_t>(n) >= target.size()) {
        return fail(ErrorCode::kIo, shown(path, current) + ": cannot read the symbolic link: " + system_reason());
      }
      target.resize(static_cast<std::size_t>(n));
      // A relative link is relative to the directory that holds it.
      current = target.front() == '/' ? target : (std::filesystem::path(parent_of(current)) / target).string();
      continue;
    }
    const std::string name = shown(path, current);
    if (S_ISDIR(st.st_mode)) return fail(ErrorCode::kIo, name + ": is a directory (expected a file name)");
    if (S_ISREG(st.st_mode)) {
      const bool no_write_bit = (st.st_mode & 0222) == 0;
      if (no_write_bit || ::access(current.c_str(), W_OK) != 0) {
        const std::string why = !no_write_bit && errno == EROFS ? "is on a read-only file system"
                                                                : "is read-only (mode " + mode_text(st.st_mode) + ")";
        return fail(ErrorCode::kIo, std::string(name).append(": ").append(why).append(
                                        "; not replaced (make it writable, or choose another path)"));
      }
      return OutputTarget{current, OutputTarget::kRegular, st.st_mode & 07777, st.st_uid, st.st_gid};
    }
    if (S_ISCHR(st.st_mode) || S_ISFIFO(st.st_mode)) {
      return OutputTarget{current, OutputTarget::kInPlace, 0, 0, 0};
    }
    if (S_ISBLK(st.st_mode)) return fail(ErrorCode::kIo, name + ": is a block device; not written");
    if (S_ISSOCK(st.st_mode)) return fail(ErrorCode::kIo, name + ": is a socket; not written");
    return fail(ErrorCode::kIo, name + ": is not a regular file; not written");
  }
}

Result<void> write_file_atomic(const std::string& path, const std::string& content) {
  auto target = resolve_output(path);
  if (!target) return std::unexpected(target.error());
  const std::string name = shown(path, target->path);
  if (target->kind == OutputTarget::kInPlace) {
    auto fd = open_in_place(*target, path);
    if (!fd) return std::unexpected(fd.error());
    auto w = write_all(*fd, content, name);
    if (::close(*fd) != 0 && w) return fail(ErrorCode::kIo, name + ": close failed: " + system_reason());
    return w;
  }
  auto tmp = create_temporary(target->path, path);
  if (!tmp) return std::unexpected(tmp.error());
  const auto [fd, tmp_path] = *tmp;
  auto abandon = [&, fd = fd, tmp_path = tmp_path](const std::string& what) {
    const std::string reason = system_reason();
    if (fd >= 0) ::close(fd);
    ::unlink(tmp_path.c_str());
    return fail(ErrorCode::kIo, name + ": " + what + ": " + reason);
  };
  if (auto w = write_all(fd, content, name); !w) {
    ::close(fd);
    ::unlink(tmp_path.c_str());
    return w;
  }
  if (target->kind == OutputTarget::kRegular) {
    // The replaced file's mode and owner (the owner only where allowed: root, or a group of this user).
    if (::fchmod(fd, target->mode) != 0) return abandon("cannot keep the file's mode " + mode_text(target->mode));
    if (::fchown(fd, target->uid, target->gid) != 0) {
      (void)::fchown(fd, static_cast<uid_t>(-1), target->gid);
    }
  }
  if (::fsync(fd) != 0) return abandon("sync failed");
  if (::close(fd) != 0) return abandon("close failed");
  if (std::rename(tmp_path.c_str(), target->path.c_str()) != 0) {
    const std::string reason = system_reason();
    ::unlink(tmp_path.c_str());
    return fail(ErrorCode::kIo, name + ": cannot replace the file: " + reason);
  }
  sync_directory(parent_of(target->path));
  return {};
}

namespace {

// resolve_output, and an existing regular file refused unless `overwrite`.
Result<OutputTarget> resolve_stream(const std::string& path, bool overwrite) {
  auto target = resolve_output(path);
  if (target && target->kind == OutputTarget::kRegular && !overwrite) {
    return fail(ErrorCode::kExists, shown(path, target->path) + ": file exists (use --force to overwrite it)");
  }
  return target;
}

}  // namespace

Result<StagedStream> open_staged_stream(const std::string& path, bool overwrite) {
  auto target = resolve_stream(path, overwrite);
  if (!target) return std::unexpected(target.error());
  if (target->kind != OutputTarget::kRegular) {
    auto fd = open_output_stream(path, overwrite);
    if (!fd) return std::unexpected(fd.error());
    return StagedStream{*fd, {}, target->path, shown(path, target->path)};
  }
  auto tmp = create_temporary(target->path, path);
  if (!tmp) return std::unexpected(tmp.error());
  StagedStream s{tmp->first, tmp->second, target->path, shown(path, target->path)};
  // The replaced file's mode and owner, as write_file_atomic keeps them.
  if (::fchmod(s.fd, target->mode) != 0) {
    const std::string reason = system_reason();
    ::close(s.fd);
    ::unlink(s.temp_path.c_str());
    return fail(ErrorCode::kIo, s.shown + ": cannot keep the file's mode " + mode_text(target->mode) + ": " + reason);
  }
  if (::fchown(s.fd, target->uid, target->gid) != 0) {
    (void)::fchown(s.fd, static_cast<uid_t>(-1), target->gid);
  }
  return s;
}

Result<void> commit_staged_stream(StagedStream* s) {
  if (s->temp_path.empty()) return {};
  const std::string temp = std::exchange(s->temp_path, {});
  if (std::rename(temp.c_str(), s->target_path.c_str()) != 0) {
    const std::string reason = system_reason();
    ::unlink(temp.c_str());
    return fail(ErrorCode::kIo, s->shown + ": cannot replace the file: " + reason);
  }
  sync_directory(parent_of(s->target_path));
  return {};
}

void discard_staged_stream(StagedStream* s) {
  if (s->temp_path.empty()) return;
  ::unlink(s->temp_path.c_str());
  s->temp_path.clear();
}

Result<void> check_output_stream(const std::string& path, bool overwrite) {
  auto target = resolve_stream(path, overwrite);
  if (!target) return std::unexpected(target.error());
  return {};
}

Result<int> open_output_stream(const std::string& path, bool overwrite) {
  auto target = resolve_stream(path, overwrite);
  if (!target) return std::unexpected(target.error());
  if (target->kind == OutputTarget::kInPlace) return open_in_place(*target, path);
  const std::string name = shown(path, target->path);
  // O_EXCL for a new file: the check above and the creation are one system call, so a file that appears in
  // between is not clobbered either.
  const int flags = O_WRONLY | O_CLOEXEC | (target->kind == OutputTarget::kAbsent ? O_CREAT | O_EXCL : O_TRUNC);
  const int fd = ::open(target->path.c_str(), flags, 0666);
  if (fd < 0) {
    if (errno == EEXIST) return fail(ErrorCode::kExists, name + ": file exists (use --force to overwrite it)");
    return fail(ErrorCode::kIo, name + ": cannot create: " + system_reason());
  }
  return fd;
}

}  // namespace sea::io
