// The input-disturbance generator: evaluates a DisturbanceConfig profile at a time. Step and sine
// are pure functions of time; the random profile draws its held Gaussian values from its own seeded
// std::mt19937_64 in time order, so the same seed gives the same d(t) however often or finely it is
// sampled (times must not go backwards between reset() calls; asserted).
#pragma once

#include <cstdint>
#include <random>

#include "sea/plant/plant_config.hpp"

namespace sea::plant {

class Disturbance {
 public:
  explicit Disturbance(const DisturbanceConfig& config = {}, uint64_t seed = 1);

  // d at t_s seconds since the profile's own start (u units).
  double value(double t_s);

  // Back to the beginning (same seed: the same random sequence again).
  void reset();

  const DisturbanceConfig& config() const { return config_; }

 private:
  DisturbanceConfig config_;
  uint64_t seed_;
  std::mt19937_64 rng_;
  int64_t held_index_ = -1;  // index of the random value currently held
  double held_value_ = 0.0;
  double last_t_s_ = 0.0;
};

}  // namespace sea::plant
