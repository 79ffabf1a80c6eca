#include "sea/device/chirp.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace sea::device {
namespace {

constexpr double kPi = 3.14159265358979323846;

// The issue's formula in double precision, written independently of chirp.cpp (no fade, no settle).
double reference_chirp(const ChirpParams& p, double t) {
  const double f0 = p.f0_hz, f1 = p.f1_hz, T = p.duration_s;
  return static_cast<double>(p.offset) +
         static_cast<double>(p.amplitude) * std::sin(2.0 * kPi * (f0 * t + (f1 - f0) * t * t / (2.0 * T)));
}

ChirpParams sweep(float f0, float f1, float duration_s, uint32_t rate_hz) {
  ChirpParams p;
  p.f0_hz = f0;
  p.f1_hz = f1;
  p.duration_s = duration_s;
  p.amplitude = 1.0f;
  p.offset = 0.0f;
  p.sample_rate_hz = rate_hz;
  return p;
}

TEST(Chirp, MatchesTheFormulaInDoublePrecisionOverA60SecondSweepAt1kHz) {
  ChirpParams p = sweep(0.1f, 100.0f, 60.0f, 1000);
  p.amplitude = 2.5f;
  p.offset = 0.75f;
  ASSERT_EQ(validate(p), ChirpError::kOk);
  const ChirpGenerator gen(p);
  ASSERT_EQ(gen.sample_count(), 60000u);
  double worst = 0.0;
  for (uint32_t k = 0; k < gen.sample_count(); ++k) {
    const double t = static_cast<double>(k) / 1000.0;
    worst = std::max(worst, std::fabs(static_cast<double>(gen.value(k)) - reference_chirp(p, t)));
  }
  // float sine of a phase reduced to one cycle: a few float ulps of the amplitude, at the end as at
  // the start.
  EXPECT_LT(worst, 2.5 * 2e-6);
}

TEST(Chirp, HoldsTheOffsetDuringSettleAndAfterTheSweep) {
  ChirpParams p = sweep(1.0f, 10.0f, 1.0f, 1000);
  p.offset = 0.3f;
  p.settle_s = 0.5f;
  ASSERT_EQ(validate(p), ChirpError::kOk);
  EXPECT_EQ(chirp_value(p, 0.0), 0.3f);
  EXPECT_EQ(chirp_value(p, 0.499), 0.3f);
  EXPECT_EQ(chirp_value(p, 1.5), 0.3f);
  EXPECT_EQ(chirp_value(p, 10.0), 0.3f);
  // During the sweep it is the formula shifted by the settle time.
  EXPECT_NEAR(chirp_value(p, 0.5 + 0.123), reference_chirp(p, 0.123), 1e-5);
  EXPECT_EQ(chirp_sample_count(p), 1500u);
}

TEST(Chirp, FadesInAndOutWithARaisedCosine) {
  ChirpParams p = sweep(5.0f, 5.0f, 2.0f, 1000);  // constant 5 Hz so the envelope is easy to see
  p.fade_s = 0.5f;
  ASSERT_EQ(validate(p), ChirpError::kOk);
  EXPECT_EQ(chirp_value(p, 0.0), 0.0f);
  // Half way into the fade the window is 0.5 (1 - cos(pi / 2)) = 0.5, and at t = 0.25 s
  // sin(2 pi 5 0.25) = 1.
  EXPECT_NEAR(chirp_value(p, 0.25), 0.5, 1e-5);
  // Full amplitude in the middle.
  EXPECT_NEAR(chirp_value(p, 1.05), std::sin(2.0 * kPi * 5.0 * 1.05), 1e-5);
  EXPECT_NEAR(chirp_value(p, 1.75), 0.5 * std::sin(2.0 * kPi * 5.0 * 1.75), 1e-5);
}

TEST(Chirp, RepeatsTheSweepBackToBack) {
  ChirpParams p = sweep(1.0f, 20.0f, 0.5f, 1000);
  p.repeat = 3;
  ASSERT_EQ(validate(p), ChirpError::kOk);
  EXPECT_EQ(chirp_sample_count(p), 1500u);
  const ChirpGenerator gen(p);
  for (uint32_t k = 0; k < 500; ++k) {
    EXPECT_NEAR(gen.value(k + 500), gen.value(k), 1e-5) << k;
    EXPECT_NEAR(gen.value(k + 1000), gen.value(k), 1e-5) << k;
  }
}

TEST(Chirp, AcceptsTheIssuesExample) { EXPECT_EQ(validate(sweep(0.1f, 20.0f, 10.0f, 1000)), ChirpError::kOk); }

TEST(Chirp, RejectsAnEndFrequencyAtOrAboveNyquist) {
  EXPECT_EQ(validate(sweep(1.0f, 500.0f, 1.0f, 1000)), ChirpError::kBadFrequency);
  EXPECT_EQ(validate(sweep(1.0f, 600.0f, 1.0f, 1000)), ChirpError::kBadFrequency);
  EXPECT_EQ(validate(sweep(499.0f, 10.0f, 1.0f, 1000)), ChirpError::kOk);
  EXPECT_EQ(validate(sweep(-1.0f, 10.0f, 1.0f, 1000)), ChirpError::kBadFrequency);
}

TEST(Chirp, RejectsZeroOrNegativeDuration) {
  EXPECT_EQ(validate(sweep(1.0f, 10.0f, 0.0f, 1000)), ChirpError::kBadDuration);
  EXPECT_EQ(validate(sweep(1.0f, 10.0f, -1.0f, 1000)), ChirpError::kBadDuration);
  EXPECT_EQ(validate(sweep(1.0f, 10.0f, 0.001f, 1000)), ChirpError::kBadDuration);  // one sample
}

TEST(Chirp, RejectsNaNAndInfinity) {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float inf = std::numeric_limits<float>::infinity();
  ChirpParams p = sweep(1.0f, 10.0f, 1.0f, 1000);
  p.amplitude = nan;
  EXPECT_EQ(validate(p), ChirpError::kNonFinite);
  p = sweep(1.0f, 10.0f, 1.0f, 1000);
  p.offset = inf;
  EXPECT_EQ(validate(p), ChirpError::kNonFinite);
  EXPECT_EQ(validate(sweep(nan, 10.0f, 1.0f, 1000)), ChirpError::kNonFinite);
  EXPECT_EQ(validate(sweep(1.0f, 10.0f, nan, 1000)), ChirpError::kNonFinite);
}

TEST(Chirp, RejectsDecimateZeroRepeatZeroAndBadFades) {
  ChirpParams p = sweep(1.0f, 10.0f, 1.0f, 1000);
  p.decimate = 0;
  EXPECT_EQ(validate(p), ChirpError::kBadDecimate);
  p = sweep(1.0f, 10.0f, 1.0f, 1000);
  p.repeat = 0;
  EXPECT_EQ(validate(p), ChirpError::kBadRepeat);
  p = sweep(1.0f, 10.0f, 1.0f, 1000);
  p.fade_s = 0.6f;
  EXPECT_EQ(validate(p), ChirpError::kBadFade);
  p = sweep(1.0f, 10.0f, 1.0f, 1000);
  p.settle_s = -0.1f;
  EXPECT_EQ(validate(p), ChirpError::kBadSettle);
  p = sweep(1.0f, 10.0f, 1.0f, 1000);
  p.amplitude = -1.0f;
  EXPECT_EQ(validate(p), ChirpError::kBadAmplitude);
  EXPECT_EQ(validate(sweep(1.0f, 10.0f, 1.0f, 0)), ChirpError::kBadSampleRate);
}

TEST(Chirp, RejectsAnExcitationLongerThan2To31Samples) {
  ChirpParams p = sweep(1.0f, 10.0f, 60000.0f, 50000);
  p.repeat = 1000;
  EXPECT_EQ(validate(p), ChirpError::kTooLong);
}

TEST(Chirp, EveryErrorHasAName) {
  for (int e = 0; e <= static_cast<int>(ChirpError::kTooLong); ++e) {
    EXPECT_STRNE(to_string(static_cast<ChirpError>(e)), "unknown chirp error");
  }
}

}  // namespace
}  // namespace sea::device
