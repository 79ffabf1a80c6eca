#include "sea/lti/polynomial.hpp"

#include <algorithm>
#include <cmath>

namespace sea::lti {

std::complex<double> poly_eval(const Eigen::VectorXd& p, std::complex<double> s) {
  std::complex<double> acc = 0.0;
  for (Eigen::Index i = 0; i < p.size(); ++i) {
    acc = acc * s + p(i);
  }
  return acc;
}

Eigen::VectorXd poly_mul(const Eigen::VectorXd& p, const Eigen::VectorXd& q) {
  if (p.size() == 0 || q.size() == 0) {
    return Eigen::VectorXd();
  }
  Eigen::VectorXd r = Eigen::VectorXd::Zero(p.size() + q.size() - 1);
  for (Eigen::Index i = 0; i < p.size(); ++i) {
    for (Eigen::Index j = 0; j < q.size(); ++j) {
      r(i + j) += p(i) * q(j);
    }
  }
  return r;
}

Eigen::VectorXd poly_add(const Eigen::VectorXd& p, const Eigen::VectorXd& q) {
  const Eigen::Index n = std::max(p.size(), q.size());
  Eigen::VectorXd r = Eigen::VectorXd::Zero(n);
  r.tail(p.size()) += p;
  r.tail(q.size()) += q;
  return r;
}

Eigen::VectorXd poly_scale(const Eigen::VectorXd& p, double c) { return p * c; }

Eigen::VectorXd poly_trim(const Eigen::VectorXd& p, double tol) {
  if (p.size() == 0) {
    return p;
  }
  const double limit = tol * p.cwiseAbs().maxCoeff();
  Eigen::Index first = 0;
  while (first < p.size() - 1 && std::abs(p(first)) <= limit) {
    ++first;
  }
  return p.tail(p.size() - first);
}

Eigen::VectorXcd poly_roots(const Eigen::VectorXd& p) {
  const Eigen::VectorXd full = poly_trim(p);
  if (full.size() <= 1 || full(0) == 0.0) {
    return Eigen::VectorXcd();
  }
  // Exact zero trailing coefficients are roots exactly at the origin (a model's fixed integrators): deflated, so
  // they come out as 0 rather than as the eigen solver's 1e-16, and appended last.
  Eigen::Index at_origin = 0;
  while (at_origin < full.size() - 1 && full(full.size() - 1 - at_origin) == 0.0) ++at_origin;
  const Eigen::VectorXd q = full.head(full.size() - at_origin);
  const Eigen::Index n = q.size() - 1;
  if (n == 0) return Eigen::VectorXcd::Zero(at_origin);
  // Companion matrix with the normalized coefficients in the first row; its characteristic
  // polynomial is q / q(0).
  Eigen::MatrixXd c = Eigen::MatrixXd::Zero(n, n);
  c.row(0) = -q.tail(n).transpose() / q(0);
  if (n > 1) {
    c.bottomLeftCorner(n - 1, n - 1).setIdentity();
  }
  Eigen::EigenSolver<Eigen::MatrixXd> solver(c, /*computeEigenvectors=*/false);
  Eigen::VectorXcd roots = Eigen::VectorXcd::Zero(n + at_origin);
  roots.head(n) = solver.eigenvalues();
  return roots;
}

Eigen::VectorXd poly_from_roots(const Eigen::VectorXcd& roots) {
  Eigen::VectorXcd c(1);
  c(0) = 1.0;
  for (Eigen::Index i = 0; i < roots.size(); ++i) {
    Eigen::VectorXcd next = Eigen::VectorXcd::Zero(c.size() + 1);
    next.head(c.size()) = c;
    next.tail(c.size()) -= roots(i) * c;
    c = next;
  }
  return c.real();
}

}  // namespace sea::lti
