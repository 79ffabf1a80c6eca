#include "sea/identify/frf.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <numbers>
#include <random>

namespace sea::identify {
namespace {

// A reproducible noise record on every standard library: mt19937's output sequence is fixed by the standard,
// std::normal_distribution's is not.
Eigen::VectorXd uniform_noise(int n, unsigned seed) {
  std::mt19937 rng(seed);
  Eigen::VectorXd x(n);
  for (int k = 0; k < n; ++k) x(k) = static_cast<double>(rng()) / 4294967296.0 - 0.5;
  return x;
}

double relative_error(std::complex<double> got, std::complex<double> want) {
  return std::abs(got - want) / std::abs(want);
}

// Any length: a power of two, one with factors 3 and 5, and a prime (kissfft's generic butterfly).
TEST(Fft, MatchesTheDirectDftAtAnyLength) {
  for (int n : {64, 60, 97}) {
    const Eigen::VectorXd x = uniform_noise(n, static_cast<unsigned>(n));
    Eigen::VectorXcd f;
    fft_real(x, &f);
    ASSERT_EQ(f.size(), n / 2 + 1) << n;
    for (int k = 0; k <= n / 2; ++k) {
      std::complex<double> sum = 0.0;
      for (int m = 0; m < n; ++m) sum += x(m) * std::polar(1.0, -2.0 * std::numbers::pi * k * m / n);
      EXPECT_NEAR(std::abs(f(k) - sum), 0.0, 1e-12) << n << " bin " << k;
    }
  }
  Eigen::VectorXcd empty;
  fft_real(Eigen::VectorXd(), &empty);
  EXPECT_EQ(empty.size(), 0);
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

// The values below were printed by the hand-written radix-2 FFT this file used until the switch to Eigen's FFT:
// the estimate must not move by more than rounding (a resonant second-order filter with 5 % output noise, 5000
// samples, so 18 segments of 512).
TEST(Frf, ReproducesTheRadix2ResultsToRounding) {
  const int n = 5000;
  const Eigen::VectorXd u = uniform_noise(n, 5), v = uniform_noise(n, 6);
  Eigen::VectorXd y = Eigen::VectorXd::Zero(n);
  for (int k = 2; k < n; ++k) y(k) = 1.6 * y(k - 1) - 0.8 * y(k - 2) + 0.3 * u(k - 1) + 0.1 * u(k - 2) + 0.05 * v(k);
  auto r = estimate_frf(u, y, 1e-3);
  ASSERT_TRUE(r) << r.error().message;
  ASSERT_EQ(r->segment_length, 512);
  ASSERT_EQ(r->segments, 18);
  struct Pinned {
    int bin;
    double h_re, h_im, coherence, suu, syy;
  };
  const Pinned pinned[] = {
      {0, 2.0132726644145227, 0.0076541481484877086, 0.9829961830202727, 0.00014239358292498047,
       0.00058715134145040566},
      {9, 2.0368950106924872, -0.25948814440560097, 0.98735119288476803, 0.00019462673074235011,
       0.00083111247482926158},
      {40, -1.3913506907277029, -3.7710139793169937, 0.98184446341076936, 0.00019375828179197231,
       0.0031883226275973204},
      {100, -0.34071223611316781, 0.03379798492765574, 0.97936455297269631, 0.0001433672761097914,
       1.7160652277902848e-05},
      {255, -0.057196819093019616, 0.0, 0.91960550141445718, 7.7539110670114245e-05, 2.7584366132629298e-07},
  };
  for (const Pinned& p : pinned) {
    EXPECT_LT(relative_error(r->h(p.bin), {p.h_re, p.h_im}), 1e-12) << p.bin;
    EXPECT_NEAR(r->coherence(p.bin), p.coherence, 1e-12 * p.coherence) << p.bin;
    EXPECT_NEAR(r->suu(p.bin), p.suu, 1e-12 * p.suu) << p.bin;
    EXPECT_NEAR(r->syy(p.bin), p.syy, 1e-12 * p.syy) << p.bin;
  }
  const Eigen::VectorXd psd = welch_psd(u, 1e-3, 256);
  ASSERT_EQ(psd.size(), 129);
  const std::pair<int, double> pinned_psd[] = {{0, 3.1166838309548203e-05},
                                               {1, 0.00016363180906686487},
                                               {64, 0.00016755696220103634},
                                               {128, 8.1853415295964031e-05}};
  for (const auto& [bin, value] : pinned_psd) EXPECT_NEAR(psd(bin), value, 1e-12 * value) << bin;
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
