#include "sea/identify/covariance.hpp"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

namespace sea::identify {

Result<ParameterCovariance> parameter_covariance(const Eigen::MatrixXd& jtj, double ssr, Eigen::Index num_samples) {
  const Eigen::Index p = jtj.rows();
  if (num_samples <= p) {
    return fail(ErrorCode::kTooFewSamples, "covariance: " + std::to_string(num_samples) + " samples for " +
                                               std::to_string(p) + " parameters (need more samples than parameters)");
  }
  if (!jtj.allFinite() || !std::isfinite(ssr)) {
    return fail(ErrorCode::kNumerical, "covariance: the Jacobian is not finite");
  }
  Eigen::VectorXd scale(p);
  for (Eigen::Index i = 0; i < p; ++i) {
    const double d = jtj(i, i);
    if (!(d > 0.0)) {
      return fail(ErrorCode::kNumerical,
                  "covariance: parameter " + std::to_string(i) + " does not affect the output (zero Jacobian column)");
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
    return fail(ErrorCode::kNumerical, "covariance: J^T J is singular (reciprocal condition " + std::to_string(rcond) +
                                           "): the data do not determine every parameter");
  }
  const Eigen::MatrixXd inv_scaled =
      eig.eigenvectors() * eig.eigenvalues().cwiseInverse().asDiagonal() * eig.eigenvectors().transpose();
  const double sigma2 = ssr / static_cast<double>(num_samples - p);
  ParameterCovariance out;
  out.covariance = sigma2 * (scale.asDiagonal() * inv_scaled * scale.asDiagonal());
  out.covariance = 0.5 * (out.covariance + out.covariance.transpose());
  out.std = out.covariance.diagonal().cwiseMax(0.0).cwiseSqrt();
  out.noise_std = std::sqrt(sigma2);
  out.reciprocal_condition = rcond;
  return out;
}

ParameterCovariance map_covariance(ParameterCovariance c, const Eigen::MatrixXd& t) {
  c.covariance = t * c.covariance * t.transpose();
  c.covariance = 0.5 * (c.covariance + c.covariance.transpose());
  c.std = c.covariance.diagonal().cwiseMax(0.0).cwiseSqrt();
  return c;
}

Result<ParameterCovariance> sandwich_covariance(const Eigen::MatrixXd& jac, const Eigen::VectorXd& e, int lags) {
  const Eigen::Index n = jac.rows();
  const Eigen::Index p = jac.cols();
  const Eigen::MatrixXd jtj = jac.transpose() * jac;
  const Eigen::VectorXd ec = e.array() - e.mean();
  auto white = parameter_covariance(jtj, ec.squaredNorm(), n);
  if (!white) return white;
  const Eigen::Index l_max = std::min<Eigen::Index>(lags, n - 1);
  // middle = J^T S J with S the Toeplitz matrix of w_l c_e(l): each column of J filtered by that
  // symmetric kernel (O(N p L), not the O(N p^2 L) of the lagged products).
  const double k0 = ec.squaredNorm() / static_cast<double>(n);
  Eigen::MatrixXd sj = jac;
  sj *= k0;
  for (Eigen::Index l = 1; l <= l_max; ++l) {
    const double c = ec.head(n - l).dot(ec.tail(n - l)) / static_cast<double>(n);
    const double k = (1.0 - static_cast<double>(l) / static_cast<double>(l_max + 1)) * c;
    sj.topRows(n - l) += k * jac.bottomRows(n - l);
    sj.bottomRows(n - l) += k * jac.topRows(n - l);
  }
  const Eigen::MatrixXd middle = jac.transpose() * sj;
  // (J^T J)^-1 from the white-noise result: cov_white / sigma^2 with sigma^2 = SSR / (N - p).
  const double sigma2 = white->noise_std * white->noise_std;
  const Eigen::MatrixXd inv = white->covariance / sigma2;
  ParameterCovariance out = *white;
  // The white-noise formula's N / (N - p) small-sample correction, kept for consistency.
  const double dof = static_cast<double>(n) / static_cast<double>(n - p);
  out.covariance = dof * inv * middle * inv;
  out.covariance = 0.5 * (out.covariance + out.covariance.transpose());
  out.std = out.covariance.diagonal().cwiseMax(0.0).cwiseSqrt();
  return out;
}

int sandwich_lags(const Eigen::VectorXd& e, double bound, int max_lag) {
  const Eigen::Index n = e.size();
  const Eigen::VectorXd ec = e.array() - e.mean();
  const double c0 = ec.squaredNorm();
  constexpr int kMaxLags = 200;
  if (!(c0 > 0.0)) return max_lag;
  int first_inside = kMaxLags;
  for (int l = 1; l < kMaxLags && l < n; ++l) {
    const double r = ec.head(n - l).dot(ec.tail(n - l)) / c0;
    if (std::abs(r) < bound) {
      first_inside = l;
      break;
    }
  }
  return std::clamp(2 * first_inside, max_lag, kMaxLags);
}

}  // namespace sea::identify
