#include "sea/lti/discretize.hpp"

#include <cassert>
#include <cmath>
#include <unsupported/Eigen/MatrixFunctions>

#include "sea/lti/realization.hpp"

namespace sea::lti {

Eigen::MatrixXd expm(const Eigen::MatrixXd& m) {
  assert(m.rows() == m.cols());
  if (m.rows() == 0) return m;
  return m.exp();
}

Eigen::VectorXd balancing_scaling(const Eigen::MatrixXd& m) {
  assert(m.rows() == m.cols());
  const Eigen::Index n = m.rows();
  Eigen::VectorXd d = Eigen::VectorXd::Ones(n);
  if (!m.allFinite()) return d;
  Eigen::MatrixXd b = m;
  for (int sweep = 0; sweep < 32; ++sweep) {
    bool changed = false;
    for (Eigen::Index i = 0; i < n; ++i) {
      const double c = b.col(i).cwiseAbs().sum() - std::abs(b(i, i));
      const double r = b.row(i).cwiseAbs().sum() - std::abs(b(i, i));
      if (c == 0.0 || r == 0.0) continue;
      double f = 1.0;
      double cc = c, rr = r;
      while (cc < rr / 2.0) {
        cc *= 2.0;
        rr /= 2.0;
        f *= 2.0;
      }
      while (cc >= rr * 2.0) {
        cc /= 2.0;
        rr *= 2.0;
        f /= 2.0;
      }
      if ((cc + rr) < 0.95 * (c + r)) {
        d(i) *= f;
        b.col(i) *= f;
        b.row(i) /= f;
        changed = true;
      }
    }
    if (!changed) break;
  }
  return d;
}

Eigen::MatrixXd expm_balanced(const Eigen::MatrixXd& m) {
  const Eigen::VectorXd d = balancing_scaling(m);
  const Eigen::VectorXd inv = d.cwiseInverse();
  // D^-1 m D, exp of it, then D exp D^-1.
  const Eigen::MatrixXd b = inv.asDiagonal() * m * d.asDiagonal();
  return d.asDiagonal() * expm(b) * inv.asDiagonal();
}

StateSpace balanced_realization(const StateSpace& sys) {
  const Eigen::VectorXd d = balancing_scaling(sys.A);
  const Eigen::VectorXd inv = d.cwiseInverse();
  return StateSpace{inv.asDiagonal() * sys.A * d.asDiagonal(), inv.asDiagonal() * sys.B, sys.C * d.asDiagonal(), sys.D};
}

DiscreteStateSpace c2d_zoh(const StateSpace& sys, double sample_time_s) {
  assert(sample_time_s > 0.0);
  const Eigen::Index n = sys.A.rows();
  const Eigen::Index m = sys.B.cols();
  assert(sys.A.cols() == n && sys.B.rows() == n);
  Eigen::MatrixXd aug = Eigen::MatrixXd::Zero(n + m, n + m);
  aug.topLeftCorner(n, n) = sys.A * sample_time_s;
  aug.topRightCorner(n, m) = sys.B * sample_time_s;
  const Eigen::MatrixXd e = expm_balanced(aug);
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
