// fit_friction(): G(s) = b0 / (s^2 + a1 s + a0), or b0 / (s (s + a1)) with --integrators 1 (a0 = 0 exactly, not in
// theta), together with the friction at its input (friction_model.hpp), from the linear output-error fit's model, and
// decide_friction(): whether the data call for it (--friction auto).
//
// Method. The cost 1/2 sum (y - y_sim)^2 of the exact event-located simulation is continuous in theta (a stop moves
// continuously with the parameters) but only piecewise smooth: its derivative jumps where a sample changes from
// sliding to stuck. Over a chirp there are thousands of such stops, each contributing a small kink, so at the scale
// of a finite-difference step the cost is smooth almost everywhere, and a Gauss-Newton method on a finite-difference
// Jacobian of the exact simulation (the same simulation that is reported, no smoothed stand-in) converges. The
// solver is Levenberg-Marquardt with Marquardt's diagonal scaling, forward differences while iterating, the friction
// levels kept >= 0 (an active set: a level at its bound whose gradient points out of the feasible set is held
// there) and every parameter of the linear fit (b0, a1, a0 unless fixed at 0, x0, levels, its delay fixed) free with
// the friction levels. Its start comes from a derivative-free outer screen: the linear model with each friction level
// of a grid (the Coulomb level as 0-40 % of the input's amplitude; stiction and Stribeck velocity over a grid scaled by
// the Coulomb fit and the output's speed), the cheapest kept. The covariance is from the central-difference Jacobian at
// the optimum: sigma^2 (J^T J)^-1 when the residuals are white, the sandwich form of covariance.hpp otherwise (as the
// linear path does).
//
// Decision (decide_friction): a friction structure is kept only when it lowers BIC by more than kFrictionBicMargin
// beyond the p ln N price of its extra parameters, with N the effective number of independent samples (N divided by
// the residuals' long-run variance ratio, the larger of the two models'), so that coloured residuals do not count as
// more evidence than they hold. Coulomb first (against the linear fit), then F_c+ != F_c- (against the symmetric
// Coulomb model), then stiction and a Stribeck velocity (against the Coulomb model kept), each by the same rule.
// (A batch-means loss-differential test, the delay search's, was tried and rejected: on a chirp the friction's
// effect differs by an order of magnitude between the slow and the fast part of the sweep, so its block means vary
// too much for it to pass even friction 15 with a BIC drop of 10^5.) It does not fit friction for any structure but
// 2 poles, 0 zeros, at most 1 integrator.
#pragma once

#include <Eigen/Dense>
#include <optional>
#include <string>
#include <vector>

#include "sea/identify/dataset.hpp"
#include "sea/identify/error.hpp"
#include "sea/identify/fit.hpp"
#include "sea/identify/friction_model.hpp"
#include "sea/identify/residual_tests.hpp"

namespace sea::identify {

// The BIC drop a friction structure must beat, beyond its p ln N price. On a linear plant the extra level sits at
// its bound 0 and 2 * (the cost drop) / sigma^2 is distributed as 1/2 chi^2(0) + 1/2 chi^2(1): with N = 60 000 the
// price ln N = 11.0 alone is passed with probability 0.5 P(chi^2(1) > 11) = 4.6e-4, but correlated residuals (a
// slightly wrong linear structure, coloured noise) inflate the drop; 10 more (Kass and Raftery's "very strong
// evidence", a Bayes factor above 150) keeps a false choice below 1 in 30 runs with a wide margin
// (friction_fit_bench: 0 of 30), while friction that matters lowers BIC by thousands (Coulomb 5 at amplitude 50:
// see the README's table).
inline constexpr double kFrictionBicMargin = 10.0;

struct FrictionFitOptions {
  FrictionChoice choice = FrictionChoice::kAuto;
  FrictionSymmetry symmetry = FrictionSymmetry::kAuto;  // F_c+ != F_c-: decided by BIC, never, or always
  int max_iterations = 40;                              // Levenberg-Marquardt iterations per structure, >= 1
  ResidualTestOptions residuals;
};

struct FrictionFit {
  FrictionStructure structure;
  std::vector<std::string> names;  // friction_parameter_names
  Eigen::VectorXd theta;           // linear parameters (as the linear fit's theta) then the friction levels
  Eigen::VectorXd std;             // +-1 sigma per theta entry (NaN when the covariance is singular)
  Eigen::MatrixXd covariance;
  std::string covariance_method;
  Eigen::VectorXd y_sim;
  double cost = 0.0;  // SSR / 2
  double noise_std = 0.0;
  int iterations = 0;
  bool converged = false;

  plant::FrictionLaw law() const { return friction_law(structure, theta.data()); }
  plant::FrictionLaw law_std() const;  // the sigma of each field (0 for one not fitted)
  const char* model() const { return structure.stribeck ? "stribeck" : "coulomb"; }
};

// What --friction decided, for the report and model.json.
struct FrictionOutcome {
  FrictionChoice asked = FrictionChoice::kAuto;
  std::optional<FrictionFit> fit;  // the friction model kept (nullopt: none)
  std::string decision;            // one line: what was chosen and why
  // A friction model was tried and would lower BIC by this much beyond its price and margin (> 0: it explains
  // what the linear model leaves; used for the report's wording when the linear residuals correlate with u).
  std::optional<double> bic_gain;
  const char* model() const { return fit ? fit->model() : "none"; }
};

// Fits structure s (s.linear as the linear fit's structure) from the linear fit `linear` on `data`.
// Errors: kInvalidOptions (not 2 poles / 0 zeros / at most 1 integrator), kDidNotConverge (no start gave a finite
// simulation).
Result<FrictionFit> fit_friction(const Dataset& data, const FitResult& linear, const FrictionStructure& s,
                                 const FrictionFitOptions& options);

// The decision and fit for options.choice (kNone: nothing is fitted, unless `probe`: then a Coulomb model is fitted
// to say whether friction would explain the linear residuals, and not kept). A structure that is not 2 poles / 0
// zeros / at most 1 integrator gets "none" with a note (identify's options refuse coulomb / stribeck for it before any
// fit). Errors: those of fit_friction when a structure was asked for (--friction coulomb | stribeck).
Result<FrictionOutcome> decide_friction(const Dataset& data, const FitResult& linear, const FrictionFitOptions& options,
                                        bool probe = false);

// The fit's parameters carried into the linear FitResult (tf, theta, std and covariance of the linear parameters,
// y_sim, cost, noise_std), so everything that reads the transfer function reads the friction fit's.
void adopt_friction_fit(const FrictionFit& f, FitResult* fit);

// The friction model replayed on another data set (validation): the same parameters, x0 zero, and its own output
// level (the mean of what the model leaves) when the fit estimated one. Empty when the simulation fails.
Eigen::VectorXd replay_friction(const FrictionFit& f, const Dataset& data);

// The report's lines for the outcome: the decision, and with a model each friction parameter +- sigma.
std::string friction_report(const FrictionOutcome& outcome);

// Warnings about the friction fit (a level poorly determined: sigma above max_relative_std of it; not converged).
std::vector<std::string> friction_warnings(const FrictionOutcome& outcome, double max_relative_std);

// What the report says when the residuals correlate with the input, naming friction when a friction model explains
// it (or would: with --friction none, "try --friction auto") and order or delay otherwise.
std::string input_correlation_warning(const FrictionOutcome& outcome);

}  // namespace sea::identify
