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

// The walk's variance per sample q and the white variance s2 from increments d (see drift.hpp), with the
// standard error of q.
struct WalkEstimate {
  double q = 0.0, q_se = 0.0, s2 = 0.0;
};

WalkEstimate estimate_walk(const Eigen::VectorXd& d) {
  WalkEstimate w;
  const Eigen::Index n = d.size();
  if (n < 8) return w;
  const double mean = d.mean();
  Eigen::VectorXd e = d.array() - mean;
  // z_k = e_k^2 + 2 e_k e_{k-1}: mean q under the model; its lags 0..2 for the standard error.
  Eigen::VectorXd z(n - 1);
  for (Eigen::Index k = 1; k < n; ++k) z(k - 1) = e(k) * e(k) + 2.0 * e(k) * e(k - 1);
  w.q = z.mean();
  const Eigen::VectorXd zc = z.array() - w.q;
  const auto m = zc.size();
  auto gamma = [&](Eigen::Index lag) { return zc.head(m - lag).dot(zc.tail(m - lag)) / static_cast<double>(m); };
  const double var = std::max(gamma(0) + 2.0 * gamma(1) + 2.0 * gamma(2), gamma(0) * 1e-3);
  w.q_se = std::sqrt(var / static_cast<double>(m));
  const double cov1 = e.head(n - 1).dot(e.tail(n - 1)) / static_cast<double>(n - 1);
  w.s2 = std::max(0.0, -cov1);
  if (w.q < 0.0) w.s2 = e.squaredNorm() / static_cast<double>(n) / 2.0;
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
  if (!found()) return "no level steps or drift found in the residuals";
  std::string s;
  if (!steps.empty()) {
    s = "the output steps by ";
    for (std::size_t i = 0; i < steps.size(); ++i) {
      if (i > 0) s += i + 1 == steps.size() ? " and by " : ", by ";
      s += strf("%+.3g at t = %.4g s", steps[i].height, steps[i].time_s + time_offset_s);
    }
  }
  if (walk_found) {
    s += (s.empty() ? "" : "; ") + strf("drift (random-walk level) %.3g /sqrt(s)", walk_std_per_sqrt_s);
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
  // Threshold: two-sided, Bonferroni over 2 N / W scan positions.
  const double tests = 2.0 * static_cast<double>(n) / w;
  const boost::math::normal normal;
  const double z_star = boost::math::quantile(normal, 1.0 - options.false_alarm / (2.0 * tests));
  Eigen::VectorXd r = residual;  // steps subtracted as they are found
  // Prefix sums for window means.
  std::vector<LevelStep> steps;
  for (int iter = 0; iter <= options.max_steps; ++iter) {
    const Eigen::VectorXd d = diff(r);
    // Robust increments: spikes beyond 5 MAD-sigmas (an unfound step) left out of the walk estimate.
    std::vector<double> absd(static_cast<size_t>(d.size()));
    for (Eigen::Index k = 0; k < d.size(); ++k) absd[static_cast<size_t>(k)] = std::abs(d(k) - 0.0);
    const double sd_robust = 1.4826 * median(absd);
    Eigen::VectorXd dt = d;
    for (Eigen::Index k = 0; k < dt.size(); ++k) {
      if (std::abs(dt(k)) > 5.0 * sd_robust && sd_robust > 0.0) dt(k) = 0.0;
    }
    const WalkEstimate we = estimate_walk(dt);
    const double q = std::max(0.0, we.q);
    // Var of the difference of two W-sample means: white 2 s2 / W, walk q (2 W^2 + 1) / (3 W).
    const double s2 = we.s2 > 0.0 ? we.s2 : sd_robust * sd_robust / 2.0;
    const double var_d = 2.0 * s2 / w + q * (2.0 * w * w + 1.0) / (3.0 * w);
    f.white_std = std::sqrt(s2);
    f.walk_std_per_sqrt_s = std::sqrt(q / sample_time_s);
    f.walk_found = we.q > 3.0 * we.q_se && we.q > 0.0;
    if (iter == options.max_steps || !(var_d > 0.0)) break;
    std::vector<double> prefix(static_cast<size_t>(n) + 1, 0.0);
    for (Eigen::Index k = 0; k < n; ++k) prefix[static_cast<size_t>(k) + 1] = prefix[static_cast<size_t>(k)] + r(k);
    auto mean_of = [&](Eigen::Index a, Eigen::Index b) {
      return (prefix[static_cast<size_t>(b)] - prefix[static_cast<size_t>(a)]) / static_cast<double>(b - a);
    };
    double best = 0.0;
    Eigen::Index at = -1;
    for (Eigen::Index k = w; k + w <= n; ++k) {
      const double dk = mean_of(k, k + w) - mean_of(k - w, k);
      if (std::abs(dk) > std::abs(best)) best = dk, at = k;
    }
    if (at < 0 || std::abs(best) / std::sqrt(var_d) < z_star) break;
    // The step's height from the means up to its neighbours (or the ends), at most 5 W each side.
    Eigen::Index lo = std::max<Eigen::Index>(0, at - 5 * w), hi = std::min<Eigen::Index>(n, at + 5 * w);
    for (const auto& st : steps) {
      if (st.sample < at) lo = std::max(lo, st.sample);
      if (st.sample > at) hi = std::min(hi, st.sample);
    }
    // With a walk, near windows only (the walk moves the far ones).
    if (f.walk_found) lo = std::max(lo, at - w), hi = std::min(hi, at + w);
    const double height = mean_of(at, hi) - mean_of(lo, at);
    steps.push_back(LevelStep{.sample = at, .time_s = static_cast<double>(at) * sample_time_s, .height = height});
    r.tail(n - at).array() -= height;
  }
  std::sort(steps.begin(), steps.end(), [](const LevelStep& a, const LevelStep& b) { return a.sample < b.sample; });
  f.steps = std::move(steps);
  const double q = f.walk_found ? f.walk_std_per_sqrt_s * f.walk_std_per_sqrt_s * sample_time_s : 0.0;
  f.level = smooth_level(r, q, f.white_std * f.white_std) + step_signal(n, f.steps);
  return f;
}

Dataset increments(const Dataset& data, double c, const std::vector<LevelStep>& steps) {
  const Eigen::VectorXd y = data.y - step_signal(data.y.size(), steps);
  Dataset out;
  out.sample_time_s = data.sample_time_s;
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
  DriftFinding finding = detect_drift(data.y - white.y_sim, t, options);
  // The increments' lag-1 autocorrelation of d = w + v_k - v_{k-1}: -s2 / (q + 2 s2).
  auto c_of = [&](const DriftFinding& f) {
    const double s2 = f.white_std * f.white_std;
    const double q = f.walk_found ? f.walk_std_per_sqrt_s * f.walk_std_per_sqrt_s * t : 0.0;
    return ma1_from_lag1(q + 2.0 * s2 > 0.0 ? -s2 / (q + 2.0 * s2) : 0.0);
  };
  double c = c_of(finding);
  std::optional<FitResult> best;
  Dataset inc;
  Eigen::VectorXd y_lev;
  for (int pass = 0; pass < 2; ++pass) {
    inc = increments(data, c, finding.steps);
    auto fit = fit_transfer_function(inc, od);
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
    const Eigen::VectorXd steps = step_signal(n, finding.steps);
    ys.array() += (data.y - ys - steps).mean();
    ys += steps;
    best = std::move(*fit);
    y_lev = ys;
    const DriftFinding again = detect_drift(data.y - ys + steps, t, options);
    const double c2 = c_of(again);
    const bool same_steps = again.steps.size() == finding.steps.size();
    finding = again;
    if (std::abs(c2 - c) < 0.05 && same_steps) break;
    c = c2;
  }
  out.drift_fit = std::move(*best);
  out.increments = std::move(inc);
  out.c = c;
  out.drift_level_y_sim = y_lev - step_signal(n, finding.steps) + finding.level;
  out.drift_y_sim = std::move(y_lev);
  // Both likelihoods of y[1..N-1] given y[0].
  const double ssr_w = (data.y - white.y_sim).tail(n - 1).squaredNorm();
  const double ssr_d = 2.0 * out.drift_fit.cost;
  const double p_w = static_cast<double>(white.theta.size());
  const double p_d =
      static_cast<double>(out.drift_fit.theta.size()) + 1.0 + 2.0 * static_cast<double>(finding.steps.size());
  const double two_pi = 2.0 * std::numbers::pi;
  out.bic_white = n1 * std::log(two_pi * std::max(ssr_w, 1e-300) / n1) + n1 + p_w * std::log(n1);
  out.bic_drift = n1 * std::log(two_pi * std::max(ssr_d, 1e-300) / n1) + n1 + p_d * std::log(n1);
  out.chosen =
      requested == NoiseModel::kDrift || out.bic_drift < out.bic_white ? NoiseModel::kDrift : NoiseModel::kWhite;
  out.finding = out.chosen == NoiseModel::kDrift ? finding : detect_drift(data.y - white.y_sim, t, options);
  return out;
}

}  // namespace sea::identify
