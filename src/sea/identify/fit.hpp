// fit_transfer_function(): the continuous-time model B(s)/A(s) of a sampled SISO system, the whole
// numerical core of sea-identify in one call:
//   1. a consistent start by SRIVC (simplified refined instrumental variable for continuous time,
//   srivc.hpp),
//   2. the output-error (simulation-error) fit with Ceres under an exact ZOH discretization
//   (oe_fit.hpp),
//   3. when the local path looks doubtful (lightly damped poles, a poor fit, no convergence) an
//   NLopt global
//      search over pole locations with the numerator by linear least squares, refined by Ceres
//      (global.hpp); the better of the two is kept and `method` says which path produced it,
//   4. the parameter covariance sigma^2 (J^T J)^-1 with sigma^2 = SSR / (N - p) (covariance.hpp).
// The input delay is an integer number of samples, fixed or searched over 0..max_delay_samples by
// the criterion itself: the delay whose refitted model has the lowest output-error cost. Every delay
// in the range is screened with the best model so far moved there (an upper bound of its refitted
// cost, O(N) per delay); the screen's best and the best's neighbours are refitted, and the search
// repeats from the new best until no delay improves, so it ends only at a delay whose refitted
// neighbours are no better (delay_costs is the table). A delay > 0 found so is kept only when it is
// significantly better than none, the better of delay 0 from its own start and the chosen model refitted
// at delay 0 (a batch-means Diebold-Mariano test on the squared residuals, residual_tests.hpp, which
// counts only as many independent samples as the residuals hold): on a periodic drive a shift by
// whole periods lowers the cost a little and validates far worse. Levels (y_level, u_level) and the initial state are
// parameters of the same fit (oe_model.hpp); with auto_initial_state the initial state is estimated
// when the data ask for it: when adding it lowers BIC (the log does not start at rest).
// Model: G(s) = (b_m s^m + ... + b_0) / (s^n + a_{n-1} s^{n-1} + ... + a_0), den monic, m <= n, n <= 8.
// From 5 poles on the search runs over the den as a product of second-order sections (sections.hpp).
// For n >= 3 a poor first fit gets more starts (SRIVC with other filters, sections spread over the
// excited band, for n >= 4 the structure two poles lower times one screened section; the lowest
// cost kept) before the global stage. With FitOptions::integrators = K the den is s^K A_rest(s) (only A_rest
// fitted, its start by SRIVC on the K times integrated input, the global search over A_rest's poles) and theta's
// den block is a_{n-1} ... a_K. theta = [b_m ... b_0, a_{n-1} ... a_0]
// followed by the initial state x0 (n values, controllable canonical coordinates of
// lti::controllable_canonical) when it is estimated. The result is always stable. What it does not
// do: data checks, offsets, metrics beyond the cost, residual tests (see preprocess.hpp, metrics.hpp,
// residual_tests.hpp); it never prints.
#pragma once

#include <Eigen/Dense>
#include <optional>
#include <string>
#include <vector>

#include "sea/identify/dataset.hpp"
#include "sea/identify/error.hpp"
#include "sea/identify/oe_model.hpp"
#include "sea/lti/transfer_function.hpp"

namespace sea::identify {

inline constexpr int kMaxPoles = kMaxOrder;  // 8

struct FitOptions {
  int poles = 2;                     // n, 1..kMaxPoles
  int zeros = 0;                     // m, 0..poles (m = poles: direct feedthrough)
  std::optional<int> delay_samples;  // nullopt: search 0..max_delay_samples and keep the best cost
  int max_delay_samples = 50;        // >= 0, used when delay_samples is nullopt
  // Where the delay search starts when delay_samples is nullopt (clamped to 0..max_delay_samples);
  // nullopt: the equation-error estimate. select_order passes the delay of the best structure
  // fitted so far, which the search then refines.
  std::optional<int> start_delay_samples;
  // The cost (1/2 SSR) below which this fit can matter to the caller: select_order ranking on the
  // estimation data passes the cost at which this structure's BIC would tie the best so far. A fit
  // above it skips work that cannot bring it below: the delay search takes no second starts and
  // refits a delay (the x0 decision likewise) only when the Gauss-Newton model of that step goes
  // below the bar, and a good fit with its extra pole pinned at the Nyquist bound gets no global
  // stage (an over-parametrized structure). nullopt: no bar, the full search.
  std::optional<double> cost_to_beat;
  // A model of a structure nested in this one (no more poles or zeros, a relative degree no larger: select_order
  // passes the best such fit so far). A higher structure can do whatever a nested one does, so when this
  // structure's fit at its start delay costs more than that model embedded here (its poles and zeros, times one
  // cancelling pole-zero pair per extra zero and a fast real pole, at most a third of the Nyquist frequency, per
  // other extra pole), the fit is a poor basin and is refined from the embedded model instead (issue 25: with the
  // bar above, --orders 1:8 left 3 poles at -4853 % where 2 poles fit 98.86 %). nullopt or not nested: unused.
  std::optional<lti::TransferFunction> nested_start;
  bool estimate_initial_state = false;
  // When estimate_initial_state is false: estimate it anyway when BIC says the log does not start at
  // rest (initial_state_note in the result says what was decided and why).
  bool auto_initial_state = false;
  bool estimate_output_level = false;  // y_level: the output's level is a parameter
  bool estimate_input_level = false;   // u_level: the rest input before the record (dropped with x0)
  bool allow_global = true;            // false: never run the NLopt global stage
  // K poles fixed at s = 0 (0..kMaxIntegrators, < poles; poles counts them): den = s^K A_rest(s), only A_rest
  // fitted (and required stable). theta then holds a_{n-1} .. a_K (oe_model.hpp).
  int integrators = 0;
  int max_iterations = 100;  // Ceres iterations per refinement, >= 1

  // nullopt when usable, else a one-line message naming the bad option.
  std::optional<std::string> validate() const;
};

// One row of the cost-vs-delay table.
struct DelayCost {
  int delay_samples = 0;
  double cost = 0.0;      // SSR / 2
  bool refitted = false;  // true: the refitted model's cost; false: the chosen model moved there
};

struct FitResult {
  lti::TransferFunction tf;  // den monic (with integrators its K lowest coefficients exactly 0), num of length zeros+1
  int delay_samples = 0;
  double input_delay_s = 0.0;          // delay_samples * sample_time_s
  std::vector<std::string> names;      // one per theta entry: "b1", "b0", "a1", "a0", "x0_1", ...
  Eigen::VectorXd theta;               // [b_m..b_0, a_{n-1}..a_0, (x0)]
  Eigen::VectorXd std{};               // +-1 sigma per theta entry (sqrt of the covariance diagonal)
  Eigen::MatrixXd covariance{};        // sigma^2 (J^T J)^-1
  double noise_std = 0.0;              // sigma = sqrt(SSR / (N - p))
  Eigen::VectorXd y_sim;               // the model's simulated output on the data (same length as y)
  double cost = 0.0;                   // SSR / 2 (Ceres convention)
  int iterations = 0;                  // Ceres iterations of the refinement that produced the result
  bool converged = false;              // Ceres reported convergence (not a hit iteration limit)
  std::string method;                  // "srivc+oe(ceres)" or "nlopt-global+oe(ceres)": the winning path
  bool global_ran = false;             // the NLopt stage ran (it may have lost to the local path)
  std::string global_reason;           // why it ran ("lightly damped poles (zeta 0.12)", ...), else empty
  double fit_percent = 0.0;            // 100 (1 - |y - y_sim| / |y - mean(y)|), as MATLAB's compare
  std::vector<DelayCost> delay_costs;  // delay searched: one row per delay, ascending; else empty
  // The cost of FitOptions::nested_start embedded in this structure, at the start delay (when given and nested):
  // a model this structure holds, so a converged fit costs no more (unless the delay search moved it).
  std::optional<double> nested_start_cost;
  std::string delay_note;  // the search found a delay > 0: whether the data show it (else empty)
  bool initial_state_estimated = false;
  std::string initial_state_note;     // the automatic decision and its reason (empty when forced)
  OeStructure structure;              // what theta holds: poles, zeros, delay, x0 and levels
  std::vector<std::string> warnings;  // e.g. delay at the search edge, start stabilized, singular covariance
};

// Errors: kInvalidOptions (options.validate() failed), kTooFewSamples (N < 10 p or N <= p + delay
// range), kNotExcited (u is zero or constant), kDidNotConverge (no stable model from any start),
// kNumerical. The data must be a checked Dataset (finite, equal lengths, sample_time_s > 0;
// asserted).
Result<FitResult> fit_transfer_function(const Dataset& data, const FitOptions& options);

}  // namespace sea::identify
