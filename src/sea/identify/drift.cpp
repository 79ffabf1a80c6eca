#include "sea/identify/drift.hpp"

#include <algorithm>
#include <boost/math/distributions/normal.hpp>
#include <cmath>
#include <numbers>
#include <utility>

#include "sea/base/format.hpp"
#include "sea/identify/oe_model.hpp"

namespace sea::identify {
namespace {

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  const auto mid = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
  std::nth_element(v.begin(), mid, v.end());
  return *mid;
}

// The walk's variance per sample q and the white variance s2 of a residual r from its variogram V(L) = mean (r_{k+L}
// - r_k)^2 = 2 s2 + L q at lag 1 and at a long lag L = N / 20, with the standard error of q under no walk.
struct WalkEstimate {
  double q = 0.0, q_se = 0.0, s2 = 0.0;
  bool persists = false;  // V keeps growing from N/20 to N/5 by at least half of q's prediction
};

WalkEstimate estimate_walk(const Eigen::VectorXd& r) {
  WalkEstimate w;
  const Eigen::Index n = r.size();
  const Eigen::Index lag = std::max<Eigen::Index>(10, n / 20);
  if (n < 4 * lag) return w;
  auto vario = [&](Eigen::Index l) {
    return (r.tail(n - l) - r.head(n - l)).squaredNorm() / static_cast<double>(n - l);
  };
  const double v1 = vario(1), vl = vario(lag);
  const double l = static_cast<double>(lag);
  w.q = (vl - v1) / (l - 1.0);
  w.s2 = std::max(0.0, (v1 - std::max(w.q, 0.0)) / 2.0);
  // Under no walk (white r of variance s2) V(L) and V(1) each have variance 12 s2^2 / N (the squared differences
  // of neighbouring overlapping pairs correlate), nearly independent: the test of q > 0 uses that.
  const double s2_white = v1 / 2.0;
  w.q_se = std::sqrt(24.0 / static_cast<double>(n)) * s2_white / (l - 1.0);
  // A walk's variogram grows on as L q; a stationary misfit's levels off at twice its variance once past its
  // correlation time, and a short-lag q then measures that rise, not a walk.
  const Eigen::Index lag2 = std::min<Eigen::Index>(4 * lag, n / 2);
  w.persists = w.q > 0.0 && vario(lag2) - vl >= 0.5 * w.q * static_cast<double>(lag2 - lag);
  return w;
}

// Local-level smoother: x_k = x_{k-1} + eta (var q), r_k = x_k + v (var s2); Kalman filter then RTS.
Eigen::VectorXd smooth_level(const Eigen::VectorXd& r, double q, double s2) {
  const Eigen::Index n = r.size();
  Eigen::VectorXd out = Eigen::VectorXd::Constant(n, n > 0 ? r.mean() : 0.0);
  if (n == 0 || !(q > 0.0)) return out;
  s2 = std::max(s2, 1e-12 * q);
  Eigen::VectorXd xf(n), pf(n), xp(n), pp(n);
  double x = r(0), p = s2;
  for (Eigen::Index k = 0; k < n; ++k) {
    xp(k) = x;
    pp(k) = k == 0 ? p : p + q;
    const double gain = pp(k) / (pp(k) + s2);
    x = xp(k) + gain * (r(k) - xp(k));
    p = (1.0 - gain) * pp(k);
    xf(k) = x;
    pf(k) = p;
  }
  out(n - 1) = xf(n - 1);
  for (Eigen::Index k = n - 2; k >= 0; --k) {
    const double a = pf(k) / pp(k + 1);
    out(k) = xf(k) + a * (out(k + 1) - xp(k + 1));
  }
  return out;
}

Eigen::VectorXd step_signal(Eigen::Index n, const std::vector<LevelStep>& steps) {
  Eigen::VectorXd s = Eigen::VectorXd::Zero(n);
  for (const auto& st : steps) {
    if (st.sample < n) s.tail(n - st.sample).array() += st.height;
  }
  return s;
}

// The scan statistic D_k = mean(r[k, k+w)) - mean(r[k-w, k)) for k in [w, n-w] (0 elsewhere).
std::vector<double> scan_statistic(const Eigen::VectorXd& r, Eigen::Index w) {
  const Eigen::Index n = r.size();
  std::vector<double> prefix(static_cast<size_t>(n) + 1, 0.0);
  for (Eigen::Index k = 0; k < n; ++k) prefix[static_cast<size_t>(k) + 1] = prefix[static_cast<size_t>(k)] + r(k);
  auto mean_of = [&](Eigen::Index a, Eigen::Index b) {
    return (prefix[static_cast<size_t>(b)] - prefix[static_cast<size_t>(a)]) / static_cast<double>(b - a);
  };
  std::vector<double> dk(static_cast<size_t>(n), 0.0);
  for (Eigen::Index k = w; k + w <= n; ++k) dk[static_cast<size_t>(k)] = mean_of(k, k + w) - mean_of(k - w, k);
  return dk;
}

// Its robust spread: 1.4826 MAD over [w, n-w] (a step moves only 2 w of the N values).
double scan_spread(const std::vector<double>& dk, Eigen::Index w) {
  std::vector<double> absd;
  const auto n = static_cast<Eigen::Index>(dk.size());
  for (Eigen::Index k = w; k + w <= n; ++k) absd.push_back(std::abs(dk[static_cast<size_t>(k)]));
  return 1.4826 * median(std::move(absd));
}

// Threshold: the scan statistic is a Gaussian process whose correlation falls as 1 - 3 |tau| / (2 W) near 0, so
// P(max |D| / sd > z) ~ 2 N (3 / (2 W)) z phi(z) / 2 (Rice-Pickands for a non-differentiable process, one side
// each way): z solves N (3 / (2 W)) z phi(z) = false_alarm (bisection), at least the Bonferroni bound for the
// N / W disjoint windows.
double scan_threshold(Eigen::Index n, Eigen::Index w, double false_alarm) {
  const boost::math::normal normal;
  const double rate = static_cast<double>(n) * 1.5 / static_cast<double>(w);
  auto excess = [&](double z) { return rate * z * boost::math::pdf(normal, z) - false_alarm; };
  double z_lo = 1.0, z_hi = 12.0;
  for (int i = 0; i < 60; ++i) {
    const double mid = 0.5 * (z_lo + z_hi);
    (excess(mid) > 0.0 ? z_lo : z_hi) = mid;
  }
  const double disjoint = std::max(1.0, static_cast<double>(n) / static_cast<double>(w));
  return std::max(z_hi, boost::math::quantile(normal, 1.0 - false_alarm / (2.0 * disjoint)));
}

Eigen::VectorXd diff(const Eigen::VectorXd& x) {
  return x.size() < 2 ? Eigen::VectorXd() : Eigen::VectorXd(x.tail(x.size() - 1) - x.head(x.size() - 1));
}

}  // namespace

const char* noise_model_name(NoiseModel m) {
  switch (m) {
    case NoiseModel::kWhite: return "white";
    case NoiseModel::kDrift: return "drift";
    default: return "auto";
  }
}

std::string DriftFinding::text(double time_offset_s) const {
  if (!found()) {
    std::string why;
    if (transient_steps > 0) {
      why = std::to_string(transient_steps) + (transient_steps == 1 ? " excursion" : " excursions") +
            " of the residual that did not hold its level";
    }
    if (walk_found) {
      why += (why.empty() ? "" : ", ") +
             strf("a variogram that levels off, short-lag walk estimate %.3g /sqrt(s)", walk_std_per_sqrt_s);
    }
    return "no level steps or drift found in the residuals" +
           (why.empty() ? std::string() : " (" + why + ": the model's misfit, not a drifting sensor)");
  }
  std::string s;
  if (!steps.empty()) {
    s = "the output steps by ";
    for (std::size_t i = 0; i < steps.size(); ++i) {
      if (i > 0) s += i + 1 == steps.size() ? " and by " : ", by ";
      s += strf("%+.3g at t = %.4g s", steps[i].height, steps[i].time_s + time_offset_s);
    }
  }
  if (walk_reported()) {
    s += (s.empty() ? "" : "; ") + strf("drift (random-walk level) %.3g /sqrt(s)", walk_std_per_sqrt_s);
  } else {
    s += strf("; no significant drift (random-walk estimate %.3g /sqrt(s))", walk_std_per_sqrt_s);
  }
  return s;
}

DriftFinding detect_drift(const Eigen::VectorXd& residual, double sample_time_s, const DriftOptions& options) {
  DriftFinding f;
  const Eigen::Index n = residual.size();
  const int w = options.window_samples > 0 ? options.window_samples
                                           : static_cast<int>(std::clamp<Eigen::Index>(n / 100, 10, 200));
  f.level = Eigen::VectorXd::Constant(n, n > 0 ? residual.mean() : 0.0);
  if (n < 4 * static_cast<Eigen::Index>(w)) {
    f.white_std = n > 1 ? std::sqrt((residual.array() - residual.mean()).square().mean()) : 0.0;
    return f;
  }
  const double z_star = scan_threshold(n, w, options.false_alarm);
  Eigen::VectorXd r = residual;  // steps subtracted as they are found
  std::vector<LevelStep> steps;
  std::vector<char> taken(static_cast<size_t>(n), 0);  // within W of a found step: not scanned again
  for (int iter = 0; iter < options.max_steps; ++iter) {
    // The scan statistic D_k (difference of the W-sample means after and before k), standardized by its own robust
    // spread, which holds what the residual's colour, a walk or a model error make of it.
    const std::vector<double> dk = scan_statistic(r, w);
    const double sd = scan_spread(dk, w);
    double best = 0.0;
    Eigen::Index at = -1;
    for (Eigen::Index k = w; k + w <= n; ++k) {
      if (taken[static_cast<size_t>(k)]) continue;
      if (std::abs(dk[static_cast<size_t>(k)]) > std::abs(best)) best = dk[static_cast<size_t>(k)], at = k;
    }
    if (at < 0 || !(sd > 0.0) || std::abs(best) / sd < z_star) break;
    steps.push_back(LevelStep{.sample = at, .time_s = static_cast<double>(at) * sample_time_s, .height = best});
    r.tail(n - at).array() -= best;
    for (Eigen::Index k = std::max<Eigen::Index>(0, at - w); k < std::min(n, at + w); ++k) {
      taken[static_cast<size_t>(k)] = 1;
    }
  }
  // Persistence (see drift.hpp): over M = persistence_windows W each side, with no other step within M and the
  // others taken out, a level step keeps at least half its height, significantly against the M-window difference's
  // spread on the step-free residual; an excursion of the misfit that returns does not. The failing steps are
  // dropped together and the rest tested again (the spread grows with what was dropped) until all hold.
  const Eigen::Index m = std::min<Eigen::Index>(static_cast<Eigen::Index>(options.persistence_windows) * w, n / 4);
  if (options.persistence_windows > 0 && m > w) {
    const double z_m = scan_threshold(n, m, options.false_alarm);
    while (!steps.empty()) {
      const Eigen::VectorXd free = residual - step_signal(n, steps);
      const std::vector<double> dm = scan_statistic(free, m);
      const double sd_m = scan_spread(dm, m);
      std::vector<LevelStep> kept;
      for (std::size_t j = 0; j < steps.size(); ++j) {
        const LevelStep& st = steps[j];
        // Another step within M: the level did not hold for M samples (the scan's steps cluster where a model
        // misses, e.g. friction's stick phases at the slow start of a chirp, and sum to about nothing).
        bool crowded = false;
        for (std::size_t i = 0; i < steps.size(); ++i) {
          crowded = crowded || (i != j && std::abs(steps[i].sample - st.sample) < m);
        }
        const bool inside = !crowded && st.sample >= m && st.sample + m <= n;
        const double h_long = inside ? dm[static_cast<size_t>(st.sample)] + st.height : 0.0;
        if (inside && h_long * st.height > 0.0 && std::abs(h_long) >= 0.5 * std::abs(st.height) &&
            std::abs(h_long) >= z_m * sd_m) {
          kept.push_back(st);
        }
      }
      if (kept.size() == steps.size()) break;
      f.transient_steps += static_cast<int>(steps.size() - kept.size());
      steps = std::move(kept);
    }
    r = residual - step_signal(n, steps);
  }
  // The walk on the step-free residual.
  const WalkEstimate we = estimate_walk(r);
  f.walk_found = we.q > 3.0 * we.q_se && we.q > 0.0;
  f.walk_persists = we.persists;
  f.walk_std_per_sqrt_s = std::sqrt(std::max(0.0, we.q) / sample_time_s);
  f.white_std = std::sqrt(we.s2 > 0.0 ? we.s2 : (r.array() - r.mean()).square().mean());
  std::sort(steps.begin(), steps.end(), [](const LevelStep& a, const LevelStep& b) { return a.sample < b.sample; });
  f.steps = std::move(steps);
  const double q = f.walk_found ? f.walk_std_per_sqrt_s * f.walk_std_per_sqrt_s * sample_time_s : 0.0;
  f.level = smooth_level(r, q, f.white_std * f.white_std) + step_signal(n, f.steps);
  return f;
}

Dataset increments(const Dataset& data, double c, const std::vector<LevelStep>& steps) {
  const Eigen::VectorXd y = data.y - step_signal(data.y.size(), steps);
  Dataset out{.u = {}, .y = {}, .sample_time_s = data.sample_time_s, .t0_s = data.t0_s + data.sample_time_s};
  out.u = diff(data.u);
  out.y = diff(y);
  for (Eigen::Index k = 1; k < out.u.size(); ++k) {
    out.u(k) += c * out.u(k - 1);
    out.y(k) += c * out.y(k - 1);
  }
  return out;
}

double ma1_from_lag1(double rho, double max_c) {
  if (!(rho < 0.0)) return 0.0;
  if (rho <= -0.5) return max_c;
  return std::min(max_c, (-1.0 + std::sqrt(1.0 - 4.0 * rho * rho)) / (2.0 * rho));
}

Result<NoiseModelComparison> compare_noise_models(const Dataset& data, const FitResult& white, const FitOptions& fo,
                                                  NoiseModel requested, const DriftOptions& options) {
  const double t = data.sample_time_s;
  const Eigen::Index n = data.size();
  const double n1 = static_cast<double>(n - 1);
  NoiseModelComparison out;
  FitOptions od = fo;
  od.estimate_output_level = false;  // no level in increments
  od.estimate_input_level = false;   // the system rests at u[0] before the record
  od.start_delay_samples = white.delay_samples;
  od.nested_start.reset();
  od.cost_to_beat.reset();
  // The increments' lag-1 autocorrelation of d = w + v_k - v_{k-1}: -s2 / (q + 2 s2).
  auto c_of = [&](const DriftFinding& f) {
    const double s2 = f.white_std * f.white_std;
    const double q = f.walk_found ? f.walk_std_per_sqrt_s * f.walk_std_per_sqrt_s * t : 0.0;
    return ma1_from_lag1(q + 2.0 * s2 > 0.0 ? -s2 / (q + 2.0 * s2) : 0.0);
  };
  // Pass 0 on the plain increments (c = 0, no steps: a step is one outlying increment there), then the steps and c
  // from the drift model's own residual on the levels (not the white model's: where the drift biases it, its misfit
  // looks like steps), until they settle (at most three fits).
  DriftFinding finding;
  double c = 0.0, c_fit = 0.0;
  std::optional<FitResult> best;
  Dataset inc{.u = {}, .y = {}, .sample_time_s = t};
  Eigen::VectorXd y_lev;
  for (int pass = 0; pass < 3; ++pass) {
    Dataset next = increments(data, c, finding.steps);
    auto fit = fit_transfer_function(next, od);
    if (!fit) {
      if (best) break;
      return std::unexpected(fit.error());
    }
    // The model on the levels: from rest at u[0], the mean level and the steps added.
    OeStructure dyn = fit->structure;
    dyn.estimate_initial_state = dyn.estimate_output_level = dyn.estimate_input_level = false;
    const Eigen::VectorXd u0 = data.u.array() - data.u(0);
    const OeSimulator sim(dyn, u0, t);
    Eigen::VectorXd ys = sim.simulate(Eigen::VectorXd(fit->theta.head(dyn.num_model())));
    if (ys.size() != n) ys = Eigen::VectorXd::Zero(n);
    ys.array() += (data.y - ys).mean();
    best = std::move(*fit);
    inc = std::move(next);
    const double c_used = c;
    c_fit = c;
    const std::size_t steps_used = finding.steps.size();
    finding = detect_drift(data.y - ys, t, options);  // the steps left in the residual
    const Eigen::VectorXd steps = step_signal(n, finding.steps);
    y_lev = ys + steps;
    y_lev.array() -= steps.mean();
    c = c_of(finding);
    if (pass > 0 && std::abs(c - c_used) < 0.05 && finding.steps.size() == steps_used) break;
  }
  out.drift_fit = std::move(*best);
  out.increments = std::move(inc);
  out.c = c_fit;
  out.drift_level_y_sim = y_lev - step_signal(n, finding.steps) + finding.level;
  out.drift_level_y_sim.array() -= (out.drift_level_y_sim - data.y).mean();
  out.drift_y_sim = std::move(y_lev);
  // Both likelihoods of y[1..N-1] given y[0].
  // The white model's residuals with an AR(1) colour (e_k = phi e_{k-1} + innovation): a slow disturbance of a
  // stationary kind is not mistaken for drift (the real logs of data/real have such residuals).
  const Eigen::VectorXd e = data.y - white.y_sim;
  const double phi =
      std::clamp(e.head(n - 1).dot(e.tail(n - 1)) / std::max(e.head(n - 1).squaredNorm(), 1e-300), 0.0, 0.999);
  const double ssr_w = (e.tail(n - 1) - phi * e.head(n - 1)).squaredNorm();
  const double ssr_d = 2.0 * out.drift_fit.cost;
  const double p_w = static_cast<double>(white.theta.size()) + 1.0;
  const double p_d =
      static_cast<double>(out.drift_fit.theta.size()) + 1.0 + 2.0 * static_cast<double>(finding.steps.size());
  const double two_pi = 2.0 * std::numbers::pi;
  out.bic_white = n1 * std::log(two_pi * std::max(ssr_w, 1e-300) / n1) + n1 + p_w * std::log(n1);
  out.bic_drift = n1 * std::log(two_pi * std::max(ssr_d, 1e-300) / n1) + n1 + p_d * std::log(n1);
  // auto: drift by BIC with the margin, and only when the drift model's own residual on the levels shows what the
  // drift is (a level step that persists, or a walk whose variogram keeps growing): the increments model follows
  // any slow residual as a level, so on a log whose slow residual is the white model's misfit (friction's stick
  // phases, a real log's short structure) it may win BIC too, but leaves no persistent step or walk behind.
  out.confirmed = finding.found();
  out.chosen = requested == NoiseModel::kDrift || (out.bic_drift < out.bic_white - options.bic_margin && out.confirmed)
                   ? NoiseModel::kDrift
                   : NoiseModel::kWhite;
  out.finding = out.chosen == NoiseModel::kDrift ? finding : detect_drift(data.y - white.y_sim, t, options);
  return out;
}

}  // namespace sea::identify
