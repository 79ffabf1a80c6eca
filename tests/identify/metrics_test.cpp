#include "sea/identify/metrics.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace sea::identify {
namespace {

TEST(Metrics, FitPercentIsOneMinusNrmse) {
  Eigen::VectorXd y(4), yhat(4);
  y << 1, 2, 3, 4;     // mean 2.5, ||y - mean|| = sqrt(5)
  yhat << 1, 2, 3, 5;  // ||e|| = 1
  EXPECT_NEAR(fit_percent(y, yhat), 100.0 * (1.0 - 1.0 / std::sqrt(5.0)), 1e-12);
  EXPECT_DOUBLE_EQ(fit_percent(y, y), 100.0);
  // Predicting the mean scores 0, worse than the mean scores below 0.
  EXPECT_NEAR(fit_percent(y, Eigen::VectorXd::Constant(4, 2.5)), 0.0, 1e-12);
  EXPECT_LT(fit_percent(y, -y), 0.0);
}

TEST(Metrics, CriteriaFollowTheStatedFormulas) {
  const int n = 1000, p = 3;
  Eigen::VectorXd y(n), yhat(n);
  for (int k = 0; k < n; ++k) {
    y(k) = std::sin(0.01 * k);
    yhat(k) = y(k) + ((k % 2) ? 0.1 : -0.1);
  }
  const FitMetrics m = compute_metrics(y, yhat, p);
  const double mse = 0.01;
  EXPECT_NEAR(m.mse, mse, 1e-12);
  EXPECT_NEAR(m.fpe, mse * (1.0 + 3.0 / 1000.0) / (1.0 - 3.0 / 1000.0), 1e-12);
  const double g = n * (std::log(2.0 * std::numbers::pi) + 1.0);
  EXPECT_NEAR(m.aic, n * std::log(mse) + 2.0 * p + g, 1e-9);
  EXPECT_NEAR(m.aicc, m.aic + 2.0 * p * (p + 1) / (n - p - 1.0), 1e-9);
  EXPECT_NEAR(m.bic, n * std::log(mse) + p * std::log(1000.0) + g, 1e-9);
  EXPECT_EQ(m.samples, n);
  EXPECT_EQ(m.parameters, p);
}

TEST(Metrics, MoreParametersCostMoreForTheSameResidual) {
  Eigen::VectorXd y = Eigen::VectorXd::LinSpaced(500, 0.0, 1.0);
  Eigen::VectorXd yhat = y.array() + 0.01;
  const FitMetrics a = compute_metrics(y, yhat, 2);
  const FitMetrics b = compute_metrics(y, yhat, 6);
  EXPECT_LT(a.aic, b.aic);
  EXPECT_LT(a.bic, b.bic);
  EXPECT_GT(b.bic - a.bic, b.aic - a.aic);  // ln(500) > 2
}

TEST(Metrics, StaysFiniteForAPerfectFit) {
  Eigen::VectorXd y = Eigen::VectorXd::LinSpaced(100, -1.0, 1.0);
  const FitMetrics m = compute_metrics(y, y, 2);
  EXPECT_TRUE(std::isfinite(m.aic));
  EXPECT_TRUE(std::isfinite(m.bic));
  EXPECT_DOUBLE_EQ(m.mse, 0.0);
}

}  // namespace
}  // namespace sea::identify
