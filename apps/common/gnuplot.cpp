#include "common/gnuplot.hpp"

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <system_error>
#include <vector>

namespace sea::apps {
namespace {

struct Spawned {
  int spawn_error = 0;  // errno of posix_spawnp (ENOENT: not on PATH); 0 when it started
  int status = -1;      // waitpid status
  std::string err;      // what it wrote on stderr (the last 64 KiB)
};

// argv[0] is looked up on PATH. stdin and stdout are /dev/null; stderr is read until the child closes it.
Spawned spawn_and_wait(const std::vector<std::string>& argv, const std::filesystem::path& working_dir) {
  Spawned out;
  int fds[2];
  if (::pipe2(fds, O_CLOEXEC) != 0) {
    out.spawn_error = errno;
    return out;
  }
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_adddup2(&actions, fds[1], STDERR_FILENO);  // dup2 clears FD_CLOEXEC on stderr
  if (!working_dir.empty()) posix_spawn_file_actions_addchdir_np(&actions, working_dir.c_str());
  std::vector<char*> args;
  args.reserve(argv.size() + 1);
  for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  pid_t pid = -1;
  // gnuplot gets the default signal dispositions, not the tool's (a tool may ignore SIGPIPE).
  posix_spawnattr_t attr;
  posix_spawnattr_init(&attr);
  sigset_t defaults;
  sigemptyset(&defaults);
  sigaddset(&defaults, SIGPIPE);
  sigaddset(&defaults, SIGINT);
  posix_spawnattr_setsigdefault(&attr, &defaults);
  posix_spawnattr_setflags(&attr, POSIX_SPAWN_SETSIGDEF);
  const int rc = ::posix_spawnp(&pid, args[0], &actions, &attr, args.data(), environ);
  posix_spawnattr_destroy(&attr);
  posix_spawn_file_actions_destroy(&actions);
  ::close(fds[1]);
  if (rc != 0) {
    ::close(fds[0]);
    out.spawn_error = rc;
    return out;
  }
  char buf[4096];
  for (;;) {
    const ssize_t n = ::read(fds[0], buf, sizeof buf);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) break;
    out.err.append(buf, static_cast<size_t>(n));
    if (out.err.size() > 65536) out.err.erase(0, out.err.size() - 65536);
  }
  ::close(fds[0]);
  while (::waitpid(pid, &out.status, 0) < 0 && errno == EINTR) {
  }
  return out;
}

std::string last_line(std::string text) {
  while (!text.empty() && (text.back() == '\n' || text.back() == '\r' || text.back() == ' ')) text.pop_back();
  const auto nl = text.rfind('\n');
  return nl == std::string::npos ? text : text.substr(nl + 1);
}

}  // namespace

std::expected<void, std::string> run_gnuplot(const std::filesystem::path& script,
                                             const std::filesystem::path& working_dir) {
  std::error_code ec;
  const std::filesystem::path path = working_dir.empty() ? script : std::filesystem::absolute(script, ec);
  if (!working_dir.empty() && !std::filesystem::is_directory(working_dir, ec)) {
    return std::unexpected("cannot run gnuplot in " + working_dir.string() + ": not a directory");
  }
  const Spawned s = spawn_and_wait({"gnuplot", path.string()}, working_dir);
  if (s.spawn_error == ENOENT) {
    return std::unexpected(std::string("gnuplot is not installed (not found on PATH; Debian: gnuplot-nox)"));
  }
  if (s.spawn_error != 0) {
    return std::unexpected("cannot start gnuplot: " + std::string(std::strerror(s.spawn_error)));
  }
  if (WIFEXITED(s.status) && WEXITSTATUS(s.status) == 0) return {};
  std::string why = last_line(s.err);
  if (why.empty()) {
    why = WIFSIGNALED(s.status) ? "killed by signal " + std::to_string(WTERMSIG(s.status))
                                : "exit status " + std::to_string(WIFEXITED(s.status) ? WEXITSTATUS(s.status) : -1);
  }
  return std::unexpected("gnuplot failed on " + script.string() + ": " + why);
}

bool gnuplot_available() {
  const Spawned s = spawn_and_wait({"gnuplot", "--version"}, {});
  return s.spawn_error == 0 && WIFEXITED(s.status) && WEXITSTATUS(s.status) == 0;
}

std::string gnuplot_quote(std::string_view text) {
  const bool control =
      std::any_of(text.begin(), text.end(), [](char c) { return static_cast<unsigned char>(c) < 0x20; });
  if (!control) {
    std::string out = "'";
    for (const char c : text) {
      out += c;
      if (c == '\'') out += '\'';
    }
    return out + "'";
  }
  // A single-quoted string cannot hold a newline (the command ends there): double quotes, where gnuplot reads
  // C-style escapes; \ooo (three octal digits) for every control character.
  std::string out = "\"";
  for (const char c : text) {
    const auto b = static_cast<unsigned char>(c);
    if (c == '"' || c == '\\') {
      out += '\\';
      out += c;
    } else if (b < 0x20) {
      out += '\\';
      out += static_cast<char>('0' + (b >> 6));
      out += static_cast<char>('0' + ((b >> 3) & 7));
      out += static_cast<char>('0' + (b & 7));
    } else {
      out += c;
    }
  }
  return out + "\"";
}

}  // namespace sea::apps
