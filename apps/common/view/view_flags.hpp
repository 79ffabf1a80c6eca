// The view's flags, the same on every tool that has it (sea-chirp, sea-run, sea-view): --view [PORT] and
// --view-address ADDR, and the start of the server with its one URL line on stderr
// ("sea-run: view: http://127.0.0.1:PORT/?token=..."), a warning for an address other than the loopback.
#pragma once

#include <CLI/CLI.hpp>
#include <cstdint>
#include <expected>
#include <memory>
#include <string>

#include "common/tool.hpp"
#include "common/view/live_view.hpp"

namespace sea::apps::view {

struct ViewFlags {
  bool enabled = false;
  int port = 0;  // 0: a free port
  std::string address = "127.0.0.1";
};

// `always`: the tool is the view (sea-view): --view is not offered, only --view-port and --view-address.
void add_view_flags(CLI::App& app, ViewFlags& flags, bool always = false);

// Starts the view with the flags' address and port over `options`, prints the URL line (and the warning for
// a non-loopback address) through `tool`. Errors: the one line for kExitUsage (address, port in use).
std::expected<std::unique_ptr<LiveView>, Failure> start_view(const Tool& tool, const ViewFlags& flags,
                                                             ViewOptions options);

// Rate-limits a tool's status updates to the page's frame rate (the status strings are built only then).
class StatusThrottle {
 public:
  explicit StatusThrottle(double period_s = 0.1) : period_s_(period_s) {}
  // True at most once per period (and always the first time).
  bool due();

 private:
  double period_s_;
  double last_s_ = -1e300;
};

}  // namespace sea::apps::view
