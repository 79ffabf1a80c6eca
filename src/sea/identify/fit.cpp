#include "sea/identify/fit.hpp"

#include <algorithm>
#include <cmath>
#include <complex>
#include <cstdio>
#include <limits>
#include <numbers>

#include "sea/identify/covariance.hpp"
#include "sea/identify/global.hpp"
#include "sea/identify/oe_fit.hpp"
#include "sea/identify/oe_model.hpp"
#include "sea/identify/srivc.hpp"
#include "sea/lti/polynomial.hpp"

namespace sea::identify {
namespace {

// Below this fit % (or with poles this lightly damped) the local path alone is not trusted and the
// global stage runs too. 90 % is what a clean chirp experiment reaches easily (the paper plant at 5
// % noise gives ~95 %). Around a resonance with zeta < 0.3 the output-error cost has narrow valleys
// and a local start on the wrong side stalls (global_test.cpp shows starts that do); SRIVC's start
// was good in every resonant case we tried, so there the global stage is mostly a check that costs
// ~1 ms per 1000 samples. Pairs damped less than the global search can represent
// (GlobalOptions::min_damping, 0.005) do not trigger it: in practice they are near pole-zero
// cancellations of an over-parametrized structure (seen with 4 poles on second-order data), not a
// resonance the search could improve on.
constexpr double kGlobalFitPercent = 90.0;
constexpr double kResonantDamping = 0.3;

double fit_percent(const Eigen::VectorXd& y, const Eigen::VectorXd& y_sim) {
  const double spread = (y.array() - y.mean()).matrix().norm();
  if (!(spread > 0.0)) return 0.0;
  return 100.0 * (1.0 - (y - y_sim).norm() / spread);
}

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

std::string format_g(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g", v);
  return buf;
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

struct Candidate {
  OeFitResult fit;
  OeStructure structure;
  std::string method;
  bool global_ran = false;
  std::string global_reason;
  std::vector<std::string> warnings;
};

class Fitter {
 public:
  Fitter(const Dataset& data, const FitOptions& options) : data_(data), options_(options) {
    oe_options_.max_iterations = options.max_iterations;
  }

  OeStructure structure(int delay) const {
    return OeStructure{options_.poles, options_.zeros, delay, options_.estimate_initial_state};
  }

  // Only the output-error refinement, from a warm start (theta of the same structure at another
  // delay).
  Result<Candidate> refit(int delay, const Eigen::VectorXd& theta0) const {
    const OeStructure st = structure(delay);
    const OeSimulator sim(st, data_.u, data_.sample_time_s);
    auto fit = fit_output_error(sim, data_.y, theta0, oe_options_);
    if (!fit) return std::unexpected(fit.error());
    return Candidate{std::move(*fit), st, "srivc+oe(ceres)", false, {}, {}};
  }

  // The smallest cost the Gauss-Newton model at theta predicts for another delay:
  // cost - 1/2 g^T (J^T J)^-1 g. One pass over the data; a full refit is only worth it when this
  // undercuts the best cost so far (a one-sample shift is a small perturbation, so the model is
  // good).
  std::optional<double> predicted_cost(int delay, const Eigen::VectorXd& theta) const {
    const OeSimulator sim(structure(delay), data_.u, data_.sample_time_s);
    double ssr = 0.0;
    Eigen::MatrixXd jtj;
    Eigen::VectorXd jtr;
    if (!sim.accumulate(theta.data(), data_.y, &ssr, &jtj, &jtr)) return std::nullopt;
    const Eigen::LDLT<Eigen::MatrixXd> ldlt(jtj);
    if (ldlt.info() != Eigen::Success) return std::nullopt;
    return 0.5 * (ssr - jtr.dot(ldlt.solve(jtr)));
  }

  // The full path at one delay: SRIVC start, OE refinement, the global stage when needed.
  Result<Candidate> full(int delay) const {
    const OeStructure st = structure(delay);
    const OeSimulator sim(st, data_.u, data_.sample_time_s);
    std::vector<std::string> warnings;
    std::optional<OeFitResult> local;
    std::string local_error;
    auto start = srivc(data_, st.poles, st.zeros, delay);
    if (start) {
      if (start->stabilized) {
        warnings.push_back(
            "the instrumental-variable start had unstable poles; they were mirrored "
            "into the left half plane before the output-error fit");
      }
      auto fit = fit_output_error(sim, data_.y, tf_to_theta(st, start->tf), oe_options_);
      if (fit)
        local = std::move(*fit);
      else
        local_error = fit.error().message;
    } else if (start.error().code == ErrorCode::kTooFewSamples ||
               start.error().code == ErrorCode::kNotExcited) {
      return std::unexpected(start.error());
    } else {
      local_error = start.error().message;
    }

    std::string reason;
    if (!local) {
      reason = "the local path failed (" + local_error + ")";
    } else if (!local->converged) {
      reason = "the local fit did not converge";
    } else {
      const double fp = fit_percent(data_.y, local->y_sim);
      const double zeta = min_damping(theta_to_tf(st, local->theta).den);
      if (zeta < kResonantDamping && zeta >= GlobalOptions{}.min_damping)
        reason = "lightly damped poles (zeta " + format_g(zeta) + ")";
      else if (fp < kGlobalFitPercent)
        reason = "a poor local fit (" + format_g(fp) + " %)";
    }
    if (reason.empty() || !options_.allow_global) {
      if (!local) {
        return fail(ErrorCode::kDidNotConverge, "no stable model found: " + local_error);
      }
      return Candidate{std::move(*local), st, "srivc+oe(ceres)", false, {}, std::move(warnings)};
    }

    // The search runs on a coarser copy of the record (see coarse_copy()); its continuous-time
    // result is a start at the full rate as it is, and the refinement below uses every sample.
    OeStructure st0 = st;
    st0.estimate_initial_state = false;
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
      auto fit = fit_output_error(sim, data_.y, theta0, oe_options_);
      if (fit) global = std::move(*fit);
    }
    if (!local && !global) {
      return fail(ErrorCode::kDidNotConverge, "no stable model found by the local path (" +
                                                  local_error + ") nor by the global search");
    }
    const bool global_wins = global && (!local || global->cost < local->cost * (1.0 - 1e-9));
    if (global_wins && local) {
      warnings.push_back("the local start converged to a worse optimum (cost " +
                         format_g(local->cost) + " vs " + format_g(global->cost) +
                         "); the global search result is kept");
    }
    Candidate c{global_wins ? std::move(*global) : std::move(*local),
                st,
                global_wins ? "nlopt-global+oe(ceres)" : "srivc+oe(ceres)",
                true,
                reason,
                std::move(warnings)};
    return c;
  }

 private:
  const Dataset& data_;
  const FitOptions& options_;
  OeFitOptions oe_options_;
};

}  // namespace

std::optional<std::string> FitOptions::validate() const {
  if (poles < 1 || poles > kMaxPoles) {
    return "poles must be 1.." + std::to_string(kMaxPoles) + ", got " + std::to_string(poles);
  }
  if (zeros < 0 || zeros >= poles) {
    return "zeros must be 0.." + std::to_string(poles - 1) + " (strictly proper), got " +
           std::to_string(zeros);
  }
  if (delay_samples && *delay_samples < 0) {
    return "delay_samples must be >= 0, got " + std::to_string(*delay_samples);
  }
  if (!delay_samples && max_delay_samples < 0) {
    return "max_delay_samples must be >= 0, got " + std::to_string(max_delay_samples);
  }
  if (max_iterations < 1) {
    return "max_iterations must be >= 1, got " + std::to_string(max_iterations);
  }
  return std::nullopt;
}

Result<FitResult> fit_transfer_function(const Dataset& data, const FitOptions& options) {
  if (auto msg = options.validate()) return fail(ErrorCode::kInvalidOptions, *msg);
  if (data.u.size() != data.y.size() || !(data.sample_time_s > 0.0)) {
    return fail(ErrorCode::kBadData, "fit: u and y differ in length or the sample time is not > 0");
  }
  if (!data.u.allFinite() || !data.y.allFinite()) {
    return fail(ErrorCode::kBadData, "fit: the data hold a non-finite value");
  }
  const OeStructure probe{options.poles, options.zeros, 0, options.estimate_initial_state};
  const int p = probe.num_parameters();
  const int max_delay = options.delay_samples ? *options.delay_samples : options.max_delay_samples;
  const Eigen::Index need = 10 * static_cast<Eigen::Index>(p) + max_delay;
  if (data.size() < need) {
    return fail(ErrorCode::kTooFewSamples, "fit: " + std::to_string(data.size()) +
                                               " samples, need at least " + std::to_string(need) +
                                               " (10 per parameter plus the delay range)");
  }
  if (data.u.maxCoeff() == data.u.minCoeff()) {
    return fail(ErrorCode::kNotExcited, "fit: the input is constant, nothing to identify");
  }

  const Fitter fitter(data, options);
  std::vector<std::string> warnings;
  Result<Candidate> best = std::unexpected(Error{ErrorCode::kDidNotConverge, ""});
  if (options.delay_samples) {
    best = fitter.full(*options.delay_samples);
  } else {
    int d0 = 0;
    if (options.max_delay_samples > 0) {
      auto d = estimate_delay_svf(data, options.poles, options.zeros, options.max_delay_samples);
      if (!d) return std::unexpected(d.error());
      d0 = *d;
    }
    best = fitter.full(d0);
    if (!best) return std::unexpected(best.error());
    // Walk from the candidate towards smaller output-error cost, one sample at a time,
    // warm-started; a neighbour is refitted only when the Gauss-Newton model predicts it can beat
    // the best cost.
    for (const int dir : {-1, +1}) {
      bool moved = false;
      for (int d = best->structure.delay_samples + dir; d >= 0 && d <= options.max_delay_samples;
           d += dir) {
        // A delay is one more parameter: a neighbour must lower the SSR by more than 2 sigma^2 (the
        // AIC price of a parameter), i.e. the cost by sigma^2, or the walk stops. Without this an
        // over-parametrized structure, whose cost is nearly flat in the delay, walks far for
        // nothing.
        const double sigma2 = 2.0 * best->fit.cost / static_cast<double>(data.size() - p);
        const double better_than = best->fit.cost - sigma2;
        const auto predicted = fitter.predicted_cost(d, best->fit.theta);
        if (!predicted || !(*predicted < better_than)) break;
        auto c = fitter.refit(d, best->fit.theta);
        if (!c || !(c->fit.cost < better_than)) break;
        c->method = best->method;
        c->global_ran = best->global_ran;
        c->global_reason = best->global_reason;
        c->warnings = best->warnings;
        best = std::move(c);
        moved = true;
      }
      if (moved) break;
    }
    if (best->structure.delay_samples == options.max_delay_samples &&
        options.max_delay_samples > 0) {
      warnings.push_back("the delay is at the edge of the search range (" +
                         std::to_string(options.max_delay_samples) +
                         " samples): the true delay may be longer; widen max_delay_samples");
    }
  }
  if (!best) return std::unexpected(best.error());

  Candidate& c = *best;
  FitResult r;
  r.tf = theta_to_tf(c.structure, c.fit.theta);
  r.delay_samples = c.structure.delay_samples;
  r.input_delay_s = r.delay_samples * data.sample_time_s;
  r.names = parameter_names(c.structure);
  r.theta = c.fit.theta;
  r.y_sim = c.fit.y_sim;
  r.cost = c.fit.cost;
  r.iterations = c.fit.iterations;
  r.converged = c.fit.converged;
  r.method = c.method;
  r.global_ran = c.global_ran;
  r.global_reason = c.global_reason;
  r.fit_percent = fit_percent(data.y, c.fit.y_sim);
  r.warnings = c.warnings;
  r.warnings.insert(r.warnings.end(), warnings.begin(), warnings.end());
  if (!r.converged) {
    r.warnings.push_back("the output-error fit stopped at the iteration limit (" +
                         std::to_string(options.max_iterations) + ") before converging");
  }
  auto cov = parameter_covariance(c.fit.jtj, c.fit.ssr, data.size());
  if (cov) {
    r.covariance = cov->covariance;
    r.std = cov->std;
    r.noise_std = cov->noise_std;
  } else {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    r.covariance = Eigen::MatrixXd::Constant(p, p, nan);
    r.std = Eigen::VectorXd::Constant(p, nan);
    r.noise_std =
        std::sqrt(c.fit.ssr / static_cast<double>(std::max<Eigen::Index>(data.size() - p, 1)));
    r.warnings.push_back(cov.error().message);
  }
  return r;
}

}  // namespace sea::identify
