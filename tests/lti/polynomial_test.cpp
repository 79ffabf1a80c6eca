#include "sea/lti/polynomial.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <complex>
#include <vector>

#include "support/paper.hpp"

namespace paper = sea::test::paper;

namespace sea::lti {
namespace {

Eigen::VectorXd vec(std::initializer_list<double> v) {
  Eigen::VectorXd r(static_cast<Eigen::Index>(v.size()));
  Eigen::Index i = 0;
  for (double x : v) r(i++) = x;
  return r;
}

TEST(Polynomial, EvaluatesInDescendingPowers) {
  // 2 s^2 + 3 s + 4 at s = 2 -> 18; at s = j -> 2 + 3j.
  const Eigen::VectorXd p = vec({2.0, 3.0, 4.0});
  EXPECT_DOUBLE_EQ(poly_eval(p, 2.0).real(), 18.0);
  const std::complex<double> r = poly_eval(p, std::complex<double>(0.0, 1.0));
  EXPECT_DOUBLE_EQ(r.real(), 2.0);
  EXPECT_DOUBLE_EQ(r.imag(), 3.0);
}

TEST(Polynomial, MultipliesAndAdds) {
  const Eigen::VectorXd p = poly_mul(vec({1.0, 1.0}), vec({1.0, -1.0}));  // s^2 - 1
  ASSERT_EQ(p.size(), 3);
  EXPECT_DOUBLE_EQ(p(0), 1.0);
  EXPECT_DOUBLE_EQ(p(1), 0.0);
  EXPECT_DOUBLE_EQ(p(2), -1.0);
  const Eigen::VectorXd q = poly_add(p, vec({2.0, 3.0}));  // s^2 + 2 s + 2
  ASSERT_EQ(q.size(), 3);
  EXPECT_DOUBLE_EQ(q(0), 1.0);
  EXPECT_DOUBLE_EQ(q(1), 2.0);
  EXPECT_DOUBLE_EQ(q(2), 2.0);
}

TEST(Polynomial, TrimsLeadingZerosButKeepsOneCoefficient) {
  EXPECT_EQ(poly_trim(vec({0.0, 0.0, 3.0, 1.0})).size(), 2);
  EXPECT_EQ(poly_trim(vec({0.0, 0.0})).size(), 1);
  EXPECT_EQ(poly_trim(vec({1e-20, 1.0}), 1e-12).size(), 1);
}

TEST(Polynomial, RootsOfThePapersDenominatorAreTheQuadraticFormula) {
  const Eigen::VectorXcd r = poly_roots(vec({1.0, paper::kA1, paper::kA0}));
  ASSERT_EQ(r.size(), 2);
  std::vector<double> re = {r(0).real(), r(1).real()};
  std::sort(re.begin(), re.end());
  const double disc = std::sqrt(paper::kA1 * paper::kA1 - 4.0 * paper::kA0);
  EXPECT_NEAR(re[0], (-paper::kA1 - disc) / 2.0, 1e-12);
  EXPECT_NEAR(re[1], (-paper::kA1 + disc) / 2.0, 1e-12);
  EXPECT_NEAR(r(0).imag(), 0.0, 1e-12);
}

TEST(Polynomial, RootsAtTheOriginOfAnIntegratingDenominatorAreExactlyZero) {
  // s (s + 2) (s + 3) = s^3 + 5 s^2 + 6 s: a fixed integrator is reported as the pole 0, not as 1e-16.
  const Eigen::VectorXcd r = poly_roots(vec({1.0, 5.0, 6.0, 0.0}));
  ASSERT_EQ(r.size(), 3);
  EXPECT_EQ(r(2), std::complex<double>(0.0, 0.0));
  EXPECT_NEAR(std::min(r(0).real(), r(1).real()), -3.0, 1e-12);
  EXPECT_NEAR(std::max(r(0).real(), r(1).real()), -2.0, 1e-12);
  const Eigen::VectorXcd double_integrator = poly_roots(vec({2.0, 0.0, 0.0}));
  ASSERT_EQ(double_integrator.size(), 2);
  EXPECT_EQ(double_integrator.norm(), 0.0);
}

TEST(Polynomial, FromRootsGivesRealCoefficientsForConjugatePairs) {
  Eigen::VectorXcd roots(3);
  roots << std::complex<double>(-1.0, 2.0), std::complex<double>(-1.0, -2.0), -3.0;
  // (s^2 + 2 s + 5)(s + 3) = s^3 + 5 s^2 + 11 s + 15
  const Eigen::VectorXd p = poly_from_roots(roots);
  ASSERT_EQ(p.size(), 4);
  EXPECT_NEAR(p(0), 1.0, 1e-14);
  EXPECT_NEAR(p(1), 5.0, 1e-14);
  EXPECT_NEAR(p(2), 11.0, 1e-14);
  EXPECT_NEAR(p(3), 15.0, 1e-14);
  EXPECT_EQ(poly_from_roots(Eigen::VectorXcd()).size(), 1);
}

TEST(Polynomial, RootsAndFromRootsRoundTrip) {
  const Eigen::VectorXd p = vec({2.0, -3.0, 0.5, 7.0, 1.0});
  const Eigen::VectorXd q = poly_from_roots(poly_roots(p)) * 2.0;
  ASSERT_EQ(q.size(), p.size());
  for (Eigen::Index i = 0; i < p.size(); ++i) EXPECT_NEAR(q(i), p(i), 1e-12);
}

}  // namespace
}  // namespace sea::lti
