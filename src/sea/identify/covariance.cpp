#include "sea/identify/covariance.hpp"

#include <cmath>
#include <string>

namespace sea::identify {

Result<ParameterCovariance> parameter_covariance(const Eigen::MatrixXd& jtj, double ssr,
                                                 Eigen::Index num_samples) {
  const Eigen::Index p = jtj.rows();
  if (num_samples <= p) {
    return fail(ErrorCode::kTooFewSamples, "covariance: " + std::to_string(num_samples) +
                                               " samples for " + std::to_string(p) +
                                               " parameters (need more samples than parameters)");
  }
  if (!jtj.allFinite() || !std::isfinite(ssr)) {
    return fail(ErrorCode::kNumerical, "covariance: the Jacobian is not finite");
  }
  Eigen::VectorXd scale(p);
  for (Eigen::Index i = 0; i < p; ++i) {
    const double d = jtj(i, i);
    if (!(d > 0.0)) {
      return fail(ErrorCode::kNumerical, "covariance: parameter " + std::to_string(i) +
                                             " does not affect the output (zero Jacobian column)");
    }
    scale(i) = 1.0 / std::sqrt(d);
  }
  const Eigen::MatrixXd scaled = scale.asDiagonal() * jtj * scale.asDiagonal();
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(scaled);
  if (eig.info() != Eigen::Success) {
    return fail(ErrorCode::kNumerical, "covariance: eigen decomposition of J^T J failed");
  }
  const double lmax = eig.eigenvalues().maxCoeff();
  const double lmin = eig.eigenvalues().minCoeff();
  const double rcond = lmax > 0.0 ? lmin / lmax : 0.0;
  if (!(rcond > 1e-12)) {
    return fail(ErrorCode::kNumerical, "covariance: J^T J is singular (reciprocal condition " +
                                           std::to_string(rcond) +
                                           "): the data do not determine every parameter");
  }
  const Eigen::MatrixXd inv_scaled = eig.eigenvectors() *
                                     eig.eigenvalues().cwiseInverse().asDiagonal() *
                                     eig.eigenvectors().transpose();
  const double sigma2 = ssr / static_cast<double>(num_samples - p);
  ParameterCovariance out;
  out.covariance = sigma2 * (scale.asDiagonal() * inv_scaled * scale.asDiagonal());
  out.covariance = 0.5 * (out.covariance + out.covariance.transpose());
  out.std = out.covariance.diagonal().cwiseMax(0.0).cwiseSqrt();
  out.noise_std = std::sqrt(sigma2);
  out.reciprocal_condition = rcond;
  return out;
}

}  // namespace sea::identify
