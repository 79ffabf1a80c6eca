// sections.hpp: the den as a product of sections, its Jacobian, the round trip from a polynomial,
// and the covariance mapped back by the delta method.
#include "sea/identify/sections.hpp"

#include <gtest/gtest.h>

#include "sea/identify/covariance.hpp"
#include "sea/lti/polynomial.hpp"

namespace sea::identify {
namespace {

Eigen::VectorXd from_roots(std::initializer_list<std::complex<double>> roots) {
  Eigen::VectorXcd r(static_cast<Eigen::Index>(roots.size()));
  Eigen::Index i = 0;
  for (const auto& z : roots) r(i++) = z;
  return lti::poly_from_roots(r);
}

TEST(Sections, RoundTripAPolynomialWithResonancesAndRealPoles) {
  using C = std::complex<double>;
  // 7 poles: two lightly damped pairs, three real poles spread over two decades.
  const Eigen::VectorXd den = from_roots(
      {C(-0.5, 9.4), C(-0.5, -9.4), C(-11.3, 113.0), C(-11.3, -113.0), C(-3.0, 0.0), C(-40.0, 0.0), C(-300.0, 0.0)});
  const auto c = den_to_sections(den);
  ASSERT_TRUE(c.has_value());
  ASSERT_EQ(c->size(), 7);
  EXPECT_TRUE((c->array() > 0.0).all());
  // Pairs first, slowest first: s^2 + 1 s + 88.61, then the fast pair.
  EXPECT_NEAR((*c)(0), 1.0, 1e-9);
  EXPECT_NEAR((*c)(1), 0.25 + 9.4 * 9.4, 1e-7);
  // The slowest real pole alone (last entry), the other two paired.
  EXPECT_NEAR((*c)(6), 3.0, 1e-9);
  EXPECT_NEAR((*c)(4), 340.0, 1e-7);
  EXPECT_NEAR((*c)(5), 12000.0, 1e-5);
  const Eigen::VectorXd back = sections_to_den(*c);
  ASSERT_EQ(back.size(), 8);
  for (Eigen::Index i = 0; i < 8; ++i) EXPECT_NEAR(back(i) / den(i), 1.0, 1e-10) << i;
}

TEST(Sections, RefusesAnUnstablePolynomial) {
  using C = std::complex<double>;
  EXPECT_FALSE(den_to_sections(from_roots({C(-1.0, 2.0), C(-1.0, -2.0), C(0.5, 0.0)})).has_value());
  EXPECT_FALSE(den_to_sections(from_roots({C(0.0, 2.0), C(0.0, -2.0), C(-1.0, 0.0)})).has_value());
}

TEST(Sections, JacobianMatchesCentralDifferences) {
  for (const int n : {1, 2, 3, 6, 8}) {
    Eigen::VectorXd c(n);
    for (int i = 0; i < n; ++i) c(i) = 1.5 + 0.7 * i * i;
    Eigen::MatrixXd jac;
    sections_to_den(c, &jac);
    ASSERT_EQ(jac.rows(), n);
    for (int j = 0; j < n; ++j) {
      const double h = 1e-6 * c(j);
      Eigen::VectorXd cp = c, cm = c;
      cp(j) += h;
      cm(j) -= h;
      const Eigen::VectorXd d = (sections_to_den(cp) - sections_to_den(cm)) / (2.0 * h);
      for (int i = 0; i < n; ++i) {
        EXPECT_NEAR(jac(i, j), d(1 + i), 1e-6 * std::max(1.0, std::abs(d(1 + i)))) << n << " " << i << " " << j;
      }
    }
  }
}

TEST(Sections, SearchCoordinatesKeepTheNumeratorAndNuisanceAndMapTheDen) {
  OeStructure s;
  s.poles = 5;
  s.zeros = 1;
  s.estimate_output_level = true;
  using C = std::complex<double>;
  const Eigen::VectorXd den = from_roots({C(-1.0, 5.0), C(-1.0, -5.0), C(-2.0, 0.0), C(-7.0, 0.0), C(-9.0, 0.0)});
  Eigen::VectorXd theta(s.num_parameters());
  theta << 3.0, 4.0, den.tail(5), 0.25;
  const auto phi = theta_to_search(s, theta);
  ASSERT_TRUE(phi.has_value());
  EXPECT_EQ((*phi)(0), 3.0);
  EXPECT_EQ((*phi)(1), 4.0);
  EXPECT_EQ((*phi)(7), 0.25);
  Eigen::MatrixXd t;
  const Eigen::VectorXd back = search_to_theta(s, *phi, &t);
  EXPECT_LT((back - theta).cwiseAbs().maxCoeff(), 1e-10 * theta.cwiseAbs().maxCoeff());
  EXPECT_EQ(t(0, 0), 1.0);
  EXPECT_EQ(t(7, 7), 1.0);
  EXPECT_EQ(t.block(2, 0, 5, 2).cwiseAbs().maxCoeff(), 0.0);
  // Below kSectionsFromPoles the search runs in theta itself.
  OeStructure s2;
  s2.poles = kSectionsFromPoles - 1;
  const Eigen::VectorXd th2 = Eigen::VectorXd::LinSpaced(s2.num_parameters(), 1.0, 2.0);
  EXPECT_EQ(*theta_to_search(s2, th2), th2);
  EXPECT_TRUE(search_jacobian(s2, th2).isIdentity(0.0));
}

TEST(Sections, DeltaMethodCovarianceEqualsTheDirectOneWhenBothAreWellConditioned) {
  // J in theta and in phi = J T: sigma^2 (J^T J)^-1 == T sigma^2 (T^T J^T J T)^-1 T^T.
  OeStructure s;
  s.poles = 5;
  using C = std::complex<double>;
  const Eigen::VectorXd den = from_roots({C(-1.0, 3.0), C(-1.0, -3.0), C(-4.0, 0.0), C(-0.5, 1.0), C(-0.5, -1.0)});
  Eigen::VectorXd theta(6);
  theta << 2.0, den.tail(5);
  const Eigen::MatrixXd t = search_jacobian(s, theta);
  EXPECT_FALSE(t.isIdentity(0.0));
  Eigen::MatrixXd j(400, 6);
  for (int k = 0; k < 400; ++k) {
    for (int c = 0; c < 6; ++c) j(k, c) = std::sin(0.031 * (k + 1) * (c + 1) + 0.3 * c);
  }
  const auto direct = parameter_covariance(j.transpose() * j, 3.0, 400);
  const Eigen::MatrixXd jp = j * t;
  auto mapped = parameter_covariance(jp.transpose() * jp, 3.0, 400);
  ASSERT_TRUE(direct.has_value() && mapped.has_value());
  const ParameterCovariance m = map_covariance(*mapped, t);
  EXPECT_LT((m.covariance - direct->covariance).cwiseAbs().maxCoeff(), 1e-8 * direct->covariance.cwiseAbs().maxCoeff());
  EXPECT_LT((m.std - direct->std).cwiseAbs().maxCoeff(), 1e-8 * direct->std.maxCoeff());
}

}  // namespace
}  // namespace sea::identify
