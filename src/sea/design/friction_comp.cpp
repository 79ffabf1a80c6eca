#include "sea/design/friction_comp.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

namespace sea::design {
namespace {

// P = F P F' + g g' (F stable) by doubling: P_{k+1} = P_k + F_k P_k F_k', F_{k+1} = F_k^2; quadratic
// convergence, 2^60 samples of the series after 60 steps.
Eigen::MatrixXd lyapunov(Eigen::MatrixXd f, const Eigen::VectorXd& g) {
  Eigen::MatrixXd p = g * g.transpose();
  for (int i = 0; i < 60; ++i) {
    const Eigen::MatrixXd next = p + f * p * f.transpose();
    const double change = (next - p).norm();
    p = next;
    f = f * f;
    if (change <= 1e-15 * p.norm()) break;
  }
  return p;
}

}  // namespace

bool compensates(FrictionCompensation mode, const plant::FrictionLaw& friction) {
  const bool has = friction.coulomb_positive > 0.0 || friction.coulomb_negative > 0.0;
  return mode == FrictionCompensation::kOn || (mode == FrictionCompensation::kAuto && has);
}

double velocity_noise_std(const device::ControllerParams& p, double measurement_var) {
  const int n = p.order;
  if (n < 2 || n > device::kMaxOrder || !(measurement_var > 0.0)) return 0.0;
  const double c0 = std::fabs(static_cast<double>(p.c[0]));
  if (p.estimator == device::Estimator::kFilteredDerivative) {
    // |c0| x2 = |(1 - q) (y_k - y_{k-1}) fs + q |c0| x2_{k-1}|: white noise through (1 - q) fs (1 - z^-1) / (1 - q
    // z^-1), whose impulse response has sum h^2 = (1 - q)^2 fs^2 2 / (1 + q).
    const double q = static_cast<double>(p.deriv_pole);
    const double fs = static_cast<double>(p.sample_rate_hz);
    return std::sqrt(measurement_var * 2.0 / (1.0 + q)) * (1.0 - q) * fs;
  }
  if (p.estimator != device::Estimator::kObserver && p.estimator != device::Estimator::kKalmanEso) return 0.0;
  // Current estimator, error e = z - zhat: e+ = (I - L c) A e - L w (w the noise on y); the ESO with the state d.
  const bool eso = p.estimator == device::Estimator::kKalmanEso;
  const int na = eso ? n + 1 : n;
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(na, na);
  Eigen::RowVectorXd c = Eigen::RowVectorXd::Zero(na);
  Eigen::VectorXd l = Eigen::VectorXd::Zero(na);
  for (int i = 0; i < n; ++i) {
    const auto ii = static_cast<size_t>(i);
    for (int j = 0; j < n; ++j) a(i, j) = static_cast<double>(p.a_d[ii][static_cast<size_t>(j)]);
    if (eso) a(i, n) = static_cast<double>(p.b_d[ii]);
    c(i) = static_cast<double>(p.c[ii]);
    l(i) = static_cast<double>(p.observer_l[ii]);
  }
  if (eso) {
    a(n, n) = 1.0;
    l(n) = static_cast<double>(p.eso_l_d);
  }
  Eigen::MatrixXd ilc = -l * c;  // evaluated first: Eigen's lazy (I - l c) a trips -Wnull-dereference
  ilc.diagonal().array() += 1.0;
  const Eigen::MatrixXd f = ilc * a;
  if (!(f.eigenvalues().cwiseAbs().maxCoeff() < 1.0)) return 0.0;  // validate() refuses it anyway
  const Eigen::MatrixXd cov = lyapunov(f, l * std::sqrt(measurement_var));
  return c0 * std::sqrt(std::max(0.0, cov(1, 1)));
}

device::ControllerParams with_friction_compensation(device::ControllerParams p, const plant::FrictionLaw& friction,
                                                    double measurement_var) {
  p.coulomb_positive = static_cast<float>(friction.coulomb_positive);
  p.coulomb_negative = static_cast<float>(friction.coulomb_negative);
  p.friction_band = static_cast<float>(kFrictionBandSigmas * velocity_noise_std(p, measurement_var));
  return p;
}

}  // namespace sea::design
