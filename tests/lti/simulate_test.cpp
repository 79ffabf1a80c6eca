#include "sea/lti/simulate.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "sea/lti/discretize.hpp"

namespace sea::lti {
namespace {

// The analytic unit-step response of b0 / ((s - p1)(s - p2)) by partial fractions.
double paper_step(double t) {
  const double b0 = 0.6945;
  const double disc = std::sqrt(21.57 * 21.57 - 4.0 * 49.95);
  const double p1 = (-21.57 + disc) / 2.0;
  const double p2 = (-21.57 - disc) / 2.0;
  return b0 / (p1 * p2) + b0 / (p1 * (p1 - p2)) * std::exp(p1 * t) + b0 / (p2 * (p2 - p1)) * std::exp(p2 * t);
}

TEST(SimulateZoh, StepResponseOfThePapersPlantEqualsTheAnalyticOneAt1kHz) {
  const TransferFunction g = *make_transfer_function({0.6945}, {1.0, 21.57, 49.95});
  const double t = 1e-3;
  const Eigen::VectorXd u = Eigen::VectorXd::Ones(3000);
  const Eigen::VectorXd y = simulate_zoh(g, u, t);
  ASSERT_EQ(y.size(), u.size());
  for (Eigen::Index k = 0; k < y.size(); ++k) {
    ASSERT_NEAR(y(k), paper_step(static_cast<double>(k) * t), 1e-13) << k;
  }
  EXPECT_NEAR(y(y.size() - 1), 0.6945 / 49.95, 1e-4);
}

TEST(SimulateZoh, InputDelayShiftsTheOutputByWholeSamples) {
  const TransferFunction g = *make_transfer_function({0.6945}, {1.0, 21.57, 49.95});
  Eigen::VectorXd u(500);
  for (Eigen::Index k = 0; k < u.size(); ++k) u(k) = std::sin(0.05 * static_cast<double>(k));
  const Eigen::VectorXd y0 = simulate_zoh(g, u, 1e-3);
  const Eigen::VectorXd y3 = simulate_zoh(g, u, 1e-3, 3);
  for (Eigen::Index k = 0; k < 3; ++k) EXPECT_EQ(y3(k), 0.0);
  for (Eigen::Index k = 3; k < u.size(); ++k) ASSERT_NEAR(y3(k), y0(k - 3), 1e-15);
}

TEST(Simulate, StartsFromTheGivenInitialStateAndUsesDirectFeedthrough) {
  DiscreteStateSpace sys;
  sys.A = Eigen::MatrixXd::Constant(1, 1, 0.5);
  sys.B = Eigen::MatrixXd::Constant(1, 1, 1.0);
  sys.C = Eigen::MatrixXd::Constant(1, 1, 2.0);
  sys.D = Eigen::MatrixXd::Constant(1, 1, 10.0);
  sys.sample_time_s = 1.0;
  const Eigen::VectorXd u = Eigen::Vector3d(1.0, 0.0, 0.0);
  const Eigen::VectorXd y = simulate(sys, u, Eigen::VectorXd::Constant(1, 4.0));
  // x: 4 -> 3 -> 1.5; y = 2 x + 10 u.
  EXPECT_DOUBLE_EQ(y(0), 18.0);
  EXPECT_DOUBLE_EQ(y(1), 6.0);
  EXPECT_DOUBLE_EQ(y(2), 3.0);
}

}  // namespace
}  // namespace sea::lti
