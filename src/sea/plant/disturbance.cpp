#include "sea/plant/disturbance.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <numbers>

namespace sea::plant {
namespace {

// Times within a nanosecond of an edge count as on it: sample clocks built by summing dt drift by
// ~1e-13 s per thousand steps, which must not move a step onset by one whole sample.
constexpr double kEdgeTolS = 1e-9;

}  // namespace

Disturbance::Disturbance(const DisturbanceConfig& config, uint64_t seed) : config_(config), seed_(seed), rng_(seed) {}

void Disturbance::reset() {
  rng_.seed(seed_);
  held_index_ = -1;
  held_value_ = 0.0;
  last_t_s_ = 0.0;
}

double Disturbance::value(double t_s) {
  const DisturbanceConfig& c = config_;
  if (c.kind == DisturbanceKind::kNone) {
    return 0.0;
  }
  const double since_s = t_s - c.start_s;
  if (since_s < -kEdgeTolS) {
    return 0.0;
  }
  if (c.duration_s > 0.0 && since_s >= c.duration_s - kEdgeTolS) {
    return 0.0;
  }
  switch (c.kind) {
    case DisturbanceKind::kNone: return 0.0;
    case DisturbanceKind::kStep: return c.amplitude;
    case DisturbanceKind::kSine:
      return c.amplitude * std::sin(2.0 * std::numbers::pi * c.frequency_hz * std::max(since_s, 0.0));
    case DisturbanceKind::kRandom: {
      assert(t_s >= last_t_s_ - kEdgeTolS && "Disturbance::value: time went backwards");
      last_t_s_ = t_s;
      const auto index = static_cast<int64_t>(std::floor((since_s + kEdgeTolS) / c.hold_s));
      // One standard-normal draw per hold interval, in order, so the sequence does not depend on
      // how often value() is called.
      std::normal_distribution<double> normal(0.0, 1.0);
      while (held_index_ < index) {
        // A fresh distribution per draw: normal_distribution caches its second Box-Muller value,
        // which would make the sequence depend on when the object was created.
        held_value_ = normal(rng_);
        normal.reset();
        ++held_index_;
      }
      return c.amplitude * held_value_;
    }
  }
  return 0.0;
}

}  // namespace sea::plant
