#include "sea/lti/discretize.hpp"

#include <cassert>
#include <cmath>

#include "sea/lti/realization.hpp"

namespace sea::lti {

Eigen::MatrixXd expm(const Eigen::MatrixXd& m) {
  assert(m.rows() == m.cols());
  const Eigen::Index n = m.rows();
  if (n == 0) {
    return m;
  }
  // Scaling and squaring with the [13/13] Pade approximant (Higham, SIAM J. Matrix Anal. Appl.
  // 26(4), 2005): scale so ||A/2^s||_1 <= theta_13, where that approximant is accurate to unit
  // roundoff.
  constexpr double kTheta13 = 5.371920351148152;
  constexpr double kB[] = {64764752532480000.0,
                           32382376266240000.0,
                           7771770303897600.0,
                           1187353796428800.0,
                           129060195264000.0,
                           10559470521600.0,
                           670442572800.0,
                           33522128640.0,
                           1323241920.0,
                           40840800.0,
                           960960.0,
                           16380.0,
                           182.0,
                           1.0};
  const double norm1 = m.cwiseAbs().colwise().sum().maxCoeff();
  int squarings = 0;
  if (norm1 > kTheta13) {
    squarings = static_cast<int>(std::ceil(std::log2(norm1 / kTheta13)));
  }
  const Eigen::MatrixXd a = m / std::ldexp(1.0, squarings);
  const Eigen::MatrixXd id = Eigen::MatrixXd::Identity(n, n);
  const Eigen::MatrixXd a2 = a * a;
  const Eigen::MatrixXd a4 = a2 * a2;
  const Eigen::MatrixXd a6 = a4 * a2;
  const Eigen::MatrixXd u_inner =
      a6 * (kB[13] * a6 + kB[11] * a4 + kB[9] * a2) + kB[7] * a6 + kB[5] * a4 + kB[3] * a2 + kB[1] * id;
  const Eigen::MatrixXd u = a * u_inner;
  const Eigen::MatrixXd v =
      a6 * (kB[12] * a6 + kB[10] * a4 + kB[8] * a2) + kB[6] * a6 + kB[4] * a4 + kB[2] * a2 + kB[0] * id;
  Eigen::MatrixXd r = (v - u).partialPivLu().solve(v + u);
  for (int i = 0; i < squarings; ++i) {
    r = r * r;
  }
  return r;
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
