// A drifting-sensor log for the drift tests and the drift bench: the paper plant's chirp log (chirp_data.hpp)
// with a seeded random-walk sensor offset and level steps added to y, as a sensor that creeps and jumps does.
// Header-only (tests/bench includes it).
#pragma once

#include <random>
#include <vector>

#include "chirp_data.hpp"

namespace sea::identify::testing {

struct SensorDrift {
  double walk_std_per_sqrt_s = 0.0;              // random-walk offset: std grows as this * sqrt(t)
  std::vector<std::pair<double, double>> steps;  // (time s, height) level steps
  unsigned seed = 1;
};

inline Signals add_sensor_drift(Signals s, const SensorDrift& d) {
  std::mt19937 rng(d.seed + 1000u);
  const double dt = s.t.size() > 1 ? s.t[1] - s.t[0] : 1e-3;
  std::normal_distribution<double> step(0.0, d.walk_std_per_sqrt_s * std::sqrt(dt));
  double level = 0.0;
  for (std::size_t k = 0; k < s.y.size(); ++k) {
    if (k > 0) level += step(rng);
    double jumps = 0.0;
    for (const auto& [t, h] : d.steps) {
      if (s.t[k] >= t) jumps += h;
    }
    s.y[k] += level + jumps;
  }
  return s;
}

// The case on the virtual SEA's paper plant: a 20 s chirp 0.1-20 Hz of amplitude 100 at 1 kHz (5 % sensor
// noise), a sensor that wanders (0.03 /sqrt(s)) and steps by +0.3 at 6.3 s and by -0.25 at 11.8 s.
inline Signals drifting_paper_log(unsigned seed, double walk = 0.03,
                                  std::vector<std::pair<double, double>> steps = {{6.3, 0.3}, {11.8, -0.25}}) {
  ChirpLog c;
  c.duration_s = 20.0;
  c.seed = seed;
  return add_sensor_drift(make_chirp_log(paper_plant(), c), SensorDrift{walk, std::move(steps), seed});
}

}  // namespace sea::identify::testing
