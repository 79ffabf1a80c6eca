// Logs of the virtual SEA's physics (sea::plant::Plant, an integrator independent of the identification's own
// friction model) with friction switched on, for the friction tests and benches: sea-chirp's sweep (a linear chirp
// with a raised-cosine fade, after a settle at rest) recorded as the virtual SEA does it, y = measure(); apply(u);
// advance(T), with white sensor noise of `noise_fraction` of the noise-free output's spread (the identification
// tests' 5 %). Header-only (tests/bench includes it as "../identify/friction_data.hpp").
#pragma once

#include <Eigen/Dense>
#include <cmath>
#include <cstdint>
#include <numbers>

#include "sea/identify/preprocess.hpp"
#include "sea/plant/plant.hpp"

namespace sea::identify::testing {

struct FrictionLog {
  double amplitude = 50.0;  // u units
  double f0_hz = 0.1, f1_hz = 20.0;
  double duration_s = 60.0;  // of the sweep (sea-chirp's default)
  double fade_s = 1.0, settle_s = 1.0;
  double sample_rate_hz = 1000.0;
  double noise_fraction = 0.05;
  plant::FrictionLaw friction;
  uint64_t seed = 42;
};

// sea-chirp's u at sample k.
inline double friction_log_input(const FrictionLog& c, int k) {
  const double t = k / c.sample_rate_hz - c.settle_s;
  if (t < 0.0 || t > c.duration_s) return 0.0;
  const double rate = (c.f1_hz - c.f0_hz) / c.duration_s;
  const double edge = std::min(t, c.duration_s - t);
  const double fade =
      c.fade_s > 0.0 && edge < c.fade_s ? 0.5 * (1.0 - std::cos(std::numbers::pi * edge / c.fade_s)) : 1.0;
  return c.amplitude * fade * std::sin(2.0 * std::numbers::pi * (c.f0_hz * t + 0.5 * rate * t * t));
}

// The paper plant with `friction`; y_clean (when given) gets the noise-free output.
inline Signals make_friction_log(const FrictionLog& c, Eigen::VectorXd* y_clean = nullptr) {
  const int n = static_cast<int>(std::lround((c.settle_s + c.duration_s) * c.sample_rate_hz));
  const double dt = 1.0 / c.sample_rate_hz;
  plant::PlantConfig pc = plant::PlantConfig::paper();
  pc.friction = c.friction;
  auto run = [&](double noise_std, Eigen::VectorXd* y) {
    plant::PlantConfig q = pc;
    q.noise_std = noise_std;
    plant::Plant p(q, c.seed);
    y->resize(n);
    for (int k = 0; k < n; ++k) {
      (*y)(k) = p.measure();
      p.apply(friction_log_input(c, k));
      p.advance(dt);
    }
  };
  Eigen::VectorXd clean, noisy;
  run(0.0, &clean);
  const double spread = std::sqrt((clean.array() - clean.mean()).square().mean());
  run(c.noise_fraction * spread, &noisy);
  if (y_clean) *y_clean = clean;
  Signals s;
  s.source = "virtual SEA";
  for (int k = 0; k < n; ++k) {
    s.t.push_back(k * dt);
    s.u.push_back(friction_log_input(c, k));
    s.y.push_back(noisy(k));
  }
  return s;
}

}  // namespace sea::identify::testing
