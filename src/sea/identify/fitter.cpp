#include "sea/identify/fitter.hpp"

#include <algorithm>
#include <cmath>
#include <complex>
#include <numbers>
#include <string_view>
#include <utility>
#include <vector>

#include "sea/base/format.hpp"
#include "sea/identify/global.hpp"
#include "sea/identify/metrics.hpp"
#include "sea/identify/oe_fit.hpp"
#include "sea/identify/oe_model.hpp"
#include "sea/identify/srivc.hpp"
#include "sea/lti/polynomial.hpp"

namespace sea::identify {
namespace {

// The smallest damping ratio among complex pole pairs (1 when there are none).
double min_damping(const Eigen::VectorXd& den) {
  const Eigen::VectorXcd r = lti::poly_roots(den);
  double zmin = 1.0;
  for (Eigen::Index i = 0; i < r.size(); ++i) {
    if (std::abs(r(i).imag()) > 1e-9 * std::abs(r(i))) {
      zmin = std::min(zmin, -r(i).real() / std::abs(r(i)));
    }
  }
  return zmin;
}

// The global search only has to find the right basin, so it may run on fewer samples: every r-th
// output sample and the mean of the input over each block of r, held (ZOH) at r T. That model error
// is O((w r T)^2) for the dynamics w the input excites; r is chosen so the coarse Nyquist stays 10x
// above the input's RMS frequency (and at least 8000 samples remain): r = 4 for the paper's 1 kHz,
// 0.1-20 Hz chirp, 4x less search time. Poles above the coarse Nyquist are then outside the search
// box (the full-rate refinement can still move there).
int decimation_for_search(const Dataset& data) {
  const double w_u = default_filter_cutoff_rad_s(data);
  const double t = data.sample_time_s;
  const double by_band = std::numbers::pi / (10.0 * w_u * t);
  const double by_length = static_cast<double>(data.size()) / 8000.0;
  const double r = std::floor(std::min(by_band, by_length));
  return r >= 2.0 ? static_cast<int>(std::min(r, 64.0)) : 1;
}

Dataset coarse_copy(const Dataset& data, int r) {
  const Eigen::Index blocks = data.size() / r;
  Dataset c;
  c.u.resize(blocks);
  c.y.resize(blocks);
  c.sample_time_s = data.sample_time_s * r;
  c.t0_s = data.t0_s;
  for (Eigen::Index j = 0; j < blocks; ++j) {
    c.u(j) = data.u.segment(j * r, r).mean();
    c.y(j) = data.y(j * r);
  }
  return c;
}

// The message of full()'s failure without the global stage, before the local path's own error.
constexpr std::string_view kNoLocalModel = "no stable model found: ";

}  // namespace

// Only the output-error refinement, from a warm start (theta of the same structure at another
// delay).
Result<Candidate> Fitter::refit(const OeStructure& st, const Eigen::VectorXd& theta0) const {
  const OeSimulator sim(st, data_.u, data_.sample_time_s);
  auto fit = fit_output_error(sim, data_.y, theta0, oe_options_);
  if (!fit) return std::unexpected(fit.error());
  return Candidate{std::move(*fit), st, "srivc+oe(ceres)", false, {}, {}};
}

// The smallest cost the Gauss-Newton model at theta predicts for another delay:
// cost - 1/2 g^T (J^T J)^-1 g. One pass over the data; a full refit is only worth it when this
// undercuts the best cost so far (a one-sample shift is a small perturbation, so the model is
// good).
std::optional<double> Fitter::predicted_cost(const OeStructure& st, const Eigen::VectorXd& theta) const {
  const OeSimulator sim(st, data_.u, data_.sample_time_s);
  double ssr = 0.0;
  Eigen::MatrixXd jtj;
  Eigen::VectorXd jtr;
  if (!sim.accumulate(theta.data(), data_.y, &ssr, &jtj, &jtr)) return std::nullopt;
  const Eigen::LDLT<Eigen::MatrixXd> ldlt(jtj);
  if (ldlt.info() != Eigen::Success) return std::nullopt;
  return 0.5 * (ssr - jtr.dot(ldlt.solve(jtr)));
}

// The full path at one delay: SRIVC start, OE refinement, the global stage when needed.
Result<Candidate> Fitter::full(const OeStructure& st, bool global_allowed) const {
  const int delay = st.delay_samples;
  const OeSimulator sim(st, data_.u, data_.sample_time_s);
  std::vector<std::string> warnings;
  std::optional<OeFitResult> local;
  std::string local_error;
  // A biproper structure starts from its strictly proper part (feedthrough 0): the output-error
  // fit moves b_n, on which the output depends linearly, in its first step.
  auto start = srivc_with_integrators(data_, st.poles, std::min(st.zeros, st.poles - 1), st.integrators, delay);
  if (start) {
    if (start->stabilized) {
      warnings.push_back(
          "the instrumental-variable start had unstable poles; they were mirrored "
          "into the left half plane before the output-error fit");
    }
    auto fit = fit_output_error(sim, data_.y, start_theta(st, start->tf), oe_options_);
    if (fit)
      local = std::move(*fit);
    else
      local_error = fit.error().message;
  } else if (start.error().code == ErrorCode::kTooFewSamples || start.error().code == ErrorCode::kNotExcited) {
    return std::unexpected(start.error());
  } else {
    local_error = start.error().message;
  }

  if (st.poles >= 3 && local_is_poor(local, st)) {
    // The nested start (see more_starts) only for a fit that is poor in itself, not merely pressed
    // against the Nyquist bound (an over-parametrized structure: --orders 1:4 --validate on 60 000
    // samples paid 0.9 s of 6 s for it).
    const bool poor_fit = !local || !local->converged || fit_percent(data_.y, local->y_sim) < kGlobalFitPercent;
    if (auto other = more_starts(sim, st, poor_fit)) {
      if (!local || better(*other, *local)) local = std::move(*other);
    }
  }

  const std::string reason = global_reason(local, st, local_error);
  if (reason.empty() || !options_.allow_global || !global_allowed) {
    if (!local) {
      return fail(ErrorCode::kDidNotConverge, std::string(kNoLocalModel) + local_error);
    }
    return Candidate{std::move(*local), st, "srivc+oe(ceres)", false, {}, std::move(warnings)};
  }
  return global_stage(st, std::move(local), local_error, reason, std::move(warnings));
}

// The global stage for a structure whose local path (full(st, false)) already ran: `local` is its result,
// or its error when it found no model. Without a reason for the stage (global_reason) or with it
// disallowed, the local result as it is.
Result<Candidate> Fitter::with_global(const OeStructure& st, Result<Candidate> local) const {
  if (!local && local.error().code != ErrorCode::kDidNotConverge) return local;
  if (local && (local->global_ran || !wants_global(*local))) return local;
  if (!options_.allow_global) return local;
  std::optional<OeFitResult> fit;
  std::string local_error;
  std::vector<std::string> warnings;
  if (local) {
    fit = std::move(local->fit);
    warnings = std::move(local->warnings);
  } else {
    local_error = local.error().message;
    if (local_error.rfind(kNoLocalModel, 0) == 0) local_error.erase(0, kNoLocalModel.size());
  }
  const std::string reason = global_reason(fit, st, local_error);
  return global_stage(st, std::move(fit), local_error, reason, std::move(warnings));
}

// The global search (on a coarser copy, see coarse_copy()) refined at the full rate, against the local
// path's result `local` (nullopt: it failed with local_error); `reason` why the stage runs.
Result<Candidate> Fitter::global_stage(const OeStructure& st, std::optional<OeFitResult> local,
                                       const std::string& local_error, const std::string& reason,
                                       std::vector<std::string> warnings) const {
  const int delay = st.delay_samples;
  const OeSimulator sim(st, data_.u, data_.sample_time_s);
  // The search runs on a coarser copy of the record (see coarse_copy()); its continuous-time
  // result is a start at the full rate as it is, and the refinement below uses every sample.
  OeStructure st0 = st;
  // The search's linear step absorbs the level and a free response (an initial state, which
  // also stands for a rest input level); the refinement below fits them properly.
  st0.estimate_initial_state = st.estimate_initial_state || st.estimate_input_level;
  st0.estimate_input_level = false;
  const int r = decimation_for_search(data_);
  const Dataset coarse = r > 1 ? coarse_copy(data_, r) : Dataset{};
  const Dataset& search_data = r > 1 ? coarse : data_;
  st0.delay_samples = (delay + r / 2) / r;
  const OeSimulator sim0(st0, search_data.u, search_data.sample_time_s);
  auto g = global_pole_search(sim0, search_data.y);
  std::optional<OeFitResult> global;
  if (g) {
    Eigen::VectorXd theta0 = Eigen::VectorXd::Zero(st.num_parameters());
    theta0.head(g->theta.size()) = g->theta;
    if (st.estimate_output_level) theta0(st.output_level_index()) = g->output_level;
    auto fit = fit_output_error(sim, data_.y, theta0, oe_options_);
    if (fit) global = std::move(*fit);
  }
  if (!local && !global) {
    return fail(ErrorCode::kDidNotConverge,
                "no stable model found by the local path (" + local_error + ") nor by the global search");
  }
  const bool global_wins = global && (!local || global->cost < local->cost * (1.0 - 1e-9));
  if (global_wins && local) {
    warnings.push_back("the local start converged to a worse optimum (cost " + strf("%.3g", local->cost) + " vs " +
                       strf("%.3g", global->cost) + "); the global search result is kept");
  }
  Candidate c{global_wins ? std::move(*global) : std::move(*local),
              st,
              global_wins ? "nlopt-global+oe(ceres)" : "srivc+oe(ceres)",
              true,
              reason,
              std::move(warnings)};
  return c;
}

// Why the global stage should run after the local path (empty: it should not): the local path
// failed or did not converge, a pole pressed against the Nyquist bound, lightly damped poles (a
// check, up to kGlobalCheckMaxPoles), or a poor fit; see the comments inside for the exceptions.
std::string Fitter::global_reason(const std::optional<OeFitResult>& local, const OeStructure& st,
                                  const std::string& local_error) const {
  std::string reason;
  if (!local) {
    reason = "the local path failed (" + local_error + ")";
  } else if (!local->converged) {
    reason = "the local fit did not converge";
  } else {
    const double fp = fit_percent(data_.y, local->y_sim);
    // The fitted poles only (A_rest): the integrators' poles at the origin are fixed.
    const Eigen::VectorXd den_rest = rest_den(st, local->theta);
    const double zeta = min_damping(den_rest);
    const double w_max = lti::poly_roots(den_rest).cwiseAbs().maxCoeff();
    // A good converged fit with its extra pole pinned at the bound and a cost above the caller's
    // bar (cost_to_beat: it gains nothing on the best simpler structure) is an over-parametrized
    // structure, not a poor basin: no global stage for it.
    const bool pinned = w_max > 0.99 * std::numbers::pi / data_.sample_time_s;
    const bool good_above_bar =
        fp >= kGlobalFitPercent && options_.cost_to_beat && local->cost > *options_.cost_to_beat;
    const bool over_parametrized = pinned && good_above_bar;
    // The same for the check of a lightly damped fit: a good converged fit that cannot beat the
    // best simpler structure (above the bar) gets no global stage as a check (on --orders 1:4 the
    // 4-pole, 3-zero fit of second-order data, a pole-zero pair cancelling at zeta 0.007, paid
    // ~0.1 s of 1.2 s for a check that stayed above its bar).
    if (pinned && !over_parametrized)
      reason = "a pole at the Nyquist bound (" + strf("%.3g", w_max) + " rad/s)";
    else if (st.poles <= kGlobalCheckMaxPoles && zeta < kResonantDamping && zeta >= GlobalOptions{}.min_damping &&
             !good_above_bar)
      reason = "lightly damped poles (zeta " + strf("%.3g", zeta) + ")";
    else if (fp < kGlobalFitPercent)
      reason = "a poor local fit (" + strf("%.3g", fp) + " %)";
  }
  return reason;
}

// theta of a start model with its poles inside 0.9 of the Nyquist frequency (the simulator's bound
// with room for the first steps).
Eigen::VectorXd Fitter::start_theta(const OeStructure& st, const lti::TransferFunction& g) const {
  Eigen::VectorXd theta0 = tf_to_theta(st, g);
  Eigen::VectorXd den = rest_den(st, theta0);
  den = limit_poles(den, 0.9 * std::numbers::pi / data_.sample_time_s);
  theta0.segment(st.num_b(), st.num_a()) = den.tail(st.num_a());
  return theta0;
}

// The first start's fit is poor: missing, not converged, below kGlobalFitPercent, or a pole
// pressed against the Nyquist bound.
bool Fitter::local_is_poor(const std::optional<OeFitResult>& local, const OeStructure& st) const {
  if (!local) return true;
  // Above the caller's bar (cost_to_beat: select_order's BIC tie with the best structure so far)
  // no extra starts, as the delay search takes no second starts there: on --orders 1:4 the
  // over-parametrized 3- and 4-pole structures stop at the iteration limit and paid ~0.6 s of
  // 2.6 s for starts that stayed above it.
  if (options_.cost_to_beat && local->cost > *options_.cost_to_beat) return false;
  if (!local->converged) return true;
  if (fit_percent(data_.y, local->y_sim) < kGlobalFitPercent) return true;
  const Eigen::VectorXd den = rest_den(st, local->theta);
  return lti::poly_roots(den).cwiseAbs().maxCoeff() > 0.99 * std::numbers::pi / data_.sample_time_s;
}

// theta for the poles of `den` with the numerator (and the level and a free response, when
// estimated) by linear least squares, and the cost 1/2 |y - X sol|^2 of that linear fit; nullopt
// when the normal equations are singular or not finite.
std::optional<std::pair<Eigen::VectorXd, double>> Fitter::linear_start(const OeSimulator& sim, const OeStructure& st,
                                                                       const Eigen::VectorXd& den) const {
  Eigen::MatrixXd xtx;
  Eigen::VectorXd xty;
  if (!sim.basis_normal_equations(den, data_.y, &xtx, &xty)) return std::nullopt;
  const Eigen::VectorXd sc = xtx.diagonal().cwiseMax(1e-300).cwiseSqrt().cwiseInverse();
  const Eigen::LDLT<Eigen::MatrixXd> ldlt(sc.asDiagonal() * xtx * sc.asDiagonal());
  if (ldlt.info() != Eigen::Success) return std::nullopt;
  const Eigen::VectorXd sol = sc.asDiagonal() * ldlt.solve(sc.asDiagonal() * xty);
  if (!sol.allFinite()) return std::nullopt;
  const int nb = st.num_b();
  Eigen::VectorXd theta0 = Eigen::VectorXd::Zero(st.num_parameters());
  for (int j = 0; j < nb; ++j) theta0(j) = sol(nb - 1 - j);
  theta0.segment(nb, st.num_a()) = den.segment(1, st.num_a());
  if (st.estimate_output_level) theta0(st.output_level_index()) = sol(nb);
  return std::pair{theta0, 0.5 * std::max(0.0, data_.y.squaredNorm() - sol.dot(xty))};
}

// The other starts of a higher-order structure whose first start fitted poorly (each refined by
// the output-error fit, the best kept, see better()):
//  - SRIVC with its first filter a decade below and above the default (the least-squares pass
//    that seeds the IV iterations, and so the basin they end in, depends on it);
//  - a spread of sections over the excited band: n/2 pole pairs at damping 0.2, log-spaced
//    between a fifth of the input's RMS frequency and three times it (within half the Nyquist
//    frequency), a real pole at the RMS frequency for odd n, and the numerator (with the level and
//    a free response, when estimated) by linear least squares for those poles;
//  - with `nested`, from 4 poles on: the structure two poles lower times one screened section
//    (below).
std::optional<OeFitResult> Fitter::more_starts(const OeSimulator& sim, const OeStructure& st, bool nested) const {
  std::optional<OeFitResult> best;
  auto consider = [&](const Eigen::VectorXd& theta0) {
    auto fit = fit_output_error(sim, data_.y, theta0, oe_options_);
    if (fit && (!best || better(*fit, *best))) best = std::move(*fit);
  };
  const double w_rms = default_filter_cutoff_rad_s(data_);
  for (const double f : {0.1, 10.0}) {
    SrivcOptions so;
    so.filter_cutoff_rad_s = f * w_rms;
    auto start =
        srivc_with_integrators(data_, st.poles, std::min(st.zeros, st.poles - 1), st.integrators, st.delay_samples, so);
    if (start) consider(start_theta(st, start->tf));
  }
  const double nyquist = std::numbers::pi / data_.sample_time_s;
  const double w_hi = std::min(3.0 * w_rms, 0.5 * nyquist);
  const double w_lo = std::min(w_rms / 5.0, 0.5 * w_hi);
  const int pairs = st.num_a() / 2;
  Eigen::VectorXd den = Eigen::VectorXd::Ones(1);
  for (int k = 0; k < pairs; ++k) {
    const double x = pairs > 1 ? static_cast<double>(k) / (pairs - 1) : 0.5;
    const double w = w_lo * std::pow(w_hi / w_lo, x);
    Eigen::VectorXd sec(3);
    sec << 1.0, 2.0 * 0.2 * w, w * w;
    den = lti::poly_mul(den, sec);
  }
  if (st.num_a() % 2 == 1) {
    Eigen::VectorXd sec(2);
    sec << 1.0, w_rms;
    den = lti::poly_mul(den, sec);
  }
  den = with_integrators(den, st.integrators);
  if (auto theta0 = linear_start(sim, st, den)) consider(theta0->first);
  // The structure two poles lower (fitted at this delay without starts of its own beyond its
  // first) times one more section: the modes the lower order found stay where they are and the
  // new pair goes where the linear least-squares numerator fits best (screened over a grid of
  // frequencies and dampings, the best four refined). The reference fits of data/real start
  // their higher orders so; here it turned the cantilever's 4-pole, 4-zero fit from 74.5 % to
  // the reference's optimum. Only when `nested` (the first fit is poor in itself).
  if (nested && st.poles >= 4 && st.num_a() >= 3) {
    OeStructure low = st;
    low.poles = st.poles - 2;
    low.zeros = std::max(0, st.zeros - 2);  // the same relative degree (4/3 -> 2/1, not a biproper 2/2)
    if (auto lower = full(low, false)) {
      const Eigen::VectorXd den_low = theta_to_tf(low, lower->fit.theta).den;
      std::vector<std::pair<double, Eigen::VectorXd>> screened;
      const double w_top = std::min(5.0 * w_rms, 0.8 * nyquist);
      const double w_bottom = std::min(w_rms / 5.0, 0.5 * w_top);
      constexpr int kGrid = 24;
      for (int k = 0; k < kGrid; ++k) {
        const double w = w_bottom * std::pow(w_top / w_bottom, static_cast<double>(k) / (kGrid - 1));
        for (const double zeta : {0.03, 0.3}) {
          Eigen::VectorXd sec(3);
          sec << 1.0, 2.0 * zeta * w, w * w;
          if (auto t = linear_start(sim, st, lti::poly_mul(den_low, sec))) screened.push_back({t->second, t->first});
        }
      }
      std::sort(screened.begin(), screened.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
      for (std::size_t i = 0; i < screened.size() && i < 4; ++i) consider(screened[i].second);
    }
  }
  return best;
}

// A pole within 1 % of the Nyquist bound the simulator enforces (oe_model.hpp): the fit pressed
// against it, a sign of a poor basin (a fast pole standing in for part of a sample of delay).
bool at_nyquist_bound(const Candidate& c, double sample_time_s) {
  const Eigen::VectorXcd r = lti::poly_roots(theta_to_tf(c.structure, c.fit.theta).den);
  return r.size() > 0 && r.cwiseAbs().maxCoeff() > 0.99 * std::numbers::pi / sample_time_s;
}

}  // namespace sea::identify
