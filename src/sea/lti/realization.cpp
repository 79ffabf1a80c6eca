#include "sea/lti/realization.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>
#include <vector>

namespace sea::lti {
namespace {

// C (sI - A)^-1 B + D as num(s) / den(s) with den(s) = det(sI - A), for A n x n, B n x 1, C 1 x n.
// den comes from the eigenvalues of A. num comes from the Markov parameters h_0 = D, h_k = C
// A^(k-1) B: G(s) = sum_k h_k s^-k, so num = den * G gives num_j = sum_{i<=j} den_i h_{j-i}, j =
// 0..n. Unlike the classic poly(A - B C) - poly(A) (MATLAB's ss2tf), this never subtracts two O(1)
// polynomials to get a small one, so the tiny numerator of a fast-sampled ZOH model (~b0 T^2) keeps
// its relative accuracy.
TransferFunction siso_transfer_function(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b, const Eigen::MatrixXd& c,
                                        const Eigen::MatrixXd& d) {
  assert(a.rows() == a.cols() && b.cols() == 1 && c.rows() == 1 && b.rows() == a.rows() && c.cols() == a.rows() &&
         d.rows() == 1 && d.cols() == 1);
  const Eigen::Index n = a.rows();
  const double d0 = d(0, 0);
  if (n == 0) {
    return TransferFunction{Eigen::VectorXd::Constant(1, d0), Eigen::VectorXd::Ones(1)};
  }
  Eigen::EigenSolver<Eigen::MatrixXd> eig(a, false);
  const Eigen::VectorXd den = poly_from_roots(eig.eigenvalues());
  // std::vector, not Eigen: GCC 12 reports a false null dereference on freshly sized VectorXd here.
  const auto len = static_cast<size_t>(n + 1);
  std::vector<double> h;
  h.reserve(len);
  h.push_back(d0);
  Eigen::VectorXd v = b.col(0);
  for (size_t k = 1; k < len; ++k) {
    h.push_back(c.row(0).dot(v));
    v = a * v;
  }
  Eigen::VectorXd num(n + 1);
  std::vector<double> scale;
  scale.reserve(len);
  for (size_t j = 0; j < len; ++j) {
    double sum = 0.0;
    double abs_sum = 0.0;
    for (size_t i = 0; i <= j; ++i) {
      const double term = den(static_cast<Eigen::Index>(i)) * h[j - i];
      sum += term;
      abs_sum += std::abs(term);
    }
    num(static_cast<Eigen::Index>(j)) = sum;
    scale.push_back(abs_sum);
  }
  // A leading coefficient at the rounding level of its own sum is a structural zero (the relative
  // degree of a realization in non-canonical coordinates); 64 ulps of the summed magnitudes.
  constexpr double kRoundingLevel = 64.0 * std::numeric_limits<double>::epsilon();
  Eigen::Index lead = 0;
  while (lead < n && std::abs(num(lead)) <= kRoundingLevel * scale[static_cast<size_t>(lead)]) {
    ++lead;
  }
  return TransferFunction{num.tail(n + 1 - lead), den};
}

}  // namespace

StateSpace controllable_canonical(const TransferFunction& g) {
  assert(g.den.size() > 0 && g.den(0) != 0.0);
  const TransferFunction h = g.normalized();
  const Eigen::Index n = h.den.size() - 1;
  assert(h.num.size() <= n + 1);
  Eigen::VectorXd num = Eigen::VectorXd::Zero(n + 1);
  num.tail(h.num.size()) = h.num;
  const double d = num(0);                                 // non-zero only for a biproper G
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
