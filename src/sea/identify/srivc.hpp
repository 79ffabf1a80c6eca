// Consistent initial estimates of a continuous-time B(s)/A(s) from sampled data, for the
// output-error fit. srivc(): the simplified refined instrumental-variable method for
// continuous-time models (SRIVC, Young and Jakeman 1980; Garnier et al.). Both signals are passed
// through the state-variable filter 1/A_f(s), which yields their time derivatives up to order n
// without differentiating noise; the equation A(s) y = B(s) u holds exactly for the filtered
// signals, so a linear regression gives theta. The first pass uses A_f = (s + lambda)^n (a
// state-variable-filter least squares); each later pass uses the current A(s) as the filter and the
// noise-free output of the current model as the instrument, which removes the noise bias of least
// squares (consistent for white or coloured output noise) and, with the filter matching A,
// approaches the optimal IV estimate. Filters are discretized exactly: the input is held (ZOH,
// which it is), measured/simulated outputs are interpolated linearly between samples (first-order
// hold, error O((w T)^2)). Not used: ARX in discrete time mapped to continuous time (biased at fast
// sampling). estimate_delay_svf(): the integer input delay with the smallest state-variable-filter
// least-squares residual, every delay in 0..max scored on the same filtered data: a cheap candidate
// that fit.cpp then confirms with output-error fits at the neighbouring delays.
#pragma once

#include <Eigen/Dense>

#include "sea/identify/dataset.hpp"
#include "sea/identify/error.hpp"
#include "sea/lti/transfer_function.hpp"

namespace sea::identify {

struct SrivcOptions {
  int max_iterations = 8;            // IV passes after the least-squares pass
  double tolerance = 1e-7;           // stop when the relative change of theta is below this
  double filter_cutoff_rad_s = 0.0;  // lambda of the first filter; 0: from the input's RMS frequency
};

struct SrivcResult {
  lti::TransferFunction tf;  // den monic, stable (see stabilized)
  int iterations = 0;        // IV passes run
  bool converged = false;
  bool stabilized = false;  // an estimate had unstable poles and was mirrored into the left half plane
  double filter_cutoff_rad_s = 0.0;
};

// Errors: kTooFewSamples (fewer than 10 * (n + m + 1) samples after the delay), kNotExcited (u
// zero), kNumerical (the normal/IV equations are singular: the input does not excite n + m + 1
// parameters).
Result<SrivcResult> srivc(const Dataset& data, int poles, int zeros, int delay_samples,
                          const SrivcOptions& options = {});

// The data with the input integrated `integrators` times (exactly at the samples for a held input: ui[k] = ui[k-1] +
// T u[k-1], ui[0] = 0): B(s) / (s^K A_rest(s)) driven by u is B / A_rest driven by ui, up to the hold of ui.
Dataset integrated_input(const Dataset& data, int integrators);

// srivc() for a den s^K A_rest(s) (K = integrators < poles): A_rest and B fitted on the K times integrated input
// (integrated_input(); the error of holding the integrated input, O(w T), is what the output-error fit then
// removes), the result's den multiplied by s^K. zeros < poles - K there (clamped). K = 0: srivc() itself.
Result<SrivcResult> srivc_with_integrators(const Dataset& data, int poles, int zeros, int integrators,
                                           int delay_samples, const SrivcOptions& options = {});

// Errors as srivc().
Result<int> estimate_delay_svf(const Dataset& data, int poles, int zeros, int max_delay_samples,
                               double filter_cutoff_rad_s = 0.0);

// The state-variable filter: column i of the result is s^i / A(s) applied to w (i = 0..n), A monic
// and stable, zero initial state, w held (zoh = true) or linearly interpolated between samples.
Eigen::MatrixXd state_variable_filter(const Eigen::VectorXd& w, const Eigen::VectorXd& den_monic, double sample_time_s,
                                      bool zoh);

// The default lambda: the RMS angular frequency of u (from its sample differences), clamped to
// [20 pi / (N T), 0.2 pi / T].
double default_filter_cutoff_rad_s(const Dataset& data);

}  // namespace sea::identify
