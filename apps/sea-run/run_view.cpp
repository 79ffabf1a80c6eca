#include "run_view.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "common/link_summary.hpp"
#include "run_summary.hpp"

namespace sea::run {
namespace {

// The nominal response is sent once, in the page's first message: at most this many points of it.
constexpr size_t kMaxPredictionPoints = 4000;
constexpr double kMaxPredictionS = 60.0;

std::string num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", std::isfinite(v) ? v : 0.0);
  return buf;
}

}  // namespace

std::expected<std::unique_ptr<apps::view::LiveView>, apps::Failure> start_run_view(
    const apps::Tool& tool, const apps::view::ViewFlags& flags, const LoadedController& ctrl,
    const device::ReferenceParams& reference, const device::ReferenceTable& table, double duration_s) {
  const auto& p = ctrl.params;
  const double fs = static_cast<double>(std::max<uint32_t>(1, p.sample_rate_hz));
  const double span_s = duration_s > 0.0 ? std::min(duration_s, kMaxPredictionS) : 10.0;
  std::vector<RunSample> ref(static_cast<size_t>(span_s * fs) + 1);
  for (size_t k = 0; k < ref.size(); ++k) {
    ref[k].t_s = static_cast<double>(k) / fs;
    ref[k].r = device::reference_value(reference, table, p.sample_rate_hz, ref[k].t_s);
  }
  std::vector<double> r(ref.size());
  for (size_t k = 0; k < ref.size(); ++k) r[k] = static_cast<double>(ref[k].r);
  bool x1_units = true;
  const std::vector<double> nominal = design::nominal_response(p, r, 0.0, &x1_units);
  const size_t step = std::max<size_t>(1, ref.size() / kMaxPredictionPoints);
  std::string t_json, y_json;
  for (size_t k = 0; k < ref.size(); k += step) {
    if (!t_json.empty()) {
      t_json += ',';
      y_json += ',';
    }
    t_json += num(ref[k].t_s);
    y_json += num(x1_units ? nominal[k] * static_cast<double>(p.c[0]) : nominal[k]);
  }
  std::string meta = "{\"title\":\"sea-run\",\"duration_s\":" + num(duration_s) + ",\"panels\":[";
  meta += "{\"title\":\"y and r\",\"channels\":[\"r\",\"y\"],\"predictions\":[{\"label\":\"y nominal (designed)\",";
  meta += "\"t\":[" + t_json + "],\"y\":[" + y_json + "]}]},";
  meta += "{\"title\":\"u and its parts\",\"channels\":[\"u\",\"u0\",\"u_d\",\"d_e\"]},";
  meta += "{\"title\":\"sliding variable s2\",\"channels\":[\"s2\"]}],\"notes\":[";
  if (ctrl.prediction) {
    const auto& m = ctrl.prediction->metrics;
    std::string line = "sea-design's prediction (" + ctrl.prediction->scenario + "): max|e| " + num(m.max_abs_e) +
                       ", rms e " + num(m.rms_e) + ", HF-RMS u " + num(m.hf_rms_u) + ", TV u " + num(m.tv_u_per_s) +
                       " /s";
    apps::view::append_json_string(meta, line);
  } else {
    apps::view::append_json_string(meta, "controller.json carries no prediction");
  }
  meta += "]}";
  apps::view::ViewOptions o;
  o.tool = "sea-run";
  o.channels = {"r", "y", "u", "u0", "u_d", "d_e", "s2"};
  o.meta_json = std::move(meta);
  return apps::view::start_view(tool, flags, std::move(o));
}

apps::view::ViewSample view_sample(const RunSample& s) {
  apps::view::ViewSample v;
  v.seq = s.seq;
  v.t_s = s.t_s;
  v.v = {s.r, s.y, s.u, s.u0, s.u_d, s.d_e, s.s2, 0.0f};
  v.flags = s.flags;
  return v;
}

apps::view::ViewStatus run_status(const RunOutcome& so_far, const link::LinkStats& stats, double duration_s) {
  apps::view::ViewStatus st;
  const bool any = so_far.samples > 0;
  const double t = any ? so_far.last.t_s - so_far.first_t_s : 0.0;
  st.t_s = any ? so_far.last.t_s : 0.0;
  st.state = "running";
  st.progress = duration_s > 0.0 ? std::clamp(t / duration_s, 0.0, 1.0) : -1.0;
  st.link = apps::link_summary(stats) + "; " + std::to_string(stats.telemetry_frames) + " telemetry frames";
  return st;
}

apps::view::ViewStatus final_status(const RunOutcome& outcome, const link::LinkStats& stats,
                                    const std::string& device_stats, double duration_s) {
  using apps::EndKind;
  apps::view::ViewStatus st = run_status(outcome, stats, duration_s);
  st.device_stats = device_stats;
  st.end = apps::end_text(outcome.end);
  switch (outcome.end.kind) {
    case EndKind::kCompleted:
      st.state = "completed";
      st.end = "completed, " + std::to_string(outcome.samples) + " samples";
      st.progress = duration_s > 0.0 ? 1.0 : st.progress;
      break;
    case EndKind::kInterrupted: st.state = "stopped"; break;
    case EndKind::kFault:
      st.state = "fault";
      st.fault = device::to_string(outcome.end.fault);
      st.fault_t_s = st.t_s;
      break;
    case EndKind::kStoppedEarly: st.state = "stopped"; break;
    case EndKind::kSilent:
    case EndKind::kLinkLost: st.state = "link lost"; break;
    case EndKind::kLogFailed: st.state = "stopped"; break;
  }
  return st;
}

}  // namespace sea::run
