#include "sea/identify/fit.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "sea/identify/candidates.hpp"
#include "sea/identify/covariance.hpp"
#include "sea/identify/delay_search.hpp"
#include "sea/identify/fitter.hpp"
#include "sea/identify/metrics.hpp"
#include "sea/identify/oe_model.hpp"

// fit_transfer_function() puts the steps together: the start (candidates.hpp), the initial-state decision and
// the nested start (candidates.hpp), the delay (delay_search.hpp), each through the Fitter (fitter.hpp); then the
// result with its covariance.
namespace sea::identify {

std::optional<std::string> FitOptions::validate() const {
  if (poles < 1 || poles > kMaxPoles) {
    return "poles must be 1.." + std::to_string(kMaxPoles) + ", got " + std::to_string(poles);
  }
  if (zeros < 0 || zeros > poles) {
    return "zeros must be 0.." + std::to_string(poles) + " (" + std::to_string(poles) + ": direct feedthrough), got " +
           std::to_string(zeros);
  }
  if (delay_samples && *delay_samples < 0) {
    return "delay_samples must be >= 0, got " + std::to_string(*delay_samples);
  }
  if (!delay_samples && max_delay_samples < 0) {
    return "max_delay_samples must be >= 0, got " + std::to_string(max_delay_samples);
  }
  if (integrators < 0 || integrators > kMaxIntegrators || integrators >= poles) {
    return "integrators must be 0.." + std::to_string(std::min(kMaxIntegrators, poles - 1)) +
           " (fewer than the poles, which count them), got " + std::to_string(integrators);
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
  const OeStructure base =
      normalized(OeStructure{.poles = options.poles,
                             .zeros = options.zeros,
                             .estimate_initial_state = options.estimate_initial_state,
                             .estimate_output_level = options.estimate_output_level,
                             .estimate_input_level = options.estimate_input_level && !options.estimate_initial_state,
                             .integrators = options.integrators});
  OeStructure widest = base;
  widest.estimate_initial_state = base.estimate_initial_state || options.auto_initial_state;
  const int p = widest.num_parameters();
  const int max_delay = options.delay_samples ? *options.delay_samples : options.max_delay_samples;
  const Eigen::Index need = 10 * static_cast<Eigen::Index>(p) + max_delay;
  if (data.size() < need) {
    return fail(ErrorCode::kTooFewSamples, "fit: " + std::to_string(data.size()) + " samples, need at least " +
                                               std::to_string(need) + " (10 per parameter plus the delay range)");
  }
  if (data.u.maxCoeff() == data.u.minCoeff()) {
    return fail(ErrorCode::kNotExcited, "fit: the input is constant, nothing to identify");
  }

  Fitter fitter(data, options, base);
  auto start = choose_start(fitter);
  if (!start) return std::unexpected(start.error());
  Candidate chosen = std::move(start->best);

  // Initial state by the data (decided at the start delay, so the delay search below runs with
  // the structure the data ask for): a log that starts in motion (or away from the rest its levels say)
  // leaves a transient the zero-state model cannot explain; with x0 free the cost drops far more
  // than the n ln N that BIC charges for n parameters. On a log that starts at rest the drop is
  // ~chi^2(n) sigma^2, far below that price, so x0 stays zero.
  std::string x0_note;
  chosen = decide_initial_state(fitter, std::move(chosen), &x0_note);
  const std::optional<double> nested_start_cost = try_nested_start(fitter, &chosen);

  std::vector<std::string> warnings;
  std::vector<DelayCost> table;
  std::string delay_note;
  Result<Candidate> best = std::move(chosen);
  if (!options.delay_samples) {
    best = choose_delay(fitter, std::move(*best), std::move(start->zero_start), &table, &delay_note, &warnings);
    if (!best) return std::unexpected(best.error());
  }

  Candidate& c = *best;
  FitResult r{.tf = theta_to_tf(c.structure, c.fit.theta),
              .delay_samples = c.structure.delay_samples,
              .input_delay_s = c.structure.delay_samples * data.sample_time_s,
              .names = parameter_names(c.structure),
              .theta = c.fit.theta,
              .y_sim = c.fit.y_sim,
              .cost = c.fit.cost,
              .iterations = c.fit.iterations,
              .converged = c.fit.converged,
              .method = c.method,
              .global_ran = c.global_ran,
              .global_reason = c.global_reason,
              .fit_percent = fit_percent(data.y, c.fit.y_sim),
              .delay_costs = std::move(table),
              .nested_start_cost = nested_start_cost,
              .delay_note = std::move(delay_note),
              .initial_state_estimated = c.structure.estimate_initial_state,
              .initial_state_note = x0_note,
              .structure = c.structure,
              .warnings = c.warnings};
  r.warnings.insert(r.warnings.end(), warnings.begin(), warnings.end());
  if (!r.converged) {
    r.warnings.push_back("the output-error fit stopped at the iteration limit (" +
                         std::to_string(options.max_iterations) + ") before converging");
  }
  const int p_final = c.structure.num_parameters();
  // In the search coordinates (sections.hpp), where J^T J is well conditioned, then mapped.
  auto cov = parameter_covariance(c.fit.jtj_search, c.fit.ssr, data.size());
  if (cov) cov = map_covariance(std::move(*cov), c.fit.search_jacobian);
  // Two sections with the same pole make the map from sections to coefficients singular although J^T J in the
  // coefficients may still be invertible: then the coefficients' own J^T J is used.
  if (!cov) {
    if (auto direct = parameter_covariance(c.fit.jtj, c.fit.ssr, data.size())) cov = std::move(direct);
  }
  if (cov) {
    r.covariance = cov->covariance;
    r.std = cov->std;
    r.noise_std = cov->noise_std;
  } else {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    r.covariance = Eigen::MatrixXd::Constant(p_final, p_final, nan);
    r.std = Eigen::VectorXd::Constant(p_final, nan);
    r.noise_std = std::sqrt(c.fit.ssr / static_cast<double>(std::max<Eigen::Index>(data.size() - p_final, 1)));
    r.warnings.push_back(cov.error().message);
  }
  return r;
}

}  // namespace sea::identify
