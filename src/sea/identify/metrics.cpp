#include "sea/identify/metrics.hpp"

#include <cassert>
#include <cmath>
#include <limits>
#include <numbers>

namespace sea::identify {

double fit_percent(const Eigen::VectorXd& y, const Eigen::VectorXd& y_hat) {
  assert(y.size() == y_hat.size() && y.size() > 0);
  const double err = (y - y_hat).norm();
  const double spread = (y.array() - y.mean()).matrix().norm();
  if (spread == 0.0) return err == 0.0 ? 100.0 : -std::numeric_limits<double>::infinity();
  return 100.0 * (1.0 - err / spread);
}

FitMetrics compute_metrics(const Eigen::VectorXd& y, const Eigen::VectorXd& y_hat, int parameters) {
  assert(y.size() == y_hat.size() && y.size() > 1);
  FitMetrics m;
  const double n = static_cast<double>(y.size());
  const double p = static_cast<double>(parameters);
  m.samples = y.size();
  m.parameters = parameters;
  m.fit_percent = fit_percent(y, y_hat);
  m.mse = (y - y_hat).squaredNorm() / n;
  // A perfect fit (noise-free simulated data) would give ln(0); floor the MSE at the double resolution of
  // the signal so the criteria stay finite and still rank models.
  const double floor = std::pow(std::numeric_limits<double>::epsilon() * std::max(1.0, y.cwiseAbs().maxCoeff()), 2);
  const double mse = std::max(m.mse, floor);
  const double gauss = n * (std::log(2.0 * std::numbers::pi) + 1.0);
  m.fpe = p < n ? m.mse * (1.0 + p / n) / (1.0 - p / n) : std::numeric_limits<double>::infinity();
  m.aic = n * std::log(mse) + 2.0 * p + gauss;
  m.aicc = p < n - 1.0 ? m.aic + 2.0 * p * (p + 1.0) / (n - p - 1.0) : std::numeric_limits<double>::infinity();
  m.bic = n * std::log(mse) + p * std::log(n) + gauss;
  return m;
}

}  // namespace sea::identify
