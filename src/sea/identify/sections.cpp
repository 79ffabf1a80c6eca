#include "sea/identify/sections.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <complex>
#include <vector>

#include "sea/lti/polynomial.hpp"

namespace sea::identify {
namespace {

int num_second_order(int n) { return n / 2; }

// Section k as a descending polynomial.
Eigen::VectorXd section(const Eigen::VectorXd& c, int k, int n) {
  if (k < num_second_order(n)) {
    Eigen::VectorXd s(3);
    s << 1.0, c(2 * static_cast<Eigen::Index>(k)), c(2 * static_cast<Eigen::Index>(k) + 1);
    return s;
  }
  Eigen::VectorXd s(2);
  s << 1.0, c(n - 1);
  return s;
}

int num_sections(int n) { return num_second_order(n) + n % 2; }

}  // namespace

Eigen::VectorXd sections_to_den(const Eigen::VectorXd& c, Eigen::MatrixXd* jacobian) {
  const int n = static_cast<int>(c.size());
  assert(n >= 1);
  const int ns = num_sections(n);
  Eigen::VectorXd den = Eigen::VectorXd::Ones(1);
  for (int k = 0; k < ns; ++k) den = lti::poly_mul(den, section(c, k, n));
  if (jacobian != nullptr) {
    jacobian->setZero(n, n);
    for (int k = 0; k < ns; ++k) {
      Eigen::VectorXd rest = Eigen::VectorXd::Ones(1);
      for (int j = 0; j < ns; ++j) {
        if (j != k) rest = lti::poly_mul(rest, section(c, j, n));
      }
      // rest has degree n - 2 (a second-order section left out) or n - 1; aligned at the constant
      // term, d den / d c0_k = rest and d den / d c1_k = s rest. Row i of the Jacobian is a_{n-1-i},
      // i.e. den(1 + i).
      const Eigen::Index r = rest.size();
      auto add = [&](int col, int shift) {  // s^shift * rest into den's tail
        for (Eigen::Index q = 0; q < r; ++q) {
          const Eigen::Index pos = n + 1 - r - shift + q;  // index into den (descending)
          if (pos >= 1) (*jacobian)(pos - 1, col) += rest(q);
        }
      };
      if (k < num_second_order(n)) {
        add(2 * k, 1);
        add(2 * k + 1, 0);
      } else {
        add(n - 1, 0);
      }
    }
  }
  return den;
}

std::optional<Eigen::VectorXd> den_to_sections(const Eigen::VectorXd& den) {
  const int n = static_cast<int>(den.size()) - 1;
  assert(n >= 1 && den(0) == 1.0);
  const Eigen::VectorXcd r = lti::poly_roots(den);
  if (r.size() != n || !r.allFinite()) return std::nullopt;
  std::vector<std::complex<double>> pairs;
  std::vector<double> reals;
  for (Eigen::Index i = 0; i < r.size(); ++i) {
    if (!(r(i).real() < 0.0)) return std::nullopt;
    if (std::abs(r(i).imag()) > 1e-12 * std::abs(r(i))) {
      if (r(i).imag() > 0.0) pairs.push_back(r(i));
    } else {
      reals.push_back(r(i).real());
    }
  }
  // poly_roots returns conjugates in pairs; an odd leftover (rounding) would break the count.
  if (static_cast<int>(2 * pairs.size() + reals.size()) != n) return std::nullopt;
  std::sort(pairs.begin(), pairs.end(), [](auto a, auto b) { return std::abs(a) < std::abs(b); });
  std::sort(reals.begin(), reals.end(), [](double a, double b) { return std::abs(a) < std::abs(b); });
  Eigen::VectorXd c(n);
  int k = 0;
  for (const auto& p : pairs) {
    c(2 * static_cast<Eigen::Index>(k)) = -2.0 * p.real();
    c(2 * static_cast<Eigen::Index>(k) + 1) = std::norm(p);
    ++k;
  }
  size_t j = 0;
  if (n % 2 == 1) c(n - 1) = -reals[j++];
  for (; j + 1 < reals.size(); j += 2, ++k) {
    c(2 * static_cast<Eigen::Index>(k)) = -(reals[j] + reals[j + 1]);
    c(2 * static_cast<Eigen::Index>(k) + 1) = reals[j] * reals[j + 1];
  }
  return c;
}

std::optional<Eigen::VectorXd> theta_to_search(const OeStructure& s, const Eigen::VectorXd& theta) {
  if (!uses_sections(s)) return theta;
  const Eigen::VectorXd den = rest_den(s, theta);  // the fitted poles (integrators are fixed)
  auto c = den_to_sections(den);
  if (!c) return std::nullopt;
  Eigen::VectorXd phi = theta;
  phi.segment(s.num_b(), s.num_a()) = *c;
  return phi;
}

Eigen::VectorXd search_to_theta(const OeStructure& s, const Eigen::VectorXd& phi, Eigen::MatrixXd* t) {
  const int p = static_cast<int>(phi.size());
  if (!uses_sections(s)) {
    if (t != nullptr) t->setIdentity(p, p);
    return phi;
  }
  Eigen::MatrixXd jac;
  const Eigen::VectorXd den = sections_to_den(phi.segment(s.num_b(), s.num_a()), t != nullptr ? &jac : nullptr);
  Eigen::VectorXd theta = phi;
  theta.segment(s.num_b(), s.num_a()) = den.tail(s.num_a());
  if (t != nullptr) {
    t->setIdentity(p, p);
    t->block(s.num_b(), s.num_b(), s.num_a(), s.num_a()) = jac;
  }
  return theta;
}

Eigen::MatrixXd search_jacobian(const OeStructure& s, const Eigen::VectorXd& theta) {
  const auto phi = theta_to_search(s, theta);
  const Eigen::Index p = theta.size();
  if (!phi) return Eigen::MatrixXd::Identity(p, p);
  Eigen::MatrixXd t;
  search_to_theta(s, *phi, &t);
  return t;
}

}  // namespace sea::identify
