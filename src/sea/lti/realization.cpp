#include "sea/lti/realization.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>

namespace sea::lti {
namespace {

// num(s) of C (sI - A)^-1 B + D over den(s) = det(sI - A), for any A, B (n x 1), C (1 x n), D (1 x 1).
TransferFunction siso_transfer_function(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b,
                                        const Eigen::MatrixXd& c, const Eigen::MatrixXd& d) {
  assert(a.rows() == a.cols() && b.cols() == 1 && c.rows() == 1 && b.rows() == a.rows() &&
         c.cols() == a.rows() && d.rows() == 1 && d.cols() == 1);
  const Eigen::Index n = a.rows();
  const double d0 = d(0, 0);
  if (n == 0) {
    return TransferFunction{Eigen::VectorXd::Constant(1, d0), Eigen::VectorXd::Ones(1)};
  }
  Eigen::EigenSolver<Eigen::MatrixXd> eig_a(a, false);
  Eigen::EigenSolver<Eigen::MatrixXd> eig_abc(a - b * c, false);
  const Eigen::VectorXd den = poly_from_roots(eig_a.eigenvalues());
  const Eigen::VectorXd p2 = poly_from_roots(eig_abc.eigenvalues());
  // Matrix determinant lemma: det(sI - A + B C) = det(sI - A) (1 + C (sI - A)^-1 B).
  Eigen::VectorXd strict = (p2 - den).tail(n);  // leading terms cancel exactly (both monic)
  // Leading coefficients at the rounding level of the subtraction are zeros of an exact computation.
  Eigen::Index lead = 0;
  while (lead < n - 1) {
    const Eigen::Index k = lead + 1;  // index into den / p2
    const double scale = std::max({std::abs(den(k)), std::abs(p2(k)), 1e-300});
    if (std::abs(strict(lead)) > 1e-10 * scale) {
      break;
    }
    ++lead;
  }
  Eigen::VectorXd num;
  if (d0 != 0.0) {
    num = d0 * den;
    num.tail(n) += strict;
  } else {
    num = strict.tail(n - lead);
  }
  return TransferFunction{num, den};
}

}  // namespace

StateSpace controllable_canonical(const TransferFunction& g) {
  assert(g.den.size() > 0 && g.den(0) != 0.0);
  const TransferFunction h = g.normalized();
  const Eigen::Index n = h.den.size() - 1;
  assert(h.num.size() <= n + 1);
  Eigen::VectorXd num = Eigen::VectorXd::Zero(n + 1);
  num.tail(h.num.size()) = h.num;
  const double d = num(0);  // non-zero only for a biproper G
  const Eigen::VectorXd rest = (num - d * h.den).tail(n);  // strictly proper remainder, descending

  StateSpace sys;
  sys.A = Eigen::MatrixXd::Zero(n, n);
  sys.B = Eigen::MatrixXd::Zero(n, 1);
  sys.C = Eigen::MatrixXd::Zero(1, n);
  sys.D = Eigen::MatrixXd::Constant(1, 1, d);
  if (n == 0) {
    return sys;
  }
  if (n > 1) {
    sys.A.topRightCorner(n - 1, n - 1).setIdentity();
  }
  for (Eigen::Index i = 0; i < n; ++i) {
    // Column i multiplies x1^(i): the coefficient of s^i.
    sys.A(n - 1, i) = -h.den(n - i);
    sys.C(0, i) = rest(n - 1 - i);
  }
  sys.B(n - 1, 0) = 1.0;
  return sys;
}

TransferFunction to_transfer_function(const StateSpace& sys) {
  return siso_transfer_function(sys.A, sys.B, sys.C, sys.D);
}

TransferFunction to_transfer_function(const DiscreteStateSpace& sys) {
  return siso_transfer_function(sys.A, sys.B, sys.C, sys.D);
}

}  // namespace sea::lti
