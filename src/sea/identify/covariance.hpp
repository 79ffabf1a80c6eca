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
Result<ParameterCovariance> parameter_covariance(const Eigen::MatrixXd& jtj, double ssr,
                                                 Eigen::Index num_samples);

}  // namespace sea::identify
