// The single-frequency refusal judged by the whole spectrum (issue 21): a periodic trajectory's harmonics count,
// a pure sine is still refused with its one line, with noise and ADC steps on it.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <string>

#include "sea/identify/preprocess.hpp"

namespace sea::identify {
namespace {

bool contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

// 40 s at 1 kHz of x(t), with y a first-order response of it (any output that moves).
Signals log_of(double (*x)(double)) {
  Signals s;
  s.source = "log.csv";
  double y = 0.0;
  for (int k = 0; k < 40000; ++k) {
    const double t = k * 1e-3;
    const double u = x(t);
    y += 1e-3 * 5.0 * (u - y);
    s.t.push_back(t);
    s.u.push_back(u);
    s.y.push_back(y);
  }
  return s;
}

// A bang-bang stroke between 0 and 1 taking `d` seconds (constant acceleration, then deceleration).
double stroke(double tau, double d) {
  const double x = std::clamp(tau / d, 0.0, 1.0);
  return x < 0.5 ? 2.0 * x * x : 1.0 - 2.0 * (1.0 - x) * (1.0 - x);
}

// The positioning benchmark's kind of trajectory: strokes out and back with dwells, a period of 6.54 s (0.153 Hz).
double strokes(double t) {
  const double period = 6.54;
  const double ph = std::fmod(t, period);
  return ph < period / 2 ? stroke(ph, 2.4) : 1.0 - stroke(ph - period / 2, 2.4);
}

double square(double t) { return std::fmod(t, 2.0) < 1.0 ? 0.5 : -0.5; }

// A sine read by a 12-bit ADC over +-10 with noise 0.002: its quantization harmonics and the noise floor are no
// second line.
double noisy_sine(double t) {
  static std::mt19937 rng(11);
  static std::normal_distribution<double> g(0.0, 0.002);
  const double step = 20.0 / 4096.0;
  return step * std::round((3.0 * std::sin(2.0 * std::numbers::pi * 0.153 * t) + g(rng)) / step);
}

TEST(Excitation, PassesATrajectoryOfStrokesByItsHarmonics) {
  auto r = preprocess(log_of(strokes), {});
  ASSERT_TRUE(r) << r.error().message;
  EXPECT_GT(r->excitation.peak_fraction, 0.95) << "the fundamental holds nearly all of the power";
  EXPECT_GE(r->excitation.lines, 2);
  EXPECT_NEAR(r->excitation.second_line_hz, 3 * 0.153, 0.02) << "its third harmonic";
}

TEST(Excitation, PassesASquareWave) {
  auto r = preprocess(log_of(square), {});
  ASSERT_TRUE(r) << r.error().message;
  EXPECT_GE(r->excitation.lines, 4);
  EXPECT_NEAR(r->excitation.second_fraction, 1.0 / 9.0 * r->excitation.peak_fraction, 0.02);
}

TEST(Excitation, StillRefusesAPureSineWithNoiseAndAdcSteps) {
  auto r = preprocess(log_of(noisy_sine), {});
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().code, ErrorCode::kNotExcited);
  EXPECT_TRUE(contains(r.error().message, "log.csv sample 0: input u has 100 % of its power near 0.15"))
      << r.error().message;
  EXPECT_TRUE(contains(r.error().message, "and no other spectral line")) << r.error().message;
  const Excitation e = excitation(Eigen::Map<const Eigen::VectorXd>(log_of(noisy_sine).u.data(), 40000), 1e-3);
  EXPECT_EQ(e.lines, 1);
}

}  // namespace
}  // namespace sea::identify
