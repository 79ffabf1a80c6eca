#include "sea/lti/simulate.hpp"

#include <cassert>

#include "sea/lti/discretize.hpp"
#include "sea/lti/realization.hpp"

namespace sea::lti {

Eigen::VectorXd simulate(const DiscreteStateSpace& sys, const Eigen::VectorXd& u, const Eigen::VectorXd& x0) {
  const Eigen::Index n = sys.A.rows();
  assert(sys.B.cols() == 1 && sys.C.rows() == 1 && sys.D.rows() == 1 && sys.D.cols() == 1);
  assert(x0.size() == 0 || x0.size() == n);
  Eigen::VectorXd x = x0.size() == 0 ? Eigen::VectorXd::Zero(n) : x0;
  Eigen::VectorXd y(u.size());
  const Eigen::VectorXd b = sys.B.col(0);
  const Eigen::RowVectorXd c = sys.C.row(0);
  const double d = sys.D(0, 0);
  Eigen::VectorXd next(n);
  for (Eigen::Index k = 0; k < u.size(); ++k) {
    y(k) = c.dot(x) + d * u(k);
    next.noalias() = sys.A * x;
    next += b * u(k);
    x.swap(next);
  }
  return y;
}

Eigen::VectorXd simulate_zoh(const TransferFunction& g, const Eigen::VectorXd& u, double sample_time_s,
                             int input_delay_samples) {
  assert(input_delay_samples >= 0);
  Eigen::VectorXd shifted = Eigen::VectorXd::Zero(u.size());
  const Eigen::Index delay = input_delay_samples;
  if (delay < u.size()) {
    shifted.tail(u.size() - delay) = u.head(u.size() - delay);
  }
  // In balanced coordinates: the companion form of a high-order G has states and entries that span
  // many decades (an 8-pole plant with modes up to 30 Hz: 1e20), which the simulation does not survive.
  return simulate(c2d_zoh(balanced_realization(controllable_canonical(g)), sample_time_s), shifted);
}

}  // namespace sea::lti
