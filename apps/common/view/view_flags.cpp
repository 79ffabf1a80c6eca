#include "common/view/view_flags.hpp"

#include <chrono>

#include "common/exit_codes.hpp"

namespace sea::apps::view {

void add_view_flags(CLI::App& app, ViewFlags& flags, bool always) {
  if (always) {
    flags.enabled = true;
    app.add_option("--view-port", flags.port, "TCP port of the page (default: a free port)")
        ->check(CLI::Range(0, 65535));
  } else {
    app.add_option("--view", flags.port,
                   "serve a live web view of the run on 127.0.0.1 (PORT, default a free one) and print its URL; "
                   "write --view=PORT or put --view after the positional arguments")
        ->expected(0, 1)
        ->default_str("0")
        ->check(CLI::Range(0, 65535))
        ->each([&flags](const std::string&) { flags.enabled = true; });
  }
  app.add_option("--view-address", flags.address,
                 "address the view listens on (default 127.0.0.1; another one is reachable from the network, "
                 "guarded only by the URL's token)");
}

std::expected<std::unique_ptr<LiveView>, Failure> start_view(const Tool& tool, const ViewFlags& flags,
                                                             ViewOptions options) {
  options.address = flags.address;
  options.port = static_cast<uint16_t>(flags.port);
  auto v = LiveView::start(options);
  if (!v) return std::unexpected(Failure{"view: " + v.error(), kExitUsage});
  if (flags.address != "127.0.0.1" && flags.address != "::1") {
    tool.warn("the view listens on " + flags.address +
              ", not only on this machine: whoever has the URL's token can see the run and stop it");
  }
  tool.say("view: " + (*v)->url());
  return std::move(*v);
}

bool StatusThrottle::due() {
  const double now = std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
  if (now - last_s_ < period_s_) return false;
  last_s_ = now;
  return true;
}

}  // namespace sea::apps::view
