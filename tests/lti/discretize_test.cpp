#include "sea/lti/discretize.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <unsupported/Eigen/MatrixFunctions>

#include "sea/lti/frequency_response.hpp"
#include "sea/lti/realization.hpp"

namespace sea::lti {
namespace {

TEST(Expm, OfARotationGeneratorIsARotation) {
  const double w = 3.7;
  const Eigen::MatrixXd a = (Eigen::MatrixXd(2, 2) << 0.0, w, -w, 0.0).finished();
  const Eigen::MatrixXd e = expm(a);
  EXPECT_NEAR(e(0, 0), std::cos(w), 1e-14);
  EXPECT_NEAR(e(0, 1), std::sin(w), 1e-14);
  EXPECT_NEAR(e(1, 0), -std::sin(w), 1e-14);
  EXPECT_NEAR(e(1, 1), std::cos(w), 1e-14);
}

TEST(Expm, OfADiagonalizableMatrixIsVExpLambdaVInverse) {
  // A = V diag(-1, -20, 0.5) V^-1 with a non-orthogonal V.
  const Eigen::MatrixXd v = (Eigen::MatrixXd(3, 3) << 1, 2, 0, 0, 1, 3, 1, 0, 1).finished();
  const Eigen::Vector3d lambda(-1.0, -20.0, 0.5);
  const Eigen::MatrixXd a = v * lambda.asDiagonal() * v.inverse();
  const Eigen::MatrixXd expected = v * lambda.array().exp().matrix().asDiagonal() * v.inverse();
  const Eigen::MatrixXd e = expm(a);
  EXPECT_LT((e - expected).norm() / expected.norm(), 1e-13);
}

TEST(Expm, AgreesWithEigensMatrixFunctionsOnALargeNormMatrix) {
  const Eigen::MatrixXd a = (Eigen::MatrixXd(3, 3) << -50.0, 30.0, 2.0, 1.0, -80.0, 7.0, 0.5, 3.0, -10.0).finished();
  const Eigen::MatrixXd reference = a.exp();
  EXPECT_LT((expm(a) - reference).norm() / reference.norm(), 1e-12);
  EXPECT_LT((expm(Eigen::MatrixXd::Zero(3, 3)) - Eigen::MatrixXd::Identity(3, 3)).norm(), 1e-15);
}

TEST(C2dZoh, ReproducesThePapersPlantExactly) {
  const TransferFunction g = *make_transfer_function({0.6945}, {1.0, 21.57, 49.95});
  const double t = 1e-3;
  const DiscreteStateSpace d = c2d_zoh(g, t);
  EXPECT_DOUBLE_EQ(d.sample_time_s, t);
  // Ad = exp(A T); for a 2x2 A the discrete poles are exp(p T).
  const Eigen::MatrixXd ad_expected = expm(controllable_canonical(g).A * t);
  EXPECT_LT((d.A - ad_expected).norm(), 1e-15);
  const Eigen::VectorXcd zp = Eigen::EigenSolver<Eigen::MatrixXd>(d.A).eigenvalues();
  const Eigen::VectorXcd p = poles(g);
  const double prod_expected = std::exp((p(0).real() + p(1).real()) * t);
  EXPECT_NEAR((zp(0) * zp(1)).real(), prod_expected, 1e-14);
  // DC gain is preserved: C (I - Ad)^-1 Bd = G(0).
  const Eigen::MatrixXd dc = d.C * (Eigen::MatrixXd::Identity(2, 2) - d.A).partialPivLu().solve(d.B) + d.D;
  EXPECT_NEAR(dc(0, 0), g.dc_gain(), 1e-12);
}

TEST(C2dTustin, MatchesTheContinuousResponseAtThePrewarpedFrequency) {
  const TransferFunction g = *make_transfer_function({0.6945}, {1.0, 21.57, 49.95});
  const double t = 1e-3;
  const DiscreteStateSpace d = c2d_tustin(controllable_canonical(g), t);
  for (double w : {0.5, 10.0, 300.0, 2000.0}) {
    const std::complex<double> expected = g.eval({0.0, 2.0 / t * std::tan(w * t / 2.0)});
    EXPECT_LT(std::abs(freqresp(d, w) - expected), 1e-12 * std::abs(expected)) << w;
  }
}

TEST(C2dTustin, AgreesWithZohAtLowFrequency) {
  const TransferFunction g = *make_transfer_function({0.6945}, {1.0, 21.57, 49.95});
  const double t = 1e-3;
  const DiscreteStateSpace zoh = c2d_zoh(g, t);
  const DiscreteStateSpace tustin = c2d_tustin(controllable_canonical(g), t);
  for (double w : {0.1, 1.0, 10.0}) {
    // ZOH adds about half a sample of delay: the two differ by O(w T).
    const std::complex<double> a = freqresp(zoh, w);
    const std::complex<double> b = freqresp(tustin, w);
    EXPECT_LT(std::abs(a - b) / std::abs(b), w * t) << w;
  }
  EXPECT_NEAR(freqresp(tustin, 0.0).real(), g.dc_gain(), 1e-12);
}

}  // namespace
}  // namespace sea::lti
