// sea-sim: the virtual SEA on a pseudo-terminal. Prints the PTY's path as the first line of stdout, then
// serves the device core with the simulated plant as its HAL until SIGINT/SIGTERM. Any sea tool talks to it
// as to a real actuator: `sea-chirp --port /dev/pts/N ...`.
#include <signal.h>

#include <CLI/CLI.hpp>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <optional>
#include <string>

#include "common/default_config.hpp"
#include "common/exit_codes.hpp"
#include "sea/io/plant_config_json.hpp"
#include "sea/sim/pty.hpp"
#include "sea/sim/pty_server.hpp"
#include "sea/sim/virtual_sea.hpp"
#include "sea/version.hpp"

using sea::apps::kExitBadInput;
using sea::apps::kExitLink;
using sea::apps::kExitUsage;

namespace {

std::atomic<bool> g_stop{false};

extern "C" void on_signal(int) { g_stop.store(true); }

int error(const std::string& message, int code) {
  std::cerr << "sea-sim: error: " << message << "\n";
  return code;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "The virtual SEA: the real device core driving a simulated plant, served on a pseudo-terminal.\n"
      "Prints the PTY path as the first line of stdout; connect any sea tool to it with --port PATH."};
  std::string config_path;
  std::string link_path;
  double speed = 1.0;
  bool fast = false;
  uint32_t baud = 0;
  uint64_t seed = 1;
  int protocol_version = -1;
  bool version = false;
  app.add_option("--config", config_path,
                 "virtual SEA config (plant, non-idealities, device limits); default configs/sim.json, "
                 "or the ideal paper plant when that file does not exist");
  app.add_option("--link", link_path, "also make this symlink to the PTY (removed on exit)");
  auto* speed_opt =
      app.add_option("--speed", speed, "simulated seconds per wall second (default 1)")->check(CLI::PositiveNumber);
  app.add_flag("--fast", fast, "run as fast as the host reads while a chirp or run is active (nothing dropped)")
      ->excludes(speed_opt);
  app.add_option("--baud", baud,
                 "pace output like a UART at this baud rate (10 bits per byte); telemetry that does not "
                 "fit is dropped and counted, as on a real link (default: unpaced)");
  app.add_option("--seed", seed, "seed of the sensor noise and random disturbance (default 1)");
  app.add_option("--protocol-version", protocol_version,
                 "report this protocol version in INFO (for testing hosts against a mismatch)")
      ->group("");  // hidden
  app.add_flag("--version", version, "print the version and exit");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return e.get_exit_code() == 0 ? app.exit(e) : (app.exit(e), kExitUsage);
  }
  if (version) {
    std::cout << "sea-sim " << sea::kVersion << "\n";
    return 0;
  }

  sea::io::SimConfig config;
  if (config_path.empty()) config_path = sea::apps::default_config_path("sim.json");
  if (!config_path.empty()) {
    auto c = sea::io::read_sim_config(config_path);
    if (!c) return error(c.error().message, kExitBadInput);
    config = *c;
  } else {
    std::cerr << "sea-sim: no --config and no configs/sim.json here: serving the ideal paper plant\n";
  }
  const sea::device::DeviceConfig device =
      sea::sim::device_config_with_limits(config.plant, config.device.u_max, config.device.y_max,
                                          config.device.watchdog_ms, config.device.max_sample_rate_hz);

  auto pty = sea::sim::Pty::open();
  if (!pty) return error(pty.error().message, kExitLink);
  if (!link_path.empty()) {
    if (auto r = pty->make_link(link_path); !r) return error(r.error().message, kExitLink);
  }

  struct sigaction sa {};
  sa.sa_handler = on_signal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
  signal(SIGPIPE, SIG_IGN);

  sea::sim::VirtualSea sea(config.plant, device, seed);
  if (protocol_version >= 0) {
    sea.set_reported_protocol_version(static_cast<uint16_t>(protocol_version));
  }
  sea::sim::ServeOptions options;
  options.clock.mode = fast ? sea::sim::ClockMode::kFast : sea::sim::ClockMode::kRealTime;
  options.clock.speed = speed;
  // Half the watchdog: a host pinging every quarter of it (sea::link::Session) never meets the limit.
  options.clock.lead_s = device.watchdog_ms / 2000.0;
  options.baud = baud;
  if (fast && baud > 0) {
    std::cerr << "sea-sim: note: --baud does not apply with --fast (there is no wall clock to pace)\n";
  }

  // The first line of stdout is the contract with scripts and tests: the path, flushed at once.
  std::printf("%s\n", pty->slave_path().c_str());
  std::fflush(stdout);
  std::cerr << "sea-sim " << sea::kVersion << ": serving " << pty->slave_path()
            << (link_path.empty() ? "" : " (" + link_path + ")") << ", "
            << (fast ? std::string("fast") : "speed " + std::to_string(speed).substr(0, 5) + "x")
            << (baud > 0 && !fast ? ", " + std::to_string(baud) + " baud" : "") << "; Ctrl-C to stop\n";

  sea::sim::PtyServer server(&sea, &*pty, options);
  auto r = server.serve(g_stop);
  const auto& st = server.stats();
  const auto& ds = sea.device().stats();
  std::cerr << "sea-sim: stopped after " << st.samples << " samples, " << st.connections
            << " connection(s); device: " << ds.frames_rejected << " frame(s) rejected, " << ds.replays
            << " replay(s), " << ds.replies_dropped << " reply(ies) dropped, " << ds.telemetry_dropped
            << " telemetry frame(s) dropped, " << ds.overruns << " overrun(s) (" << st.stalls_caught_up
            << " caught up, " << st.stalls_skipped
            << " skipped: " << static_cast<long long>(std::llround(st.skipped_s * 1000.0))
            << " ms not simulated), worst tick " << ds.worst_tick_us << " us";
  if (st.watchdog_faults > 0) {
    std::cerr << "; " << st.watchdog_faults << " watchdog fault(s), the last "
              << static_cast<long long>(std::llround(st.host_silence_at_fault_s * 1000.0))
              << " ms (wall) after the host's last byte";
  }
  std::cerr << "\n";
  if (!r) return error(r.error().message, kExitLink);
  return 0;
}
