#include "chirp_view.hpp"

#include <algorithm>
#include <cstdio>

#include "common/link_summary.hpp"
#include "sea/device/chirp.hpp"

namespace sea::chirp_app {
namespace {

// The planned u goes once, in the page's first message: at most this many points of it.
constexpr uint64_t kMaxPlannedPoints = 6000;

std::string num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

// The panel's title as a JSON string (the config's names may hold any character).
std::string label(const std::string& name, const std::string& unit) {
  std::string out;
  apps::view::append_json_string(out, unit.empty() ? name : name + " [" + unit + "]");
  return out;
}

}  // namespace

std::expected<std::unique_ptr<apps::view::LiveView>, apps::Failure> start_chirp_view(const apps::Tool& tool,
                                                                                     const apps::view::ViewFlags& flags,
                                                                                     const io::ChirpConfig& cfg) {
  const auto& p = cfg.chirp;
  const double fs = static_cast<double>(std::max<uint32_t>(1, p.sample_rate_hz));
  const uint64_t planned = device::chirp_sample_count(p);
  const uint64_t step = std::max<uint64_t>(1, planned / kMaxPlannedPoints);
  std::string t_json, u_json;
  for (uint64_t k = 0; k < planned; k += step) {
    if (!t_json.empty()) {
      t_json += ',';
      u_json += ',';
    }
    const double t = static_cast<double>(k) / fs;
    t_json += num(t);
    u_json += num(static_cast<double>(device::chirp_value(p, t)));
  }
  std::string meta = "{\"title\":\"sea-chirp\",\"duration_s\":" + num(static_cast<double>(planned) / fs);
  meta += ",\"panels\":[{\"title\":" + label(cfg.u_name, cfg.u_unit) +
          ",\"channels\":[\"u\"],\"predictions\":[{\"label\":\"u planned\",\"t\":[" + t_json + "],\"y\":[" + u_json +
          "]}]},";
  meta += "{\"title\":" + label(cfg.y_name, cfg.y_unit) + ",\"channels\":[\"y\"]}],\"notes\":[\"chirp " + num(p.f0_hz) +
          " to " + num(p.f1_hz) + " Hz, amplitude " + num(p.amplitude) + ", " + num(p.sample_rate_hz) + " Hz\"]}";
  apps::view::ViewOptions o;
  o.tool = "sea-chirp";
  o.channels = {"u", "y"};
  o.meta_json = std::move(meta);
  return apps::view::start_view(tool, flags, std::move(o));
}

apps::view::ViewSample view_sample(const device::TelemetryChirpMsg& m) {
  apps::view::ViewSample v;
  v.seq = m.seq;
  v.t_s = static_cast<double>(m.t_us) * 1e-6;
  v.v[0] = m.u;
  v.v[1] = m.y;
  v.flags = m.flags;
  return v;
}

apps::view::ViewStatus chirp_status(uint64_t last_seq, uint64_t planned, const link::LinkStats& stats,
                                    const std::string& end, const std::string& fault) {
  apps::view::ViewStatus st;
  st.state = !fault.empty() ? "fault" : end.empty() ? "exciting" : "ended";
  st.progress = planned > 0 ? std::min(1.0, static_cast<double>(last_seq + 1) / static_cast<double>(planned)) : -1.0;
  st.link = apps::link_summary(stats) + "; " + std::to_string(stats.telemetry_frames) + " telemetry frames";
  st.fault = fault;
  st.end = end;
  return st;
}

}  // namespace sea::chirp_app
