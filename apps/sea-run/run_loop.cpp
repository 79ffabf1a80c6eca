#include "run_loop.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>

#include "common/view/live_view.hpp"
#include "run_view.hpp"

namespace sea::run {
namespace {

double wall_s() { return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count(); }

void draw_status(const RunSample& s, uint64_t missing, double duration_s) {
  char line[200];
  if (duration_s > 0.0) {
    std::snprintf(line, sizeof line, "\r t %7.3f / %.1f s  r %9.4f  y %9.4f  u %9.3f  d_e %9.3f  dropped %llu   ",
                  s.t_s, duration_s, static_cast<double>(s.r), static_cast<double>(s.y), static_cast<double>(s.u),
                  static_cast<double>(s.d_e), static_cast<unsigned long long>(missing));
  } else {
    std::snprintf(line, sizeof line,
                  "\r t %7.3f s  r %9.4f  y %9.4f  u %9.3f  d_e %9.3f  dropped %llu  (Ctrl-C stops)   ", s.t_s,
                  static_cast<double>(s.r), static_cast<double>(s.y), static_cast<double>(s.u),
                  static_cast<double>(s.d_e), static_cast<unsigned long long>(missing));
  }
  std::fputs(line, stderr);
  std::fflush(stderr);
}

}  // namespace

std::vector<io::CsvColumn> run_log_columns() {
  using K = io::CsvColumn;
  return {{"seq", K::kInteger}, {"t", K::kFloat64},    {"r", K::kFloat32},   {"y", K::kFloat32},
          {"u", K::kFloat32},   {"u0", K::kFloat32},   {"u_d", K::kFloat32}, {"d_e", K::kFloat32},
          {"s2", K::kFloat32},  {"flags", K::kInteger}};
}

RunWatcher::RunWatcher(link::Session& session, io::CsvWriter& log, const RunLoopOptions& options)
    : session_(session), log_(log), options_(options) {
  if (options_.duration_s > 0.0 && options_.sample_rate_hz > 0) {
    out_.samples.reserve(static_cast<size_t>(options_.duration_s * options_.sample_rate_hz) + 1);
  }
  last_frame_link_s_ = session_.transport().now_s();
  session_.on_run([this](const device::TelemetryRunMsg& m) { on_frame(m); });
  session_.on_fault([this](const device::FaultMsg& f) { out_.fault = f.code; });
}

RunWatcher::~RunWatcher() {
  session_.on_run(nullptr);
  session_.on_fault(nullptr);
}

void RunWatcher::on_frame(const device::TelemetryRunMsg& m) {
  if (!out_.samples.empty() && m.t_us < last_t_us_) ++wraps_;  // the 32-bit us clock wraps after 71.6 min
  last_t_us_ = m.t_us;
  RunSample s;
  s.seq = m.seq;
  s.t_s = (static_cast<double>(wraps_) * 4294967296.0 + static_cast<double>(m.t_us)) * 1e-6;
  s.r = m.r;
  s.y = m.y;
  s.u = m.u;
  s.u0 = m.u0;
  s.u_d = m.u_d;
  s.d_e = m.d_e;
  s.s2 = m.s2;
  s.flags = m.flags;
  if (m.param_hash != options_.param_hash) ++out_.wrong_hash_frames;
  out_.samples.push_back(s);
  if (options_.view != nullptr) options_.view->publish(view_sample(s));
  last_frame_link_s_ = session_.transport().now_s();
  if (!log_failed_) {
    auto w = log_.row({static_cast<double>(s.seq), s.t_s, static_cast<double>(s.r), static_cast<double>(s.y),
                       static_cast<double>(s.u), static_cast<double>(s.u0), static_cast<double>(s.u_d),
                       static_cast<double>(s.d_e), static_cast<double>(s.s2), static_cast<double>(s.flags)});
    if (!w) log_failed_ = true;
  }
  if ((m.flags & device::kFlagLast) != 0) done_ = true;
}

RunOutcome RunWatcher::watch() {
  double last_draw_wall_s = 0.0;
  apps::view::StatusThrottle view_status;
  last_frame_link_s_ = session_.transport().now_s();
  while (!done_) {
    if (options_.interrupted != nullptr && *options_.interrupted != 0) {
      out_.end = RunEnd::kInterrupted;
      out_.message = "interrupted";
      break;
    }
    if (options_.view != nullptr && options_.view->stop_requested()) {
      out_.end = RunEnd::kInterrupted;
      out_.message = "stopped from the view";
      break;
    }
    if (options_.view != nullptr && view_status.due()) {
      (void)options_.view->set_status(run_status(out_, session_.stats(), options_.duration_s));
    }
    auto p = session_.poll(0.05);
    if (!p) {
      out_.end = p.error().code == link::ErrorCode::kFault ? RunEnd::kFault : RunEnd::kLinkLost;
      out_.message = p.error().message;
      break;
    }
    if (out_.fault != device::Fault::kNone) continue;  // poll() reports it on the next call
    if (session_.transport().now_s() - last_frame_link_s_ > options_.silence_limit_s) {
      out_.end = RunEnd::kLinkLost;
      out_.message = "no telemetry from " + session_.port() + " for " +
                     std::to_string(options_.silence_limit_s).substr(0, 4) + " s while running";
      break;
    }
    if (options_.status_line && !out_.samples.empty() && wall_s() - last_draw_wall_s > 0.1) {
      last_draw_wall_s = wall_s();
      draw_status(out_.samples.back(), session_.stats().missing_samples, options_.duration_s);
    }
  }
  if (options_.status_line && !out_.samples.empty()) {
    draw_status(out_.samples.back(), session_.stats().missing_samples, options_.duration_s);
    std::fputs("\n", stderr);
  }
  out_.missing_samples = session_.stats().missing_samples;
  // STOP whatever happened (a completed run is idle already; STOP is harmless and confirms u = 0). After a
  // lost link it is still worth a try: the link may only have been slow.
  session_.end_activity();
  out_.stop_acked = session_.stop().has_value();
  if (log_failed_ && out_.end == RunEnd::kCompleted) {
    out_.end = RunEnd::kLinkLost;
    out_.message = "could not write to " + log_.path();
  }
  return out_;
}

}  // namespace sea::run
