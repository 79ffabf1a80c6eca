#include "sea/identify/frf.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <numbers>
#include <random>

namespace sea::identify {
namespace {

TEST(Fft, MatchesTheDirectDft) {
  std::vector<std::complex<double>> a(64);
  std::mt19937 rng(42);
  std::normal_distribution<double> g(0.0, 1.0);
  for (auto& v : a) v = {g(rng), g(rng)};
  auto f = a;
  fft_radix2(&f);
  for (std::size_t k = 0; k < a.size(); ++k) {
    std::complex<double> sum = 0.0;
    for (std::size_t n = 0; n < a.size(); ++n) {
      sum += a[n] * std::polar(1.0, -2.0 * std::numbers::pi * static_cast<double>(k * n) / 64.0);
    }
    EXPECT_NEAR(std::abs(f[k] - sum), 0.0, 1e-10);
  }
}

// y[k] = a y[k-1] + b u[k-1] driven by white noise: H(e^{jw}) = b e^{-jw} / (1 - a e^{-jw}).
TEST(Frf, RecoversAKnownFilterWithHighCoherence) {
  const double a = 0.9, b = 0.5, dt = 0.001;
  const int n = 40000;
  std::mt19937 rng(7);
  std::normal_distribution<double> g(0.0, 1.0);
  Eigen::VectorXd u(n), y(n);
  double prev_u = 0.0, prev_y = 0.0;
  for (int k = 0; k < n; ++k) {
    u(k) = g(rng);
    y(k) = a * prev_y + b * prev_u;
    prev_u = u(k);
    prev_y = y(k);
  }
  auto r = estimate_frf(u, y, dt);
  ASSERT_TRUE(r) << r.error().message;
  EXPECT_EQ(r->segment_length, 4096);
  EXPECT_GE(r->segments, 15);
  for (Eigen::Index k = 0; k < r->f_hz.size(); k += 97) {
    const double w = 2.0 * std::numbers::pi * r->f_hz(k) * dt;
    const std::complex<double> z = std::polar(1.0, -w);
    const std::complex<double> truth = b * z / (1.0 - a * z);
    EXPECT_NEAR(std::abs(r->h(k) - truth) / std::abs(truth), 0.0, 0.05) << r->f_hz(k);
    EXPECT_GT(r->coherence(k), 0.99);
  }
  // Input PSD of unit white noise is 2 dt per Hz one-sided.
  EXPECT_NEAR(r->suu.mean(), 2.0 * dt, 0.1 * 2.0 * dt);
}

TEST(Frf, CoherenceDropsWhereNoiseDominates) {
  const int n = 32768;
  std::mt19937 rng(3);
  std::normal_distribution<double> g(0.0, 1.0);
  Eigen::VectorXd u(n), y(n);
  for (int k = 0; k < n; ++k) {
    u(k) = g(rng);
    y(k) = 0.01 * u(k) + g(rng);  // SNR 1e-4
  }
  auto r = estimate_frf(u, y, 0.001);
  ASSERT_TRUE(r);
  // Uncorrelated signals averaged over M segments leave a coherence of about 1/M (here 15 segments).
  EXPECT_LT(r->coherence.mean(), 0.12);
}

TEST(Frf, RejectsBadOptionsAndShortData) {
  Eigen::VectorXd u = Eigen::VectorXd::Random(100), y = Eigen::VectorXd::Random(100);
  FrfOptions o;
  o.segment_length = 100;
  EXPECT_EQ(estimate_frf(u, y, 0.001, o).error().code, ErrorCode::kInvalidOptions);
  o.segment_length = 128;
  EXPECT_EQ(estimate_frf(u, y, 0.001, o).error().code, ErrorCode::kTooFewSamples);
  EXPECT_EQ(estimate_frf(u, y.head(50), 0.001).error().code, ErrorCode::kBadData);
}

TEST(WelchPsd, IntegratesToTheVariance) {
  const int n = 65536;
  std::mt19937 rng(11);
  std::normal_distribution<double> g(0.0, 2.0);
  Eigen::VectorXd x(n);
  for (int k = 0; k < n; ++k) x(k) = g(rng);
  const double dt = 0.001;
  const Eigen::VectorXd p = welch_psd(x, dt, 1024);
  const double df = 1.0 / (dt * 1024);
  EXPECT_NEAR(p.sum() * df, 4.0, 0.1);
}

}  // namespace
}  // namespace sea::identify
