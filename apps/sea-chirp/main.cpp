// sea-chirp: excite the actuator with a linear chirp and log its response.
//
//   sea-chirp --port /dev/ttyACM0 -o log.csv            (a board)
//   sea-chirp --port $(sea-sim | head -1) -o log.csv   (the virtual SEA on a PTY)
//   sea-chirp --port sim -o log.csv                     (the virtual SEA in-process)
//
// The device generates the chirp on its own clock from the parameters; this tool only configures it, keeps
// it alive (heartbeat), logs the telemetry (flushed row by row) and checks the logged u against the same
// chirp formula (sea::device::chirp_value). The log is created only once the device has answered (a device that
// never answers leaves an old file as it was) and closes with `# end: ...`: "completed", or why the chirp ended
// early (common/activity.hpp). --amplitudes A1,A2 records the same sweep once per amplitude into one log with a
// sweep column (sweeps.hpp); --amplitude auto probes for the amplitude first (auto_amplitude.hpp). Exit codes
// (common/failure.hpp): 0 ok, 2 bad usage (also: output exists without
// --force), 3 bad config or chirp parameters (refused before anything moves; with --strict: saturation), or a
// log that cannot be written, 4 link or device failure: no answer, a lost link, a device that went silent or
// stopped before the chirp's end (with --strict: missing samples), 5 the device stopped on a fault (the watchdog
// included), 130 Ctrl-C.
#include <signal.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <expected>
#include <filesystem>
#include <iostream>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "auto_amplitude.hpp"
#include "chirp_recorder.hpp"
#include "chirp_session.hpp"
#include "chirp_view.hpp"
#include "common/activity.hpp"
#include "common/device_log.hpp"
#include "common/exit_codes.hpp"
#include "common/failure.hpp"
#include "common/flag_groups.hpp"
#include "common/gnuplot.hpp"
#include "common/link_summary.hpp"
#include "common/tool.hpp"
#include "flags.hpp"
#include "sea/base/format.hpp"
#include "sea/device/chirp.hpp"
#include "sea/device/protocol.hpp"
#include "sea/io/chirp_config_json.hpp"
#include "sea/io/csv_writer.hpp"
#include "sea/link/port_list.hpp"
#include "sea/link/session.hpp"
#include "sea/version.hpp"
#include "sweeps.hpp"

namespace {

using sea::chirp_app::ChirpFlags;
using sea::chirp_app::decimation_for_baud;
using sea::chirp_app::fmt;
using sea::chirp_app::Plan;
using sea::apps::Failure;
using sea::apps::kExitOk;
using sea::apps::kExitUsage;
using sea::apps::kExitBadInput;
using sea::apps::kExitLink;

std::atomic<bool> g_interrupted{false};
extern "C" void on_sigint(int) { g_interrupted.store(true); }

using sea::strf;

const sea::apps::Tool kTool("sea-chirp");

double wall_s() { return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count(); }

// Draws u and y over t with gnuplot, from a script PNG.gp deleted once the plot is drawn. If gnuplot fails, the
// script stays for a look (the message names it). Returns an error message, empty on success.
// `sweep_span_s` > 0 (--amplitudes): the sweeps side by side, sweep k shifted by k sweep_span_s (t restarts in each).
std::string plot(const std::string& csv, const std::string& png, const sea::io::ChirpConfig& cfg, bool dry_run,
                 double sweep_span_s = 0.0) {
  using sea::apps::gnuplot_quote;
  const std::string script_path = png + ".gp";
  auto label = [](const std::string& name, const std::string& unit) {
    return gnuplot_quote(unit.empty() ? name : name + " [" + unit + "]");
  };
  const std::string data = gnuplot_quote(csv);
  std::string s;
  s += "set terminal pngcairo size 1200,800\n";
  s += "set output " + gnuplot_quote(png) + "\n";
  s += "set datafile separator ','\nset key autotitle columnhead\nset grid\n";
  s +=
      dry_run ? "set multiplot layout 1,1 title 'planned chirp'\n" : "set multiplot layout 2,1 title 'sea-chirp log'\n";
  s += "set ylabel " + label(cfg.u_name, cfg.u_unit) + "\n";
  if (dry_run) {
    s += "set xlabel 't [s]'\nplot " + data + " using 1:2 with lines lw 1 title 'u planned'\n";
  } else {
    const std::string t = sweep_span_s > 0.0 ? strf("($2 + $5 * %.17g)", sweep_span_s) : "2";
    s += "plot " + data + " using " + t + ":3 with lines lw 1 title 'u'\n";
    s += std::string("set xlabel '") + (sweep_span_s > 0.0 ? "t, sweeps side by side" : "t") + " [s]'\nset ylabel " +
         label(cfg.y_name, cfg.y_unit) + "\n";
    s += "plot " + data + " using " + t + ":4 with lines lw 1 lc rgb '#c03030' title 'y'\n";
  }
  s += "unset multiplot\n";
  std::FILE* f = std::fopen(script_path.c_str(), "w");
  if (f == nullptr) return "cannot write " + script_path + ": " + std::strerror(errno);
  const bool written = std::fputs(s.c_str(), f) >= 0;
  if (std::fclose(f) != 0 || !written) {
    std::remove(script_path.c_str());
    return "cannot write " + script_path + " (disk full?)";
  }
  auto ran = sea::apps::run_gnuplot(script_path);
  if (!ran) return ran.error() + " (the script is kept there)";
  std::remove(script_path.c_str());
  return {};
}

class Progress {
 public:
  Progress(bool enabled, uint64_t total, double rate_hz)
      : enabled_(enabled), total_(total), rate_hz_(rate_hz), start_(wall_s()) {}
  void update(const sea::chirp_app::RecorderStats& s, uint64_t seq) {
    if (!enabled_) return;
    const double now = wall_s();
    if (now - last_ < 0.1) return;
    last_ = now;
    const double frac = total_ > 0 ? std::min(1.0, static_cast<double>(seq + 1) / static_cast<double>(total_)) : 0.0;
    const int width = 30;
    const int fill = static_cast<int>(frac * width);
    const double elapsed = now - start_;
    const double remaining = frac > 0.01 ? elapsed * (1.0 - frac) / frac : 0.0;
    std::cerr << strf("\r[%.*s%*s] %3d%%  t %.1f/%.1f s  elapsed %.0f s  remaining %.0f s  y [%.3g, %.3g] ", fill,
                      "##############################", width - fill, "", static_cast<int>(frac * 100),
                      static_cast<double>(seq) / rate_hz_, static_cast<double>(total_) / rate_hz_, elapsed, remaining,
                      s.y_min, s.y_max)
              << std::flush;
    shown_ = true;
  }
  void finish() {
    if (shown_) std::cerr << "\n";
    shown_ = false;
  }

 private:
  bool enabled_;
  uint64_t total_;
  double rate_hz_;
  double start_;
  double last_ = 0.0;
  bool shown_ = false;
};

// ---- options from the flags: flags.cpp ------------------------------------------------------------------

int list_serial_ports() {
  const auto ports = sea::link::list_ports();
  if (ports.empty()) std::cout << "no serial ports found (a sea-sim PTY is not listed: use the path it prints)\n";
  for (const auto& p : ports) std::cout << p.describe() << "\n";
  return kExitOk;
}

// ---- run: the dry run, or the chirp on the device -----------------------------------------------------------

// The planned excitation t,u into the output; no device.
int write_dry_run(const ChirpFlags& f, const Plan& plan) {
  if (plan.amplitude_auto) {
    return kTool.fail("--dry-run cannot plan --amplitude auto: the amplitude is chosen on the device", kExitUsage);
  }
  const auto& p = plan.cfg.chirp;
  const uint64_t planned = plan.planned;
  auto w = sea::io::CsvWriter::create(f.output, {.overwrite = f.force, .flush_each_row = false});
  if (!w) return kTool.fail(sea::apps::failure(w.error()));
  (void)w->meta("tool", std::string("sea-chirp ") + sea::kVersion + " --dry-run");
  (void)w->meta("start_time_utc", sea::apps::utc_timestamp());
  sea::chirp_app::write_chirp_meta([&w](const std::string& k, const std::string& v) { (void)w->meta(k, v); }, plan.cfg,
                                   plan.amplitudes);
  const bool sweeps = !plan.amplitudes.empty();
  std::vector<sea::io::CsvColumn> columns = {{"t", sea::io::CsvColumn::kFloat64}, {"u", sea::io::CsvColumn::kFloat32}};
  if (sweeps) columns.push_back({"sweep", sea::io::CsvColumn::kInteger});
  (void)w->header(std::move(columns));
  const std::vector<float> amplitudes = sweeps ? plan.amplitudes : std::vector<float>{p.amplitude};
  for (std::size_t j = 0; j < amplitudes.size(); ++j) {
    sea::device::ChirpParams q = p;
    q.amplitude = amplitudes[j];
    for (uint64_t k = 0; k < planned; ++k) {
      const double t = static_cast<double>(k) / p.sample_rate_hz;
      const double u = sea::device::chirp_value(q, t);
      auto r = sweeps ? w->row({t, u, static_cast<double>(j)}) : w->row({t, u});
      if (!r) return kTool.fail(sea::apps::failure(r.error()));
    }
  }
  if (auto r = w->close(); !r) return kTool.fail(sea::apps::failure(r.error()));
  if (!f.quiet) {
    std::cerr << "sea-chirp: planned " << planned << " samples ("
              << fmt(static_cast<double>(planned) / p.sample_rate_hz) << " s at " << p.sample_rate_hz
              << " Hz, |u| <= " << fmt(std::abs(p.offset) + *std::max_element(amplitudes.begin(), amplitudes.end()))
              << ")" << (sweeps ? " per sweep, " + std::to_string(amplitudes.size()) + " sweeps," : "")
              << " written to " << f.output << "\n";
  }
  if (!f.plot_path.empty()) {
    if (auto e = plot(f.output, f.plot_path, plan.cfg, true); !e.empty()) {
      kTool.warn(e);
    }
  }
  return kExitOk;
}

// What the recording ended with, for the summary.
struct Recorded {
  double wall_elapsed_s = 0.0;
  sea::chirp_app::RecorderStats stats;  // of all sweeps
  double achieved_rate_hz = 0.0;
  uint64_t planned = 0;                             // samples of all sweeps
  std::vector<sea::chirp_app::SweepRecord> sweeps;  // --amplitudes: each one
};

int summarize(const ChirpFlags& f, const Plan& plan, sea::link::Session& session, const sea::device::InfoMsg& info,
              const Recorded& rec);

// Link, device, log, CHIRP_START and the telemetry loop until the chirp ends (chirp_session.hpp; common/activity.hpp:
// the last sample, Ctrl-C or the view's stop button, a fault, a device that stopped early or went silent, a lost
// link, a log write that failed); with --view, on the page too.
int record(ChirpFlags& f, const Plan& planned_plan, const sea::apps::view::ViewFlags& view_flags) {
  using sea::apps::EndKind;
  Plan plan = planned_plan;  // --amplitude auto chooses its amplitude on the device
  const auto& cfg = plan.cfg;
  auto& p = plan.cfg.chirp;
  const uint64_t planned = plan.planned;
  const bool sweeps = !plan.amplitudes.empty();
  if (view_flags.enabled && (sweeps || plan.amplitude_auto)) {
    return kTool.fail("--view shows one chirp: it cannot be combined with --amplitudes or --amplitude auto",
                      kExitUsage);
  }
  std::unique_ptr<sea::apps::view::LiveView> view;
  if (view_flags.enabled) {
    auto v = sea::chirp_app::start_chirp_view(kTool, view_flags, cfg);
    if (!v) return kTool.fail(v.error());
    view = std::move(*v);
  }
  sea::apps::view::StatusThrottle view_status;
  // The bring-up (link/bringup.hpp: open, HELLO, limits, the latched-fault policy), then the chirp against the
  // device's limits.
  auto setup = sea::apps::device_setup(f.device, cfg.baud);
  if (!setup) return kTool.fail(setup.error());
  if (!setup->note.empty() && !f.quiet) kTool.note(setup->note);
  sea::apps::install_stop_handlers(on_sigint);
  auto dev = sea::apps::open_device(kTool, f.device.port, *setup, !f.quiet, "; " + f.output + " was not touched");
  if (!dev) return kTool.fail(dev.error());
  sea::link::Session& session = *dev->session;
  const sea::device::InfoMsg& info = dev->prepared.info;
  sea::device::ChirpParams limits_check = p;
  if (plan.amplitude_auto) limits_check.amplitude = 0.0f;  // the probe keeps below u_max; the rate is checked now
  for (float a : plan.amplitudes) limits_check.amplitude = std::max(limits_check.amplitude, a);
  if (auto c = sea::chirp_app::check_chirp_limits(info, limits_check); !c) return kTool.fail(c.error());

  sea::chirp_app::ChirpHooks hooks;
  hooks.stop_requested = [&view]() -> const char* {
    if (g_interrupted.load()) return "Ctrl-C";
    if (view && view->stop_requested()) return "stopped from the view";
    return nullptr;
  };
  if (plan.amplitude_auto) {
    sea::chirp_app::AutoOptions ao;
    ao.target_share = f.auto_target;
    ao.snr_goal = f.auto_snr;
    ao.start = f.auto_start.value_or(0.0);
    ao.burst_s = f.auto_burst_s;
    ao.pause_s = f.pause_s;
    auto choice = sea::chirp_app::choose_amplitude(session, info, cfg, ao, hooks);
    if (!choice) {
      const Failure e{choice.error().message + "; " + f.output + " was not touched", choice.error().code};
      if (e.code == sea::apps::kExitInterrupted) {
        std::cerr << "sea-chirp: " << e.message << "\n";
        return e.code;
      }
      return kTool.fail(e);
    }
    p.amplitude = choice->amplitude;
    plan.amplitude_auto = false;  // chosen: from here on the chirp of a fixed amplitude
    plan.amplitude_auto_note = choice->line(info, ao);
    if (!f.quiet) std::cerr << "sea-chirp: " << plan.amplitude_auto_note << "\n";
  }

  sea::apps::DeviceLog log(f.output, f.force);
  if (auto r = sea::chirp_app::open_log(log, std::string("sea-chirp ") + sea::kVersion, f, plan, session, info); !r) {
    (void)log.close("not started: the log cannot be written");
    return kTool.fail(sea::apps::failure(r.error(), "", " (nothing was sent)"));
  }

  const uint64_t planned_all = planned * std::max<std::size_t>(1, plan.amplitudes.size());
  Progress progress(!f.quiet && ::isatty(STDERR_FILENO), planned, p.sample_rate_hz);
  hooks.on_sample = [&view](const sea::device::TelemetryChirpMsg& m) {
    if (view) view->publish(sea::chirp_app::view_sample(m));
  };
  hooks.after_poll = [&](const sea::chirp_app::RecorderStats& s, uint32_t seq) {
    progress.update(s, seq);
    if (view && view_status.due()) {
      (void)view->set_status(sea::chirp_app::chirp_status(seq, planned, session.stats()));
    }
  };
  hooks.on_end = [&](const sea::apps::ActivityEnd& end, uint32_t last_seq) {
    progress.finish();
    if (view) {
      view->finish(sea::chirp_app::chirp_status(last_seq, planned, session.stats(),
                                                end.completed() ? "the chirp is complete" : sea::apps::end_text(end),
                                                end.kind == EndKind::kFault ? end.reason : ""));
    }
  };
  Recorded rec_summary;
  sea::chirp_app::ChirpRecording rec;
  if (sweeps) {
    auto r = sea::chirp_app::record_sweeps(session, log, plan, f.pause_s, hooks);
    progress.finish();
    if (!r) return kTool.fail(r.error());
    rec = r->all;
    rec_summary.stats = sea::chirp_app::combined(r->sweeps);
    rec_summary.achieved_rate_hz = r->sweeps.empty() ? 0.0 : r->sweeps.front().achieved_rate_hz;
    rec_summary.sweeps = r->sweeps;
  } else {
    sea::chirp_app::ChirpRecorder recorder(&log, p);
    auto r = sea::chirp_app::record_chirp(session, log, recorder, plan, hooks);
    progress.finish();
    if (!r) return kTool.fail(r.error());
    rec = *r;
    rec_summary.stats = recorder.stats();
    rec_summary.achieved_rate_hz = recorder.achieved_rate_hz();
  }
  if (!rec.end.completed()) {
    const Failure failure = sea::chirp_app::chirp_failure(rec, f.output);
    if (rec.end.kind == EndKind::kInterrupted) {
      std::cerr << "sea-chirp: " << failure.message << "\n";
      return failure.code;
    }
    return kTool.fail(failure);
  }
  rec_summary.wall_elapsed_s = rec.wall_elapsed_s;
  rec_summary.planned = planned_all;
  return summarize(f, plan, session, info, rec_summary);
}

// ---- report ---------------------------------------------------------------------------------------------

// The summary of a completed chirp on stderr, the warnings (samples lost on the link, saturation; exit codes
// with --strict) and the plot.
int summarize(const ChirpFlags& f, const Plan& plan, sea::link::Session& session, const sea::device::InfoMsg& info,
              const Recorded& rec) {
  const auto& cfg = plan.cfg;
  const auto& p = cfg.chirp;
  const uint64_t planned = rec.planned;
  const double wall_elapsed = rec.wall_elapsed_s;
  int exit_code = kExitOk;
  const auto& s = rec.stats;
  // The chirp completed: every planned row not in the log was lost on the link.
  const uint64_t missing =
      sea::apps::missing_rows(s.samples, sea::apps::planned_rows(planned, p.decimate), session.stats().missing_samples);
  std::ostringstream out;
  out << "sea-chirp: logged " << s.samples << " samples to " << f.output << " in " << fmt(wall_elapsed, 3) << " s ("
      << missing << " missing";
  if (p.decimate > 1) out << ", every " << p.decimate << "th of " << planned;
  out << "), achieved rate " << fmt(rec.achieved_rate_hz, 6) << " Hz\n";
  for (std::size_t k = 0; k < rec.sweeps.size(); ++k) {
    const auto& w = rec.sweeps[k].stats;
    out << "sea-chirp: sweep " << k << " (amplitude " << fmt(rec.sweeps[k].amplitude) << "): " << w.samples
        << " samples, u in [" << fmt(w.u_min) << ", " << fmt(w.u_max) << "], y in [" << fmt(w.y_min) << ", "
        << fmt(w.y_max) << "], " << w.saturated << " saturated\n";
  }
  out << "sea-chirp: u in [" << fmt(s.u_min) << ", " << fmt(s.u_max) << "], y in [" << fmt(s.y_min) << ", "
      << fmt(s.y_max) << "], " << s.saturated << " samples in saturation\n";
  out << "sea-chirp: largest deviation of u from the planned chirp: " << fmt(s.max_u_deviation, 3);
  if (s.max_u_deviation > 0) out << " (at t = " << fmt(s.max_u_deviation_t_s, 6) << " s)";
  out << "; device clock vs sample index: " << fmt(s.max_t_error_s * 1e6, 3) << " us at most\n";
  if (!f.quiet) {
    // The device's own link and timing counters (STATS).
    if (auto st = session.read_stats()) out << "sea-chirp: " << sea::link::describe_stats(*st) << "\n";
    std::cerr << out.str();
  }
  if (missing > 0) {
    const uint64_t needed = decimation_for_baud(p.sample_rate_hz, cfg.baud);
    std::cerr << "sea-chirp: warning: " << missing << " samples missing (sequence gaps): the link is too "
              << "slow or noisy for this rate";
    if (f.device.port != "sim" && needed > p.decimate) {
      std::cerr << "; at " << cfg.baud << " baud, " << p.sample_rate_hz << " Hz needs --decimate " << needed
                << " or more (or a higher --baud)";
    } else {
      std::cerr << "; try a higher --decimate, a lower --rate-hz, or a shorter cable / another USB port";
    }
    std::cerr << "\n";
    if (f.strict) exit_code = kExitLink;
  }
  if (s.saturated > 0) {
    std::cerr << "sea-chirp: warning: " << s.saturated << " samples saturated at |u| = " << fmt(info.u_max)
              << ": the log is not linear there; lower --amplitude or --offset so "
                 "|offset| + amplitude < u_max\n";
    if (f.strict && exit_code == kExitOk) exit_code = kExitBadInput;
  }
  if (!f.plot_path.empty()) {
    const double span = rec.sweeps.empty() ? 0.0 : static_cast<double>(plan.planned) / p.sample_rate_hz + f.pause_s;
    if (auto e = plot(f.output, f.plot_path, cfg, false, span); !e.empty()) {
      kTool.warn(e);
    } else if (!f.quiet) {
      std::cerr << "sea-chirp: plot written to " << f.plot_path << "\n";
    }
  }
  return exit_code;
}

}  // namespace

int main(int argc, char** argv) {
  ChirpFlags flags;
  sea::apps::view::ViewFlags view_flags;
  auto add_flags = [&](CLI::App& app) {
    sea::chirp_app::add_chirp_flags(app, flags);
    sea::apps::view::add_view_flags(app, view_flags);
  };
  const char* what =
      "Excite the actuator with a linear chirp (generated by the device on its own clock) and log "
      "seq,t,u,y to a CSV.";
  return kTool.run(argc, argv, what, add_flags, [&] {
    if (flags.list_ports) return list_serial_ports();
    auto plan = sea::chirp_app::plan_from(flags);
    if (!plan) return kTool.fail(plan.error());
    if (flags.dry_run) return write_dry_run(flags, *plan);
    if (flags.device.port.empty())
      return kTool.fail("no port: give --port PATH (or --port sim, or --list-ports)", kExitUsage);
    return record(flags, *plan, view_flags);
  });
}
