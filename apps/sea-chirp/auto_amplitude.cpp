#include "auto_amplitude.hpp"

#include <algorithm>
#include <cmath>

#include "sea/base/format.hpp"

namespace sea::chirp_app {
namespace {

using apps::ActivityEnd;
using apps::Failure;

std::string g(double v) { return strf("%.3g", v); }

// One activity of a burst; each telemetry sample to `sample`.
std::expected<void, Failure> run_burst(link::Session& session, const device::ChirpParams& p, const char* what,
                                       float amplitude, const ChirpHooks& hooks,
                                       const std::function<void(const device::TelemetryChirpMsg&)>& sample) {
  ChirpRecorder stats(nullptr, p);
  ChirpHooks h;
  h.stop_requested = hooks.stop_requested;
  h.on_sample = sample;
  auto act = run_chirp(session, nullptr, stats, p, h);
  const std::string where =
      std::string(" during the amplitude probe (") + what + " at amplitude " + g(static_cast<double>(amplitude)) + ")";
  if (!act) return std::unexpected(Failure{act.error().message + where, act.error().code});
  if (!act->end.completed()) {
    const ActivityEnd& e = act->end;
    std::string m = e.kind == apps::EndKind::kFault         ? "the device stopped on a fault: "
                    : e.kind == apps::EndKind::kInterrupted ? "interrupted: "
                                                            : "the probe did not complete: ";
    return std::unexpected(Failure{m + e.reason + where, apps::exit_code(e)});
  }
  return {};
}

std::expected<Burst, Failure> burst(link::Session& session, const io::ChirpConfig& cfg, float amplitude,
                                    const AutoOptions& o, const ChirpHooks& hooks) {
  const auto& base = cfg.chirp;
  Burst b;
  b.amplitude = amplitude;
  // 1. The chirp over the band, after a settle at the offset.
  device::ChirpParams c = base;
  c.amplitude = amplitude;
  c.duration_s = static_cast<float>(o.burst_s);
  c.fade_s = std::min(base.fade_s, c.duration_s / 4.0f);
  c.settle_s = static_cast<float>(AutoOptions::kSettleS);
  c.repeat = 1;
  const auto settle_samples = static_cast<uint32_t>(std::lround(AutoOptions::kSettleS * c.sample_rate_hz));
  double sum = 0.0, sum2 = 0.0;
  int n = 0;
  std::vector<double> ys;
  auto on_chirp = [&](const device::TelemetryChirpMsg& m) {
    const double y = m.y;
    if (m.seq < settle_samples) {
      sum += y;
      sum2 += y * y;
      ++n;
    } else {
      ys.push_back(y);
    }
  };
  if (auto r = run_burst(session, c, "chirp burst", amplitude, hooks, on_chirp); !r) return std::unexpected(r.error());
  if (n > 0) {
    b.y_rest = sum / n;
    b.noise_std = std::sqrt(std::max(0.0, sum2 / n - b.y_rest * b.y_rest));
  }
  for (double y : ys) b.response = std::max(b.response, std::abs(y - b.y_rest));
  if (auto e = rest(session, o.pause_s, hooks)) {
    return std::unexpected(Failure{e->reason + " (during the amplitude probe)", apps::exit_code(*e)});
  }
  // 2. The step to offset + A (away from zero when the offset is not zero), held burst_s.
  device::ChirpParams s = base;
  s.amplitude = 0.0f;
  s.offset = base.offset + (base.offset < 0.0f ? -amplitude : amplitude);
  s.duration_s = static_cast<float>(o.burst_s);
  s.fade_s = 0.0f;
  s.settle_s = 0.0f;
  s.repeat = 1;
  std::vector<double> step;
  auto on_step = [&](const device::TelemetryChirpMsg& m) {
    const double y = m.y;
    step.push_back(y);
    b.response = std::max(b.response, std::abs(y - b.y_rest));
  };
  if (auto r = run_burst(session, s, "step", amplitude, hooks, on_step); !r) return std::unexpected(r.error());
  // Still moving at the end of the hold: the mean of its last tenth against the tenth before differs by more than
  // 2 % of the response (or of 5 noise std, whichever is larger).
  if (const std::size_t tenth = step.size() / 10; tenth >= 2) {
    double last = 0.0, before = 0.0;
    for (std::size_t i = 0; i < tenth; ++i) {
      last += step[step.size() - 1 - i];
      before += step[step.size() - 1 - tenth - i];
    }
    const double drift = std::abs(last - before) / static_cast<double>(tenth);
    b.step_unsettled = drift > std::max(0.02 * b.response, 5.0 * b.noise_std);
  }
  if (auto e = rest(session, o.pause_s, hooks)) {
    return std::unexpected(Failure{e->reason + " (during the amplitude probe)", apps::exit_code(*e)});
  }
  return b;
}

}  // namespace

std::string AutoChoice::line(const device::InfoMsg& info, const AutoOptions& o) const {
  std::string s = "amplitude auto: bursts";
  for (std::size_t i = 0; i < bursts.size(); ++i) {
    s += (i ? ", " : " ") + g(static_cast<double>(bursts[i].amplitude)) + " (|y - rest| " + g(bursts[i].response) + ")";
  }
  s += "; chose " + g(static_cast<double>(amplitude)) + ": ";
  const double target = o.target_share * static_cast<double>(info.y_max);
  if (rule == "target") {
    s += "|y| would reach " + g(o.target_share) + " of y_max " + g(static_cast<double>(info.y_max)) + " (" + g(target) +
         ") at this amplitude, scaled from the last burst";
  } else if (rule == "snr") {
    const Burst& b = bursts.back();
    s += "the response reaches " + g(o.snr_goal) + " times the noise std " + g(b.noise_std) + " at this amplitude";
  } else {
    s += "u_max " + g(static_cast<double>(info.u_max)) + " minus |offset| reached before |y| reached " +
         g(o.target_share) + " of y_max";
  }
  s += "; predicted |y| peak " + g(predicted_peak);
  if (!bursts.empty() && bursts.back().step_unsettled) {
    s += " (the last step was still moving at the end of its hold: the static gain may be larger; give a longer "
         "--auto-burst-s)";
  }
  return s;
}

std::expected<AutoChoice, Failure> choose_amplitude(link::Session& session, const device::InfoMsg& info,
                                                    const io::ChirpConfig& cfg, const AutoOptions& o,
                                                    const ChirpHooks& hooks) {
  const double u_lim = static_cast<double>(info.u_max) - std::abs(static_cast<double>(cfg.chirp.offset));
  if (!(u_lim > 0.0)) {
    return std::unexpected(Failure{"--amplitude auto: |offset| " + g(static_cast<double>(cfg.chirp.offset)) +
                                       " leaves nothing below u_max " + g(static_cast<double>(info.u_max)),
                                   apps::kExitBadInput});
  }
  const double target = o.target_share * static_cast<double>(info.y_max);
  double a = std::min(o.start > 0.0 ? o.start : static_cast<double>(info.u_max) / 1000.0, u_lim);
  AutoChoice out;
  auto predict = [](const Burst& b, double amplitude) {
    return std::abs(b.y_rest) + b.response * amplitude / static_cast<double>(b.amplitude);
  };
  for (int i = 0; i < 64; ++i) {
    auto b = burst(session, cfg, static_cast<float>(a), o, hooks);
    if (!b) return std::unexpected(b.error());
    out.bursts.push_back(*b);
    const double headroom = target - std::abs(b->y_rest);
    if (!(headroom > 0.0)) {
      return std::unexpected(Failure{"--amplitude auto: y at rest (" + g(b->y_rest) + ") is already above " +
                                         g(o.target_share) + " of y_max " + g(static_cast<double>(info.y_max)) +
                                         " (nothing recorded)",
                                     apps::kExitBadInput});
    }
    const double next = std::min(2.0 * a, u_lim);
    if (b->response > 0.0 && predict(*b, next) >= target) {
      out.rule = "target";
      out.amplitude = static_cast<float>(std::min(u_lim, a * headroom / b->response));
    } else if (o.snr_goal > 0.0 && (b->noise_std <= 0.0 || b->response >= o.snr_goal * b->noise_std)) {
      out.rule = "snr";
      const double snr_a = b->noise_std > 0.0 ? a * o.snr_goal * b->noise_std / b->response : a;
      out.amplitude = static_cast<float>(std::min(a, snr_a));
    } else if (a >= u_lim) {
      out.rule = "u limit";
      out.amplitude = static_cast<float>(u_lim);
    } else {
      a = next;
      continue;
    }
    out.predicted_peak = predict(*b, out.amplitude);
    return out;
  }
  out.rule = "u limit";
  out.amplitude = static_cast<float>(a);
  out.predicted_peak = predict(out.bursts.back(), a);
  return out;
}

}  // namespace sea::chirp_app
