#include "sea/device/chirp.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <utility>

namespace sea::device {
namespace {

constexpr double kPi = 3.14159265358979323846;

// The issue's formula in double precision, written independently of chirp.cpp (no fade, no settle).
double reference_chirp(const ChirpParams& p, double t) {
  const double f0 = p.f0_hz, f1 = p.f1_hz, T = p.duration_s;
  return static_cast<double>(p.offset) +
         static_cast<double>(p.amplitude) * std::sin(2.0 * kPi * (f0 * t + (f1 - f0) * t * t / (2.0 * T)));
}

// The chirp as the device computed it before the fixed-point phase (commit 66e71cf's chirp_value: the
// phase in double from t = k / fs), kept here as the yardstick for "the samples did not change".
float double_phase_chirp(const ChirpParams& p, double t_s) {
  const double settle_s = static_cast<double>(p.settle_s);
  const double period_s = static_cast<double>(p.duration_s);
  if (t_s < settle_s) return p.offset;
  double tau_s = t_s - settle_s;
  if (tau_s >= static_cast<double>(p.repeat) * period_s) return p.offset;
  tau_s -= std::floor(tau_s / period_s) * period_s;
  if (tau_s < 0.0) tau_s = 0.0;
  const double f0_hz = static_cast<double>(p.f0_hz);
  const double rate_hz_per_s = (static_cast<double>(p.f1_hz) - f0_hz) / period_s;
  double cycles = tau_s * (f0_hz + 0.5 * rate_hz_per_s * tau_s);
  cycles -= std::floor(cycles);
  const float s = std::sin(6.28318530717958647692f * static_cast<float>(cycles));
  float w = 1.0f;
  if (p.fade_s > 0.0f) {
    const auto tau = static_cast<float>(tau_s);
    const float from_end = p.duration_s - tau;
    const float edge = tau < from_end ? tau : from_end;
    if (edge <= 0.0f) {
      w = 0.0f;
    } else if (edge < p.fade_s) {
      w = 0.5f * (1.0f - std::cos(3.14159265358979323846f * edge / p.fade_s));
    }
  }
  return p.offset + w * p.amplitude * s;
}

// The phase in cycles modulo one at w samples into a sweep, in long double (64-bit mantissa on x86),
// from the float parameters widened exactly.
long double long_double_cycles(float f0, float f1, float sweep_s, uint32_t fs, long double w) {
  const long double a = static_cast<long double>(f0) / fs;
  const long double b = (static_cast<long double>(f1) - f0) / (2.0L * sweep_s * fs * fs);
  const long double c = a * w + b * w * w;
  return c - std::floor(c);
}

// |x - y| modulo one cycle.
long double cycle_distance(long double x, long double y) {
  long double d = std::fabs(x - y);
  return d > 0.5L ? 1.0L - d : d;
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

TEST(SweepPhase, StaysWithinAMillionthOfACycleOfALongDoublePhaseOver600sAt1kHz) {
  // Every sample of a 600 s sweep to just below Nyquist, rising and falling.
  for (const auto& [f0, f1] : {std::pair{0.1f, 499.9f}, std::pair{499.9f, 0.1f}, std::pair{0.37f, 20.0f}}) {
    const SweepPhase phase(f0, f1, 600.0f, 1000);
    long double worst = 0.0L;
    for (uint32_t k = 0; k <= 600000; ++k) {
      const long double got = std::ldexp(static_cast<long double>(phase.cycles_q64(SamplesQ32{k} << 32)), -64);
      worst = std::max(worst, cycle_distance(got, long_double_cycles(f0, f1, 600.0f, 1000, k)));
    }
    EXPECT_LT(worst, 1e-6L) << f0 << " -> " << f1 << " Hz";  // the issue asks for 1e-4
  }
}

TEST(SweepPhase, StaysExactOverTheLongestSweepTheDeviceAllowsAtFractionalPositions) {
  // 2^31 - 1 samples (validate's limit) at 10 kHz, 0.01 -> 4999 Hz: ~5e8 cycles. Positions with a
  // fraction of a sample (a settle or start time that is not a whole number of samples).
  const float sweep_s = 214748.0f;
  const SweepPhase phase(0.01f, 4999.0f, sweep_s, 10000);
  long double worst = 0.0L;
  for (uint64_t k = 0; k < 2147480000u; k += 999983) {
    for (const uint32_t frac : {0u, 0x40000000u, 0xFFFFFFFFu}) {
      const SamplesQ32 w = (k << 32) + frac;
      const long double got = std::ldexp(static_cast<long double>(phase.cycles_q64(w)), -64);
      const long double want =
          long_double_cycles(0.01f, 4999.0f, sweep_s, 10000, k + std::ldexp(static_cast<long double>(frac), -32));
      worst = std::max(worst, cycle_distance(got, want));
    }
  }
  EXPECT_LT(worst, 1e-6L);
}

TEST(Chirp, SamplesAreThoseOfTheDoublePhaseImplementationTheyReplace) {
  // configs/chirp.json's sweep (settle 1 s, fade 1 s, 60 s, 200), and a sweep whose settle and length
  // are not whole samples (0.1 s and 0.7 s as float32), repeated, with an offset.
  ChirpParams quickstart = sweep(0.1f, 20.0f, 60.0f, 1000);
  quickstart.amplitude = 200.0f;
  quickstart.fade_s = 1.0f;
  quickstart.settle_s = 1.0f;
  ChirpParams odd = sweep(3.0f, 120.0f, 0.7f, 1000);
  odd.settle_s = 0.1f;
  odd.repeat = 5;
  odd.offset = -0.25f;
  odd.fade_s = 0.05f;
  for (const ChirpParams& p : {quickstart, odd}) {
    ASSERT_EQ(validate(p), ChirpError::kOk);
    const ChirpGenerator gen(p);
    double worst = 0.0;
    for (uint32_t k = 0; k < gen.sample_count(); ++k) {
      const float before = double_phase_chirp(p, static_cast<double>(k) / p.sample_rate_hz);
      worst = std::max(worst, std::fabs(static_cast<double>(gen.value(k)) - static_cast<double>(before)));
      ASSERT_EQ(gen.value(k) == p.offset, before == p.offset) << k;  // settle and end at the same samples
    }
    EXPECT_LT(worst, 2e-6 * static_cast<double>(p.amplitude)) << p.duration_s;
  }
}

TEST(Chirp, IsTheGeneratorsSampleNearestToTheTime) {
  ChirpParams p = sweep(0.5f, 40.0f, 3.0f, 1000);
  const ChirpGenerator gen(p);
  for (uint32_t k : {0u, 1u, 1234u, 2999u}) {
    EXPECT_EQ(chirp_value(p, k / 1000.0), gen.value(k));
    EXPECT_EQ(chirp_value(p, k / 1000.0 + 0.0004), gen.value(k));
  }
  EXPECT_EQ(chirp_value(p, -1.0), gen.value(0));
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

TEST(SweepPhase, ATinyFallingSweepIsItsStartFrequencyWithoutUndefinedBehaviour) {
  // f1 one float step below f0 over a very long sweep: b * 2^64 is a tiny negative number whose fraction rounds
  // up to a whole step (found by tests/fuzz/device_receive; the conversion was undefined behaviour, which the
  // sanitizer build of this test catches). The phase is then f0 k / fs to within the resolution.
  const float f0 = 1.0f;
  const SweepPhase p(f0, std::nextafter(f0, 0.0f), 1e30f, 1000);
  for (uint64_t k : {uint64_t{1}, uint64_t{250}, uint64_t{999}, uint64_t{123457}}) {
    const double want = std::fmod(static_cast<double>(k) / 1000.0, 1.0);
    const double got = static_cast<double>(p.cycles_q64(k << 32)) * 0x1p-64;
    EXPECT_NEAR(got, want, 1e-9) << k;
  }
}

}  // namespace
}  // namespace sea::device
