#include "chirp_session.hpp"

#include <algorithm>
#include <charconv>
#include <chrono>
#include <cmath>
#include <iostream>

#include "common/failure.hpp"
#include "common/flag_groups.hpp"
#include "common/link_summary.hpp"
#include "sea/base/format.hpp"

namespace sea::chirp_app {
namespace {

using apps::ActivityEnd;
using apps::EndKind;
using apps::Failure;

double wall_s() { return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count(); }

// Shortest text that reads back as the same float (the device's parameters are float32).
std::string fmt_f(float v) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

}  // namespace

std::string amplitude_list(const std::vector<float>& amplitudes) {
  std::string s;
  for (std::size_t i = 0; i < amplitudes.size(); ++i) s += (i ? "," : "") + fmt_f(amplitudes[i]);
  return s;
}

void write_chirp_meta(const std::function<void(const std::string&, const std::string&)>& meta,
                      const io::ChirpConfig& cfg, const std::vector<float>& amplitudes) {
  const auto& p = cfg.chirp;
  meta("chirp_f0_hz", fmt_f(p.f0_hz));
  meta("chirp_f1_hz", fmt_f(p.f1_hz));
  meta("chirp_duration_s", fmt_f(p.duration_s));
  meta("chirp_amplitude", amplitudes.empty() ? fmt_f(p.amplitude) : amplitude_list(amplitudes));
  meta("chirp_offset", fmt_f(p.offset));
  meta("chirp_fade_s", fmt_f(p.fade_s));
  meta("chirp_settle_s", fmt_f(p.settle_s));
  meta("chirp_repeat", std::to_string(p.repeat));
  meta("sample_rate_hz", std::to_string(p.sample_rate_hz));
  meta("decimate", std::to_string(p.decimate));
  meta("u_name", cfg.u_name);
  meta("u_unit", cfg.u_unit);
  meta("y_name", cfg.y_name);
  meta("y_unit", cfg.y_unit);
}

std::expected<void, Failure> check_chirp_limits(const device::InfoMsg& info, const device::ChirpParams& p) {
  if (p.sample_rate_hz > info.max_sample_rate_hz) {
    return std::unexpected(Failure{"rate_hz " + std::to_string(p.sample_rate_hz) + " is above the device's maximum " +
                                       std::to_string(info.max_sample_rate_hz) + " Hz (nothing was sent)",
                                   apps::kExitBadInput});
  }
  if (std::abs(p.offset) + p.amplitude > info.u_max) {
    std::cerr << "sea-chirp: warning: |offset| + amplitude = " << fmt(std::abs(p.offset) + p.amplitude)
              << " exceeds the device's u_max " << fmt(info.u_max) << ": the peaks will saturate (lower --amplitude)\n";
  }
  return {};
}

std::expected<device::InfoMsg, Failure> prepare_device(link::Session& session, const ChirpFlags& f,
                                                       const device::ChirpParams& p,
                                                       const link::BringupPolicy& policy) {
  static const apps::Tool tool("sea-chirp");
  auto prepared = apps::prepare_device(tool, session, policy, !f.quiet, "; " + f.output + " was not touched");
  if (!prepared) return std::unexpected(prepared.error());
  if (auto c = check_chirp_limits(prepared->info, p); !c) return std::unexpected(c.error());
  return prepared->info;
}

io::Result<void> open_log(apps::DeviceLog& log, const std::string& tool, const ChirpFlags& f, const Plan& plan,
                          const link::Session& session, const device::InfoMsg& info) {
  log.meta("tool", tool);
  log.meta("start_time_utc", apps::utc_timestamp());
  log.meta("port", session.port());
  log.meta("device", link::device_name(info));
  log.meta("firmware", link::firmware_version(info));
  log.meta("protocol_version", std::to_string(info.protocol_version));
  log.meta("schema_hash", strf("0x%08x", info.schema_hash));
  log.meta("device_u_max", fmt_f(info.u_max));
  log.meta("device_y_max", fmt_f(info.y_max));
  if (f.device.port == "sim") {
    log.meta("sim_config", apps::sim_config_label(f.device));
    log.meta("sim_seed", std::to_string(f.device.sim_seed));
  }
  write_chirp_meta([&log](const std::string& k, const std::string& v) { log.meta(k, v); }, plan.cfg, plan.amplitudes);
  if (!plan.decimate_auto.empty()) log.meta("decimate_auto", plan.decimate_auto);
  if (!plan.amplitude_auto_note.empty()) log.meta("amplitude_auto", plan.amplitude_auto_note);
  std::vector<io::CsvColumn> columns = {{"seq", io::CsvColumn::kInteger},
                                        {"t", io::CsvColumn::kFloat64},
                                        {"u", io::CsvColumn::kFloat32},
                                        {"y", io::CsvColumn::kFloat32}};
  if (plan.amplitudes.empty()) {
    log.meta("columns",
             "seq: sample index; t: device time (s); u: applied input after "
             "saturation; y: measured output");
  } else {
    // One device chirp per amplitude: the device's seq and t restart at 0 in each (its own clock from the
    // activity's start); the sweep column tells the sweeps apart and the device rested pause_s between them.
    log.meta("sweeps", std::to_string(plan.amplitudes.size()));
    log.meta("sweep_pause_s", strf("%g", f.pause_s));
    log.meta("columns",
             "seq: sample index; t: device time (s); u: applied input after "
             "saturation; y: measured output; sweep: index of the amplitude in chirp_amplitude (0-based); seq and "
             "t restart at 0 in each sweep (one device chirp each, the device idle sweep_pause_s between them)");
    columns.push_back({"sweep", io::CsvColumn::kInteger});
  }
  return log.open(std::move(columns));
}

std::expected<ChirpActivity, Failure> run_chirp(link::Session& session, apps::DeviceLog* log, ChirpRecorder& recorder,
                                                const device::ChirpParams& p, const ChirpHooks& hooks) {
  const uint64_t planned = device::chirp_sample_count(p);
  apps::ActivityMonitor::Options mo;
  mo.planned_samples = planned;
  mo.tail_tolerance_samples = sea::apps::ActivityMonitor::tail_tolerance(p.decimate);
  apps::ActivityMonitor monitor(session, mo);
  session.on_chirp([&](const device::TelemetryChirpMsg& m) {
    if (log != nullptr && log->write_error()) return;
    (void)recorder.add(m);
    monitor.sample(m.seq, (m.flags & device::kFlagLast) != 0);
    if (hooks.on_sample) hooks.on_sample(m);
  });
  // The callback refers to this frame: it goes whatever way the frame is left.
  struct Uninstall {
    link::Session& session;
    ~Uninstall() { session.on_chirp(nullptr); }
  } uninstall{session};

  session.begin_activity(p.decimate);
  if (auto r = session.command(device::ChirpStartCmd{.chirp = p}); !r) {
    const bool refused = r.error().code == link::ErrorCode::kNack;
    session.end_activity();
    return std::unexpected(apps::failure(r.error(), "", refused ? " (nothing moved)" : ""));
  }
  monitor.started();
  const double start_wall = wall_s();
  ActivityEnd end;
  for (;;) {
    if (const char* why = hooks.stop_requested ? hooks.stop_requested() : nullptr) {
      end = {EndKind::kInterrupted, why, device::Fault::kNone};
      break;
    }
    auto r = session.poll(0.05);
    if (log != nullptr && log->write_error()) {
      end = {EndKind::kLogFailed, log->write_error()->message, device::Fault::kNone};
      break;
    }
    if (!r) {
      end = apps::end_from_poll_error(r.error(), session);
      break;
    }
    if (auto e = monitor.check()) {
      end = *e;
      break;
    }
    if (hooks.after_poll) hooks.after_poll(recorder.stats(), monitor.last_seq());
  }
  session.end_activity();
  if (!end.completed() && end.kind != EndKind::kFault) {
    // Whatever ended it, the actuator is sent to zero while the link still works (a device already idle ACKs).
    auto stopped = session.stop();
    if (end.kind == EndKind::kInterrupted) {
      const std::string who = end.reason;  // "Ctrl-C" or "stopped from the view"
      end.reason =
          stopped ? who + ": device stopped" : who + ", and STOP was not acknowledged: " + stopped.error().message;
    }
  }
  if (hooks.on_end) hooks.on_end(end, monitor.last_seq());
  ChirpActivity out;
  out.end = end;
  out.wall_elapsed_s = wall_s() - start_wall;
  out.last_seq = monitor.last_seq();
  return out;
}

std::optional<ActivityEnd> rest(link::Session& session, double pause_s, const ChirpHooks& hooks) {
  link::Transport& transport = session.transport();
  const double until = transport.now_s() + pause_s;
  for (double now = transport.now_s(); now < until; now = transport.now_s()) {
    if (const char* why = hooks.stop_requested ? hooks.stop_requested() : nullptr) {
      return ActivityEnd{EndKind::kInterrupted, std::string(why) + ": the device idle between activities",
                         device::Fault::kNone};
    }
    if (auto r = session.poll(std::min(0.05, until - now)); !r) return apps::end_from_poll_error(r.error(), session);
  }
  return std::nullopt;
}

std::expected<ChirpRecording, Failure> record_chirp(link::Session& session, apps::DeviceLog& log,
                                                    ChirpRecorder& recorder, const Plan& plan,
                                                    const ChirpHooks& hooks) {
  if (plan.amplitude_auto || !plan.amplitudes.empty()) {
    (void)log.close("not started: --amplitude auto and --amplitudes are sea-chirp's");
    return std::unexpected(
        Failure{"--amplitude auto and --amplitudes need sea-chirp (this recording runs one chirp)", apps::kExitUsage});
  }
  const auto& p = plan.cfg.chirp;
  auto act = run_chirp(session, &log, recorder, p, hooks);
  if (!act) {
    (void)log.close("not started: " + act.error().message);
    return std::unexpected(act.error());
  }
  ActivityEnd end = act->end;
  ChirpRecording rec;
  rec.wall_elapsed_s = act->wall_elapsed_s;
  rec.rows = recorder.stats().samples;
  const uint64_t planned_rows = apps::planned_rows(plan.planned, p.decimate);
  rec.closing = {apps::samples_line(rec.rows, planned_rows, session.stats().missing_samples),
                 apps::link_summary(session.stats())};
  if (auto c = log.close(apps::end_text(end), rec.closing); !c && end.kind != EndKind::kLogFailed) {
    end = {EndKind::kLogFailed, c.error().message, device::Fault::kNone};
  }
  rec.end = end;
  return rec;
}

Failure chirp_failure(const ChirpRecording& rec, const std::string& output) {
  const ActivityEnd& end = rec.end;
  const std::string where = end.kind == EndKind::kLogFailed
                                ? " (" + std::to_string(rec.rows) + " samples recorded; the device was stopped)"
                                : " (" + rec.closing.front() + "; log kept in " + output + ")";
  if (end.kind == EndKind::kInterrupted) return Failure{"interrupted: " + end.reason + where, apps::exit_code(end)};
  const char* what = end.kind == EndKind::kStoppedEarly ? "the chirp did not complete: "
                     : end.kind == EndKind::kSilent     ? "the device went silent: "
                     : end.kind == EndKind::kLogFailed  ? "cannot write the log: "
                     : end.kind == EndKind::kFault      ? "the device stopped on a fault: "
                                                        : "";
  return Failure{what + end.reason + where, apps::exit_code(end)};
}

}  // namespace sea::chirp_app
