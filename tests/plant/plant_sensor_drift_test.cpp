// The drifting sensor (plant_config.hpp): a random-walk offset and offset steps on y.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "sea/plant/plant.hpp"

namespace sea::plant {
namespace {

constexpr double kT = 1e-3;

TEST(PlantSensorDrift, TheRandomWalksVarianceGrowsAsDriftSquaredTimesTime) {
  // 1000 plants (seeds), the offset read at 0.1, 0.4 and 1.6 s. Each offset is a sum of independent
  // N(0, drift^2 T) increments: N(0, drift^2 t). With n = 1000 the mean of squares over drift^2 t is
  // chi^2_n / n: mean 1, standard deviation sqrt(2 / n) = 0.045; the bound 0.22 is five of them (a false alarm
  // about once in 10^6 for a seed set; the seeds are fixed, so it is deterministic).
  PlantConfig c = PlantConfig::paper();
  c.drift_std_y_per_sqrt_s = 0.05;
  const int n = 1000;
  const int checkpoints[] = {100, 400, 1600};
  double sum_sq[3] = {0.0, 0.0, 0.0};
  for (int seed = 1; seed <= n; ++seed) {
    Plant plant(c, static_cast<uint64_t>(seed));
    int next = 0;
    for (int k = 1; k <= 1600; ++k) {
      plant.advance(kT);
      if (k == checkpoints[next]) {
        const double offset = plant.measure() - plant.true_output();  // no noise, no ADC: the offset alone
        ASSERT_EQ(offset, plant.sensor_offset());
        sum_sq[next++] += offset * offset;
      }
    }
  }
  for (int i = 0; i < 3; ++i) {
    const double t_s = checkpoints[i] * kT;
    const double ratio = sum_sq[i] / n / (c.drift_std_y_per_sqrt_s * c.drift_std_y_per_sqrt_s * t_s);
    EXPECT_NEAR(ratio, 1.0, 5.0 * std::sqrt(2.0 / n)) << "t = " << t_s;
  }
}

TEST(PlantSensorDrift, StepsAppearAtTheirTimesAndAddUp) {
  PlantConfig c = PlantConfig::paper();
  c.sensor_steps = {{0.25, 0.5}, {0.1, -0.2}};  // any order
  Plant plant(c);
  for (int k = 0; k <= 400; ++k) {
    const double t = plant.time_s();
    const double expected = (t >= 0.1 - 1e-9 ? -0.2 : 0.0) + (t >= 0.25 - 1e-9 ? 0.5 : 0.0);
    ASSERT_DOUBLE_EQ(plant.measure() - plant.true_output(), expected) << k;
    plant.apply(10.0);
    plant.advance(kT);
  }
  plant.reset();  // the steps count from the plant's clock: a reset starts them over
  EXPECT_EQ(plant.sensor_offset(), 0.0);
}

TEST(PlantSensorDrift, SwitchingDriftOnChangesNothingElse) {
  // The walk has its own stream: the noise, the random disturbance and the physics are bit-identical.
  PlantConfig quiet = PlantConfig::paper();
  quiet.noise_std = 0.01;
  quiet.disturbance = {.kind = DisturbanceKind::kRandom, .amplitude = 20.0, .hold_s = 0.01};
  PlantConfig drifting = quiet;
  drifting.drift_std_y_per_sqrt_s = 0.1;
  Plant a(quiet, 7);
  Plant b(drifting, 7);
  double largest_offset = 0.0;
  for (int k = 0; k < 3000; ++k) {
    const double ya = a.measure();
    const double yb = b.measure();
    ASSERT_NEAR(yb - b.sensor_offset(), ya, 1e-12) << k;
    largest_offset = std::max(largest_offset, std::abs(b.sensor_offset()));
    const double u = 30.0 * std::sin(2.0 * std::numbers::pi * k * kT);
    a.apply(u);
    b.apply(u);
    a.advance(kT);
    b.advance(kT);
    ASSERT_EQ(a.true_output(), b.true_output());
    ASSERT_EQ(a.disturbance(), b.disturbance());
  }
  EXPECT_GT(largest_offset, 0.01);
  // And a reset replays the same walk.
  const double end_offset = b.sensor_offset();
  b.reset();
  for (int k = 0; k < 3000; ++k) b.advance(kT);
  EXPECT_EQ(b.sensor_offset(), end_offset);
}

}  // namespace
}  // namespace sea::plant
