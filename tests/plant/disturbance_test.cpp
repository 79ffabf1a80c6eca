#include "sea/plant/disturbance.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace sea::plant {
namespace {

TEST(Disturbance, NoneIsZero) {
  Disturbance d;
  EXPECT_EQ(d.value(0.0), 0.0);
  EXPECT_EQ(d.value(100.0), 0.0);
}

TEST(Disturbance, StepStartsAtStartTimeAndEndsAfterDuration) {
  Disturbance d({.kind = DisturbanceKind::kStep, .amplitude = 200.0, .start_s = 1.0, .duration_s = 2.0});
  EXPECT_EQ(d.value(0.999), 0.0);
  EXPECT_EQ(d.value(1.0), 200.0);
  // A clock that summed 1000 steps of 1 ms lands a hair below 1 s: still the onset.
  double t = 0.0;
  for (int i = 0; i < 1000; ++i) t += 1e-3;
  EXPECT_EQ(d.value(t), 200.0);
  EXPECT_EQ(d.value(2.9), 200.0);
  EXPECT_EQ(d.value(3.0), 0.0);
}

TEST(Disturbance, SineHasItsAmplitudeAndFrequency) {
  Disturbance d({.kind = DisturbanceKind::kSine, .amplitude = 5.0, .start_s = 0.5, .frequency_hz = 2.0});
  EXPECT_EQ(d.value(0.4), 0.0);
  EXPECT_NEAR(d.value(0.5 + 0.125), 5.0, 1e-12);  // a quarter period after the start
  EXPECT_NEAR(d.value(0.5 + 0.25), 0.0, 1e-12);
}

TEST(Disturbance, RandomIsHeldRepeatableAndHasTheGivenStd) {
  const DisturbanceConfig c{.kind = DisturbanceKind::kRandom, .amplitude = 3.0, .hold_s = 0.01};
  Disturbance a(c, 7);
  Disturbance b(c, 7);
  Disturbance other(c, 8);
  // Sampled at different rates, a and b still see the same held values.
  double sum = 0.0, sum2 = 0.0;
  int differ = 0;
  const int n = 20000;
  for (int i = 0; i < n; ++i) {
    const double t = (static_cast<double>(i) + 0.5) * 0.01;
    const double fine = b.value(t - 0.004);
    const double va = a.value(t);
    EXPECT_EQ(b.value(t), va);
    EXPECT_EQ(fine, va);
    if (other.value(t) != va) ++differ;
    sum += va;
    sum2 += va * va;
  }
  const double mean = sum / n;
  const double std = std::sqrt(sum2 / n - mean * mean);
  EXPECT_NEAR(std, 3.0, 0.06);
  EXPECT_NEAR(mean, 0.0, 0.07);
  EXPECT_GT(differ, n / 2);
  a.reset();
  Disturbance fresh(c, 7);
  EXPECT_EQ(a.value(0.123), fresh.value(0.123));
}

}  // namespace
}  // namespace sea::plant
