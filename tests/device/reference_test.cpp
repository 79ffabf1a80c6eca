#include "sea/device/reference.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <initializer_list>
#include <limits>

namespace sea::device {
namespace {

constexpr double kPi = 3.14159265358979323846;
const ReferenceTable kNoTable{};

ReferenceParams params(ReferenceKind kind, float amplitude, float f_hz, float start_s, float offset) {
  return ReferenceParams{kind, amplitude, f_hz, start_s, offset, 0.0f};
}

// r(t) at a time, exactly or to 4 ulps (EXPECT_FLOAT_EQ).
struct Sample {
  double t_s;
  float r;
};
enum class Match { kExact, kFloat };

// p (with its table) validates at 1 kHz and gives each sample's r at its time.
void expect_samples(const ReferenceParams& p, const ReferenceTable& table, std::initializer_list<Sample> samples,
                    Match match) {
  ASSERT_EQ(validate(p, table, 1000), ReferenceError::kOk);
  for (const Sample& s : samples) {
    if (match == Match::kExact) {
      EXPECT_EQ(reference_value(p, table, 1000, s.t_s), s.r) << "t = " << s.t_s;
    } else {
      EXPECT_FLOAT_EQ(reference_value(p, table, 1000, s.t_s), s.r) << "t = " << s.t_s;
    }
  }
}

TEST(Reference, StepsFromTheOffsetAtTheStartTime) {
  expect_samples(params(ReferenceKind::kStep, 1.0f, 0.0f, 0.5f, 0.2f), kNoTable,
                 {{0.0, 0.2f}, {0.499, 0.2f}, {0.5, 1.2f}, {100.0, 1.2f}}, Match::kExact);
}

TEST(Reference, ZeroIsTheOffsetThroughout) {
  const auto p = params(ReferenceKind::kZero, 5.0f, 0.0f, 0.0f, 0.0f);
  EXPECT_EQ(reference_value(p, kNoTable, 1000, 3.0), 0.0f);
}

TEST(Reference, SineMatchesTheFormulaAfterAnHour) {
  const auto p = params(ReferenceKind::kSine, 2.0f, 3.7f, 1.0f, 0.5f);
  ASSERT_EQ(validate(p, kNoTable, 1000), ReferenceError::kOk);
  for (const double t : {1.0, 1.01, 17.3, 3600.123}) {
    const double want = 0.5 + 2.0 * std::sin(2.0 * kPi * static_cast<double>(3.7f) * (t - 1.0));
    EXPECT_NEAR(reference_value(p, kNoTable, 1000, t), want, 1e-5) << t;
  }
}

TEST(Reference, SquareIsHighForTheFirstHalfPeriod) {
  expect_samples(params(ReferenceKind::kSquare, 1.0f, 2.0f, 0.0f, 0.0f), kNoTable,
                 {{0.0, 1.0f}, {0.2, 1.0f}, {0.3, -1.0f}, {0.55, 1.0f}}, Match::kExact);
}

TEST(Reference, TableInterpolatesLinearlyAndHoldsItsEnds) {
  ReferenceTable table;
  table.count = 3;
  table.points[0] = {1.0f, 0.0f};
  table.points[1] = {2.0f, 4.0f};
  table.points[2] = {4.0f, 0.0f};
  expect_samples(params(ReferenceKind::kTable, 0.0f, 0.0f, 0.0f, 1.0f), table,
                 {{0.5, 1.0f}, {1.5, 3.0f}, {3.0, 3.0f}, {9.0, 1.0f}}, Match::kFloat);
}

TEST(Reference, RejectsBadKindFrequencyTimesAndTables) {
  EXPECT_EQ(validate(params(static_cast<ReferenceKind>(9), 1, 1, 0, 0), kNoTable, 1000), ReferenceError::kBadKind);
  EXPECT_EQ(validate(params(ReferenceKind::kSine, 1, 0, 0, 0), kNoTable, 1000), ReferenceError::kBadFrequency);
  EXPECT_EQ(validate(params(ReferenceKind::kSine, 1, 500, 0, 0), kNoTable, 1000), ReferenceError::kBadFrequency);
  EXPECT_EQ(validate(params(ReferenceKind::kStep, 1, 0, -1, 0), kNoTable, 1000), ReferenceError::kBadStart);
  EXPECT_EQ(validate(params(ReferenceKind::kStep, std::numeric_limits<float>::quiet_NaN(), 0, 0, 0), kNoTable, 1000),
            ReferenceError::kNonFinite);
  EXPECT_EQ(validate(params(ReferenceKind::kTable, 0, 0, 0, 0), kNoTable, 1000), ReferenceError::kBadTable);
  ReferenceTable backwards;
  backwards.count = 2;
  backwards.points[0] = {1.0f, 0.0f};
  backwards.points[1] = {1.0f, 1.0f};
  EXPECT_EQ(validate(params(ReferenceKind::kTable, 0, 0, 0, 0), backwards, 1000), ReferenceError::kBadTable);
  ReferenceParams negative = params(ReferenceKind::kStep, 1, 0, 0, 0);
  negative.duration_s = -1.0f;
  EXPECT_EQ(validate(negative, kNoTable, 1000), ReferenceError::kBadDuration);
}

ReferenceParams chirp(float amplitude, float f0_hz, float f1_hz, float sweep_s, float start_s, float offset) {
  ReferenceParams p = params(ReferenceKind::kChirp, amplitude, f0_hz, start_s, offset);
  p.frequency_end_hz = f1_hz;
  p.sweep_s = sweep_s;
  return p;
}

TEST(Reference, ChirpFollowsTheSweepFormulaAndRepeatsEverySweep) {
  // sea-run --reference chirp:0.5,0.5,5,4@1 with an offset: r = offset + A sin(2 pi (f0 s + (f1 - f0) s^2 /
  // (2 T))), s = (t - t0) modulo T.
  const ReferenceParams p = chirp(0.5f, 0.5f, 5.0f, 4.0f, 1.0f, 0.1f);
  ASSERT_EQ(validate(p, kNoTable, 1000), ReferenceError::kOk);
  const ReferenceGenerator gen(p, 1000);
  double worst = 0.0;
  for (uint32_t k = 0; k < 20000; ++k) {
    const double t = k / 1000.0;
    double want = 0.1;
    if (t >= 1.0) {
      const double s = std::fmod(t - 1.0, 4.0);
      want += 0.5 * std::sin(2.0 * kPi * (0.5 * s + (5.0 - 0.5) * s * s / (2.0 * 4.0)));
    }
    worst = std::max(worst, std::fabs(static_cast<double>(gen.value(k, kNoTable)) - want));
    EXPECT_EQ(reference_value(p, kNoTable, 1000, t), gen.value(k, kNoTable));
  }
  EXPECT_LT(worst, 1e-6);
  EXPECT_EQ(gen.value(999, kNoTable), 0.1f);  // before the start: the offset
}

TEST(Reference, SineAndSquareAreThoseOfTheDoublePhaseTheyReplace) {
  // Before the fixed-point phase: cycles = (k / fs - start_s) f in double, reduced to [0, 1).
  const ReferenceParams sine = params(ReferenceKind::kSine, 2.0f, 3.7f, 0.1f, 0.5f);
  const ReferenceParams square = params(ReferenceKind::kSquare, 1.0f, 0.3f, 0.25f, 0.0f);
  const ReferenceGenerator gen_sine(sine, 1000), gen_square(square, 1000);
  for (uint32_t k = 0; k < 3600000; k += 7) {
    const double t = k / 1000.0;
    for (const ReferenceParams* p : {&sine, &square}) {
      double cycles = (t - static_cast<double>(p->start_s)) * static_cast<double>(p->frequency_hz);
      cycles -= std::floor(cycles);
      const float got = (p == &sine ? gen_sine : gen_square).value(k, kNoTable);
      if (t < static_cast<double>(p->start_s)) {
        ASSERT_EQ(got, p->offset) << k;
      } else if (p == &sine) {
        ASSERT_NEAR(got, 0.5f + 2.0f * std::sin(6.28318530717958647692f * static_cast<float>(cycles)), 4e-6) << k;
      } else if (std::fabs(cycles - 0.5) > 1e-9 && cycles > 1e-9) {  // not at an edge
        ASSERT_EQ(got, cycles < 0.5 ? 1.0f : -1.0f) << k;
      }
    }
  }
}

TEST(Reference, RefusesAChirpAboveNyquistOrShorterThanTwoSamples) {
  EXPECT_EQ(validate(chirp(1, 0.5f, 499.0f, 4, 0, 0), kNoTable, 1000), ReferenceError::kOk);
  EXPECT_EQ(validate(chirp(1, 0.5f, 500.0f, 4, 0, 0), kNoTable, 1000), ReferenceError::kBadFrequency);
  EXPECT_EQ(validate(chirp(1, 0.5f, 600.0f, 4, 0, 0), kNoTable, 1000), ReferenceError::kBadFrequency);
  EXPECT_EQ(validate(chirp(1, 0.0f, 5.0f, 4, 0, 0), kNoTable, 1000), ReferenceError::kBadFrequency);
  EXPECT_EQ(validate(chirp(1, 0.5f, -5.0f, 4, 0, 0), kNoTable, 1000), ReferenceError::kBadFrequency);
  EXPECT_EQ(validate(chirp(1, 0.5f, 5.0f, 0.0f, 0, 0), kNoTable, 1000), ReferenceError::kBadSweep);
  EXPECT_EQ(validate(chirp(1, 0.5f, 5.0f, 0.001f, 0, 0), kNoTable, 1000), ReferenceError::kBadSweep);
  EXPECT_EQ(validate(chirp(1, 0.5f, 5.0f, 3e6f, 0, 0), kNoTable, 1000), ReferenceError::kBadSweep);
  const float inf = std::numeric_limits<float>::infinity();
  EXPECT_EQ(validate(chirp(1, 0.5f, inf, 4, 0, 0), kNoTable, 1000), ReferenceError::kNonFinite);
  EXPECT_EQ(validate(chirp(1, 0.5f, 5.0f, std::numeric_limits<float>::quiet_NaN(), 0, 0), kNoTable, 1000),
            ReferenceError::kNonFinite);
  EXPECT_STREQ(to_string(ReferenceError::kBadSweep),
               "chirp sweep must last at least two samples and below 2^31 samples");
}

TEST(Reference, CountsTheSamplesOfAFiniteRun) {
  ReferenceParams p = params(ReferenceKind::kStep, 1, 0, 0, 0);
  p.duration_s = 2.5f;
  EXPECT_EQ(reference_sample_count(p, 1000), 2500u);
  p.duration_s = 0.0f;
  EXPECT_EQ(reference_sample_count(p, 1000), 0u);
  p.duration_s = 0.0001f;  // shorter than a sample: one sample, never "until STOP"
  EXPECT_EQ(reference_sample_count(p, 1000), 1u);
}

}  // namespace
}  // namespace sea::device
