#include "sea/identify/candidates.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <numbers>
#include <utility>

#include "sea/base/format.hpp"
#include "sea/identify/oe_model.hpp"
#include "sea/identify/srivc.hpp"
#include "sea/lti/polynomial.hpp"

namespace sea::identify {
namespace {

// `low` embedded in a structure of n poles and m zeros (FitOptions::nested_start): a cancelling pair (s + c) / (s + c)
// per extra zero (exact: the same model), a unit-DC-gain c / (s + c) per other extra pole (close: c at 0.8 of the
// Nyquist frequency and below), each c distinct (repeated poles make the section parametrization singular).
// nullopt when it does not nest.
std::optional<lti::TransferFunction> embed_nested(const lti::TransferFunction& low_in, int n, int m, double nyquist) {
  const lti::TransferFunction low = low_in.normalized();
  const int extra_poles = n - low.order();
  const int extra_zeros = m - (static_cast<int>(low.num.size()) - 1);
  if (extra_poles < 0 || extra_zeros < 0 || extra_zeros > extra_poles) return std::nullopt;
  if (extra_poles == 0) return std::nullopt;  // the same structure
  Eigen::VectorXd num = low.num;
  Eigen::VectorXd den = low.den;
  const Eigen::VectorXcd p = lti::poly_roots(den);
  const double w_top = p.size() > 0 ? p.cwiseAbs().maxCoeff() : 1.0;
  // A fast pole as close to "no pole" as the simulator's bound (the Nyquist frequency) leaves room for.
  const double c_max = 0.8 * nyquist;
  for (int i = 0; i < extra_poles; ++i) {
    Eigen::VectorXd sec(2);
    if (i < extra_zeros) {
      sec << 1.0, std::min(w_top * std::pow(2.0, i + 1), 0.25 * nyquist * std::pow(0.9, i));
      num = lti::poly_mul(num, sec);
    } else {
      sec << 1.0, c_max * std::pow(0.9, i - extra_zeros);
      num *= sec(1);
    }
    den = lti::poly_mul(den, sec);
  }
  return lti::TransferFunction{num, den};
}

}  // namespace

Result<StartChoice> choose_start(const Fitter& fitter) {
  const Dataset& data = fitter.data();
  const FitOptions& options = fitter.options();
  int d0 = options.delay_samples ? *options.delay_samples : 0;
  if (!options.delay_samples && options.start_delay_samples) {
    d0 = std::clamp(*options.start_delay_samples, 0, options.max_delay_samples);
  } else if (!options.delay_samples && options.max_delay_samples > 0) {
    // With integrators: on the integrated input, for A_rest (srivc.hpp).
    const int rest = options.poles - options.integrators;
    auto d = options.integrators > 0
                 ? estimate_delay_svf(integrated_input(data, options.integrators), rest,
                                      std::min(options.zeros, rest - 1), options.max_delay_samples)
                 : estimate_delay_svf(data, options.poles, options.zeros, options.max_delay_samples);
    if (!d) return std::unexpected(d.error());
    d0 = *d;
  }
  // With two starts (d0 and 0, below) the global stage runs only for the better one, when its path
  // asks for it: on --orders 1:4 the 2-pole structure started at the 1-pole's delay 29 paid ~70 ms
  // for a global search at a delay that then lost to the zero start.
  const bool two_starts = !options.delay_samples && d0 != 0;
  Result<Candidate> best = fitter.full(d0, !two_starts);
  // A second start at delay 0 when the equation-error estimate says otherwise: that estimate was
  // seen to land in a poor basin (a DC motor log: 1 where 0 is right, 78 vs 81 %; a cantilever's
  // force -> acceleration log: 4 where 1 is right, 63 vs 75 %), and no delay is the common case.
  // Kept for the test of the chosen delay against none below, when the structure stays the same.
  std::optional<Candidate> zero_start;
  if (!options.delay_samples && d0 != 0) {
    auto zero = fitter.full(0, false);
    if (zero && (!best || zero->fit.cost < best->fit.cost)) std::swap(best, zero);
    // The global stage for the better start, from its local result (not its local path again); when
    // neither start found a model, at the start delay d0, as the one-start path does.
    if (best) {
      const OeStructure st = best->structure;
      best = fitter.with_global(st, std::move(best));
    } else {
      best = fitter.with_global(fitter.structure(d0), std::move(best));
    }
    if (zero && zero->structure.delay_samples == 0) zero_start = std::move(*zero);
  }
  if (!best) return std::unexpected(best.error());
  return StartChoice{std::move(*best), std::move(zero_start)};
}

// Initial state by the data (decided at the start delay, so the delay search below runs with
// the structure the data ask for): a log that starts in motion (or away from the rest its levels say)
// leaves a transient the zero-state model cannot explain; with x0 free the cost drops far more
// than the n ln N that BIC charges for n parameters. On a log that starts at rest the drop is
// ~chi^2(n) sigma^2, far below that price, so x0 stays zero.
Candidate decide_initial_state(Fitter& fitter, Candidate best, std::string* note) {
  const Dataset& data = fitter.data();
  const FitOptions& options = fitter.options();
  if (options.auto_initial_state && !options.estimate_initial_state) {
    OeStructure sx = best.structure;
    sx.estimate_initial_state = true;
    sx.estimate_input_level = false;  // x0 holds the rest state of any input level
    // The same model in the new parametrization: resting at u_level before the record is the
    // initial state x0 = [u_level / a0, 0, ...] of the model driven by u itself, with the
    // output level lowered by G(0) u_level (the feedthrough cancels; oe_model.hpp's run()).
    Eigen::VectorXd th = Eigen::VectorXd::Zero(sx.num_parameters());
    th.head(sx.num_model()) = best.fit.theta.head(sx.num_model());
    const OeStructure& bs = best.structure;
    const double ul = bs.input_level_index() >= 0 ? best.fit.theta(bs.input_level_index()) : 0.0;
    const double a0 = best.fit.theta(sx.num_model() - 1);
    const double b0 = best.fit.theta(sx.num_b() - 1);
    if (sx.integrators > 0) {
      // The integrator's initial state x0_1 is a constant output b0 x0_1: it takes over y_level (normalized()).
      sx = normalized(sx);
      th = Eigen::VectorXd::Zero(sx.num_parameters());
      th.head(sx.num_model()) = best.fit.theta.head(sx.num_model());
      if (bs.output_level_index() >= 0 && b0 != 0.0) th(sx.num_model()) = best.fit.theta(bs.output_level_index()) / b0;
    } else if (a0 != 0.0) {
      th(sx.num_model()) = ul / a0;
      if (sx.estimate_output_level) {
        th(sx.output_level_index()) = best.fit.theta(bs.output_level_index()) - b0 / a0 * ul;
      }
    }
    const double n_samples = static_cast<double>(data.size());
    const int extra = sx.num_parameters() - best.structure.num_parameters();
    const double price = extra * std::log(n_samples);  // BIC: p ln N
    auto bic_drop = [&](double cost) { return n_samples * std::log(best.fit.cost / std::max(cost, 1e-300)); };
    bool taken = false;
    // From that equivalent start the Gauss-Newton prediction of the drop screens out a log that
    // starts at rest (a drop of ~chi^2(n), far below half the price) for one pass over the data.
    // Otherwise two fits decide: the warm start, and x0 free from its own instrumental-variable
    // start, which the start transient does not mislead as it does the zero-state fit.
    const auto predicted = fitter.predicted_cost(sx, th);
    // A structure above its bar (cost_to_beat) only refits when the prediction goes below it.
    const bool cannot_matter = options.cost_to_beat && best.fit.cost > *options.cost_to_beat && predicted &&
                               *predicted >= *options.cost_to_beat;
    if (!cannot_matter && (!predicted || bic_drop(*predicted) > 0.5 * price)) {
      auto c = fitter.refit(sx, th);
      if (c) {
        c->take_provenance(best);
      }
      auto fresh = fitter.full(sx);
      if (fresh && (!c || fresh->fit.cost < c->fit.cost)) c = std::move(fresh);
      if (c && bic_drop(c->fit.cost) > price) {
        *note = "estimated: the log does not start at rest (BIC drops by " +
                strf("%.3g", bic_drop(c->fit.cost) - price) + " with x0 free)";
        best = std::move(*c);
        fitter.set_base(sx);
        taken = true;
      }
    }
    if (!taken) {
      *note = "zero: the log starts at rest (a free x0 would not lower BIC)";
    }
  }
  return best;
}

// A nested structure's model embedded here, when it fits better than this structure's own path did (see
// FitOptions::nested_start): one pass over the data, and one refinement when it does.
std::optional<double> try_nested_start(const Fitter& fitter, Candidate* best) {
  const Dataset& data = fitter.data();
  const FitOptions& options = fitter.options();
  std::optional<double> nested_start_cost;
  if (options.nested_start) {
    const OeStructure st = best->structure;
    if (auto g = embed_nested(*options.nested_start, st.poles, st.zeros, std::numbers::pi / data.sample_time_s)) {
      Eigen::VectorXd th = tf_to_theta(st, *g);
      if (st.estimate_output_level) th(st.output_level_index()) = best->fit.theta(st.output_level_index());
      const OeSimulator sim(st, data.u, data.sample_time_s);
      const Eigen::VectorXd ys = sim.simulate(th);
      if (ys.size() == data.size()) nested_start_cost = 0.5 * (data.y - ys).squaredNorm();
      if (nested_start_cost && *nested_start_cost < best->fit.cost) {
        if (auto c = fitter.refit(st, th); c && c->fit.cost < best->fit.cost) {
          c->method = "nested start+oe(ceres)";
          c->warnings = best->warnings;
          *best = std::move(*c);
        }
      }
    }
  }
  return nested_start_cost;
}

}  // namespace sea::identify
