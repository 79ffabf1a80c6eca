#include "run_loop.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>

namespace sea::run {
namespace {

double wall_s() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

void draw_status(const RunSample& s, uint64_t missing, double duration_s) {
  char line[200];
  if (duration_s > 0.0) {
    std::snprintf(line, sizeof line,
                  "\r t %7.3f / %.1f s  r %9.4f  y %9.4f  u %9.3f  d_e %9.3f  dropped %llu   ", s.t_s,
                  duration_s, static_cast<double>(s.r), static_cast<double>(s.y), static_cast<double>(s.u),
                  static_cast<double>(s.d_e), static_cast<unsigned long long>(missing));
  } else {
    std::snprintf(line, sizeof line,
                  "\r t %7.3f s  r %9.4f  y %9.4f  u %9.3f  d_e %9.3f  dropped %llu  (Ctrl-C stops)   ",
                  s.t_s, static_cast<double>(s.r), static_cast<double>(s.y), static_cast<double>(s.u),
                  static_cast<double>(s.d_e), static_cast<unsigned long long>(missing));
  }
  std::fputs(line, stderr);
  std::fflush(stderr);
}

}  // namespace

std::vector<io::CsvColumn> run_log_columns() {
  using K = io::CsvColumn;
  return {{"seq", K::kInteger}, {"t", K::kFloat64}, {"r", K::kFloat32},   {"y", K::kFloat32},
          {"u", K::kFloat32},   {"u0", K::kFloat32}, {"u_d", K::kFloat32}, {"d_e", K::kFloat32},
          {"s2", K::kFloat32},  {"flags", K::kInteger}};
}

RunOutcome watch_run(link::Session& session, io::CsvWriter& log, const RunLoopOptions& options) {
  RunOutcome out;
  if (options.duration_s > 0.0 && options.sample_rate_hz > 0) {
    out.samples.reserve(static_cast<size_t>(options.duration_s * options.sample_rate_hz) + 1);
  }
  bool done = false;
  bool log_failed = false;
  uint64_t wraps = 0;
  uint32_t last_t_us = 0;
  double last_frame_link_s = session.transport().now_s();
  double last_draw_wall_s = 0.0;

  session.on_run([&](const device::TelemetryRunMsg& m) {
    if (!out.samples.empty() && m.t_us < last_t_us) ++wraps;  // the 32-bit us clock wraps after 71.6 min
    last_t_us = m.t_us;
    RunSample s;
    s.seq = m.seq;
    s.t_s = (static_cast<double>(wraps) * 4294967296.0 + static_cast<double>(m.t_us)) * 1e-6;
    s.r = m.r;
    s.y = m.y;
    s.u = m.u;
    s.u0 = m.u0;
    s.u_d = m.u_d;
    s.d_e = m.d_e;
    s.s2 = m.s2;
    s.flags = m.flags;
    if (m.param_hash != options.param_hash) ++out.wrong_hash_frames;
    out.samples.push_back(s);
    last_frame_link_s = session.transport().now_s();
    if (!log_failed) {
      auto w = log.row({static_cast<double>(s.seq), s.t_s, static_cast<double>(s.r), static_cast<double>(s.y),
                        static_cast<double>(s.u), static_cast<double>(s.u0), static_cast<double>(s.u_d),
                        static_cast<double>(s.d_e), static_cast<double>(s.s2), static_cast<double>(s.flags)});
      if (!w) log_failed = true;
    }
    if ((m.flags & device::kFlagLast) != 0) done = true;
  });
  session.on_fault([&](const device::FaultMsg& f) { out.fault = f.code; });

  while (!done) {
    if (options.interrupted != nullptr && *options.interrupted != 0) {
      out.end = RunEnd::kInterrupted;
      out.message = "interrupted";
      break;
    }
    auto p = session.poll(0.05);
    if (!p) {
      if (p.error().code == link::ErrorCode::kFault) {
        out.end = RunEnd::kFault;
        out.message = p.error().message;
      } else {
        out.end = RunEnd::kLinkLost;
        out.message = p.error().message;
      }
      break;
    }
    if (out.fault != device::Fault::kNone) continue;  // poll() reports it on the next call
    if (session.transport().now_s() - last_frame_link_s > options.silence_limit_s) {
      out.end = RunEnd::kLinkLost;
      out.message = "no telemetry from " + session.port() + " for " +
                    std::to_string(options.silence_limit_s).substr(0, 4) + " s while running";
      break;
    }
    if (options.status_line && !out.samples.empty() && wall_s() - last_draw_wall_s > 0.1) {
      last_draw_wall_s = wall_s();
      draw_status(out.samples.back(), session.stats().missing_samples, options.duration_s);
    }
  }
  if (options.status_line && !out.samples.empty()) {
    draw_status(out.samples.back(), session.stats().missing_samples, options.duration_s);
    std::fputs("\n", stderr);
  }
  if (done) session.end_activity();
  out.missing_samples = session.stats().missing_samples;
  // STOP whatever happened (a completed run is idle already; STOP is harmless and confirms u = 0).
  if (out.end != RunEnd::kLinkLost) {
    out.stop_acked = session.stop().has_value();
  } else {
    session.end_activity();
    out.stop_acked = session.stop().has_value();  // worth a try: the link may be only slow
  }
  session.on_run(nullptr);
  session.on_fault(nullptr);
  if (log_failed && out.end == RunEnd::kCompleted) {
    out.end = RunEnd::kLinkLost;
    out.message = "could not write to " + log.path();
  }
  return out;
}

}  // namespace sea::run
