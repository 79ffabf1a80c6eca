// The parameter covariance of a least-squares fit: cov = sigma^2 (J^T J)^-1 with sigma^2 = SSR / (N
// - p), J the Jacobian of the simulated output with respect to theta at the optimum (oe_model.hpp).
// This is the asymptotic (Cramer-Rao) covariance for white Gaussian output noise; it says nothing
// about model-structure error, and coloured noise makes it optimistic (residual_tests.hpp tells
// whether the noise is white). J^T J is inverted through its Jacobi-scaled form (unit diagonal) so
// parameters of very different size do not spoil the condition number; a near-singular J^T J
// (reciprocal condition below 1e-12) is reported as not identifiable rather than inverted into
// nonsense.
#pragma once

#include <Eigen/Dense>

#include "sea/identify/error.hpp"

namespace sea::identify {

struct ParameterCovariance {
  Eigen::MatrixXd covariance;         // p x p
  Eigen::VectorXd std;                // sqrt(diag)
  double noise_std = 0.0;             // sigma
  double reciprocal_condition = 0.0;  // of the scaled J^T J (1 = orthogonal directions)
};

// jtj: J^T J (p x p), ssr: the sum of squared residuals, num_samples: N (> p).
// Errors: kTooFewSamples (N <= p), kNumerical (J^T J not finite or singular: some parameter is not
// determined by the data; the message gives the reciprocal condition number).
Result<ParameterCovariance> parameter_covariance(const Eigen::MatrixXd& jtj, double ssr, Eigen::Index num_samples);

// The covariance under coloured residuals, the sandwich (Huber-White / Newey-West) form
//   cov = (J^T J)^-1 (sum_{|l| <= L} w_l c_e(l) sum_k J_k J_{k+l}^T) (J^T J)^-1,
// c_e(l) the residual autocovariance (mean removed, divided by N) and w_l = 1 - |l| / (L + 1) the
// Bartlett window, which keeps the middle matrix positive semi-definite. For white residuals it
// reduces to sigma^2 (J^T J)^-1; for coloured ones it is the asymptotic covariance of the
// output-error estimate, which sigma^2 (J^T J)^-1 understates. jac: N x p (J_k its rows), e: the N
// residuals, lags: L >= 0. Errors: those of parameter_covariance (it checks J^T J the same way).
Result<ParameterCovariance> sandwich_covariance(const Eigen::MatrixXd& jac, const Eigen::VectorXd& e, int lags);

// The covariance of theta = f(phi) from phi's by the delta method: T C T^T with T = d theta / d phi
// (p x p); std follows, noise_std and reciprocal_condition (of phi's J^T J) stay.
ParameterCovariance map_covariance(ParameterCovariance c, const Eigen::MatrixXd& t);

// A lag window for sandwich_covariance(): twice the lag at which the residual autocorrelation first
// falls inside +-bound, within [max_lag, 200] (the correlation length of the residuals, generously).
int sandwich_lags(const Eigen::VectorXd& e, double bound, int max_lag);

}  // namespace sea::identify
