// What every tool does the same way: its lines on stderr ("sea-run: error: ..."), its flag parse with CLI11's
// own --version, and the UTC time stamp it writes into a log's metadata. One definition, so the five tools
// cannot drift apart (the exit codes are in exit_codes.hpp).
#pragma once

#include <CLI/CLI.hpp>
#include <exception>
#include <optional>
#include <string>
#include <string_view>

#include "common/exit_codes.hpp"

namespace sea::apps {

// Why a step of a tool stopped: the one line for stderr and the exit code (exit_codes.hpp).
struct Failure {
  std::string message;
  int code = 0;
};

class Tool {
 public:
  explicit Tool(std::string_view name) : name_(name) {}
  const std::string& name() const { return name_; }

  // "<tool>: error: <message>" on stderr.
  void error(std::string_view message) const;
  // The same, returning `code`, so a main can `return tool.fail(..., kExitBadInput)`.
  int fail(std::string_view message, int code) const;
  int fail(const Failure& f) const { return fail(f.message, f.code); }
  // "<tool>: warning: <message>".
  void warn(std::string_view message) const;
  // "<tool>: note: <message>".
  void note(std::string_view message) const;
  // "<tool>: <message>" (progress and summary lines).
  void say(std::string_view message) const;

  // --version through CLI11's version flag: prints "<tool> <version>" on stdout and exits 0 (help2man and
  // scripts/test-install.sh read that line).
  void add_version_flag(CLI::App& app) const;
  // Parses the flags. Empty: go on; else the exit code to return (0 after --help or --version, 2 after a bad
  // flag, whose message CLI11 has printed).
  std::optional<int> parse(CLI::App& app, int argc, char** argv) const;

  // A tool's whole main(): in guard, the app described by `description` with the flags `add_flags(app)` declares
  // and --version, the parse (--help, --version and a bad flag end here), then `body()`'s exit code.
  //
  //   int main(int argc, char** argv) {
  //     Flags flags;
  //     return kTool.run(argc, argv, "What the tool does.", [&](CLI::App& app) { add_flags(app, flags); },
  //                      [&] { return work(flags); });
  //   }
  template <class AddFlags, class Body>
  int run(int argc, char** argv, const std::string& description, AddFlags&& add_flags, Body&& body) const {
    return guard([&] {
      CLI::App app{description};
      add_flags(app);
      add_version_flag(app);
      if (const auto code = parse(app, argc, argv)) return *code;
      return body();
    });
  }

  // Runs a tool's main body: an exception that nothing in it caught (std::bad_alloc, a CLI11 or filesystem
  // error) becomes the one error line and kExitInternal instead of std::terminate and a core dump.
  template <class Body>
  int guard(Body&& body) const {
    try {
      return body();
    } catch (const std::exception& e) {
      return fail(std::string("internal error: ") + e.what(), kExitInternal);
    } catch (...) {
      return fail("internal error: an unknown exception", kExitInternal);
    }
  }

 private:
  std::string name_;
};

// SIGINT and SIGTERM call `handler` (without SA_RESTART, so a blocking poll returns at once); SIGPIPE is
// ignored, so a closed pipe or socket is a write error and not the tool's death.
void install_stop_handlers(void (*handler)(int));

// The current time in UTC as ISO 8601, "2026-01-31T12:00:00Z".
std::string utc_timestamp();

// One word of a POSIX shell command the tools print for the user to run (advice such as sea-run's redesign
// command): as it is when it holds only characters no shell treats specially, else in single quotes (a ' inside
// as '\''). "" gives ''.
std::string shell_word(const std::string& word);

}  // namespace sea::apps
