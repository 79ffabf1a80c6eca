#include "sea/lti/discretize.hpp"

#include <cassert>
#include <unsupported/Eigen/MatrixFunctions>

#include "sea/lti/realization.hpp"

namespace sea::lti {

Eigen::MatrixXd expm(const Eigen::MatrixXd& m) {
  assert(m.rows() == m.cols());
  if (m.rows() == 0) return m;
  return m.exp();
}

DiscreteStateSpace c2d_zoh(const StateSpace& sys, double sample_time_s) {
  assert(sample_time_s > 0.0);
  const Eigen::Index n = sys.A.rows();
  const Eigen::Index m = sys.B.cols();
  assert(sys.A.cols() == n && sys.B.rows() == n);
  Eigen::MatrixXd aug = Eigen::MatrixXd::Zero(n + m, n + m);
  aug.topLeftCorner(n, n) = sys.A * sample_time_s;
  aug.topRightCorner(n, m) = sys.B * sample_time_s;
  const Eigen::MatrixXd e = expm(aug);
  return DiscreteStateSpace{e.topLeftCorner(n, n), e.topRightCorner(n, m), sys.C, sys.D, sample_time_s};
}

DiscreteStateSpace c2d_zoh(const TransferFunction& g, double sample_time_s) {
  return c2d_zoh(controllable_canonical(g), sample_time_s);
}

DiscreteStateSpace c2d_tustin(const StateSpace& sys, double sample_time_s) {
  assert(sample_time_s > 0.0);
  const Eigen::Index n = sys.A.rows();
  const Eigen::MatrixXd id = Eigen::MatrixXd::Identity(n, n);
  const double h = 0.5 * sample_time_s;
  // With M = (I - A T/2)^-1: Ad = M (I + A T/2), Bd = M B T, Cd = C M, Dd = D + C M B T/2. Its
  // transfer function is exactly G((2/T)(z - 1)/(z + 1)).
  const Eigen::PartialPivLU<Eigen::MatrixXd> lu(id - h * sys.A);
  const Eigen::MatrixXd ad = lu.solve(id + h * sys.A);
  const Eigen::MatrixXd mb = lu.solve(sys.B);
  // C M = (M^T C^T)^T.
  const Eigen::MatrixXd cm = (id - h * sys.A).transpose().partialPivLu().solve(sys.C.transpose()).transpose();
  return DiscreteStateSpace{ad, mb * sample_time_s, cm, sys.D + sys.C * mb * h, sample_time_s};
}

}  // namespace sea::lti
