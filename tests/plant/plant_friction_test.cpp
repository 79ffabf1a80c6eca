// The piecewise physics of the virtual SEA (plant.hpp): stick-slip located inside the sub-step, the backlash's
// dead zone and the asymmetric viscous damping, checked against hand-computed cases and for convergence.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <vector>

#include "../device/allocation_counter.hpp"
#include "sea/plant/plant.hpp"

namespace sea::plant {
namespace {

constexpr double kT = 1e-3;

// A bare mass (no spring, no damping): the cases below are then sums a person can check.
PlantConfig bare_mass(double mass_kg, const FrictionLaw& friction) {
  PlantConfig c;
  c.mass_kg = mass_kg;
  c.damping_n_s_per_m = 0.0;
  c.stiffness_n_per_m = 0.0;
  c.friction = friction;
  return c;
}

// y at every sample of the paper plant with `friction` under a 0.5 -> 8 Hz chirp of amplitude 50 and a
// slow offset (so the screw sticks, slips and reverses many times), at the given sub-step.
std::vector<double> chirp_response(const FrictionLaw& friction, double substep_s, int samples = 3000) {
  PlantConfig c = PlantConfig::paper();
  c.friction = friction;
  c.friction_substep_s = substep_s;
  Plant plant(c);
  std::vector<double> y;
  y.reserve(static_cast<size_t>(samples));
  const double duration_s = samples * kT;
  for (int k = 0; k < samples; ++k) {
    const double t = k * kT;
    const double phase = 2.0 * std::numbers::pi * (0.5 * t + (8.0 - 0.5) * t * t / (2.0 * duration_s));
    plant.apply(50.0 * std::sin(phase) + 10.0 * std::sin(2.0 * std::numbers::pi * 0.7 * t));
    plant.advance(kT);
    y.push_back(plant.true_output());
  }
  return y;
}

double max_abs_difference(const std::vector<double>& a, const std::vector<double>& b) {
  double d = 0.0;
  for (size_t k = 0; k < a.size(); ++k) d = std::max(d, std::abs(a[k] - b[k]));
  return d;
}

double max_abs(const std::vector<double>& a) {
  double m = 0.0;
  for (double v : a) m = std::max(m, std::abs(v));
  return m;
}

TEST(PlantStickSlip, ARampBreaksAMassAwayAtTheSampleItExceedsStictionAndItStopsWhereCoulombSaysSo) {
  // m = 2 kg, F_c = 5 N (+) / 3 N (-), F_st = 3 N (breakaway 8 N / 6 N), no Stribeck curve: once moving the
  // friction is F_c. u_k = 0.125 k N (exact in binary): u = 8 N at k = 64 still holds (a force at the level
  // holds), k = 65 breaks away.
  const FrictionLaw law{5.0, 3.0, 3.0, 0.0};
  for (double substep_s : {1e-4, 1e-5}) {
    PlantConfig c = bare_mass(2.0, law);
    c.friction_substep_s = substep_s;
    Plant plant(c);
    double p = 0.0;
    double v = 0.0;
    for (int k = 0; k <= 80; ++k) {
      const double u = 0.125 * k;
      plant.apply(u);
      plant.advance(kT);
      if (k <= 64) {
        ASSERT_EQ(plant.state()(0), 0.0) << k;
        ASSERT_EQ(plant.state()(1), 0.0) << k;
        continue;
      }
      // Sliding: a = (u - F_c) / m held over the sample.
      const double a = (u - 5.0) / 2.0;
      p += v * kT + 0.5 * a * kT * kT;
      v += a * kT;
      ASSERT_NEAR(plant.state()(1), v, 1e-12) << k;
      ASSERT_NEAR(plant.state()(0), p, 1e-14) << k;
    }
    // Released: friction alone decelerates it at F_c / m; it stops after v m / F_c and sticks there for good.
    const double stop_after_s = v * 2.0 / 5.0;
    const double stop_at_m = p + v * v * 2.0 / (2.0 * 5.0);
    const int stop_sample = static_cast<int>(std::ceil(stop_after_s / kT));
    for (int k = 1; k <= 200; ++k) {
      plant.apply(0.0);
      plant.advance(kT);
      if (k < stop_sample) {
        ASSERT_GT(plant.state()(1), 0.0) << k;
      } else {
        ASSERT_EQ(plant.state()(1), 0.0) << k;
        ASSERT_NEAR(plant.state()(0), stop_at_m, 1e-12) << k;
      }
    }
    // The other way the breakaway is F_c- + F_st = 6 N: 5.9 N holds, 6.1 N moves it (asymmetric).
    for (int k = 0; k < 100; ++k) {
      plant.apply(-5.9);
      plant.advance(kT);
      ASSERT_EQ(plant.state()(1), 0.0) << k;
    }
    plant.apply(-6.1);
    plant.advance(kT);
    EXPECT_NEAR(plant.state()(1), -(6.1 - 3.0) / 2.0 * kT, 1e-13);
  }
}

TEST(PlantStickSlip, TheTrajectoryConvergesAsTheSubStepShrinks) {
  // Coulomb friction with stiction is piecewise linear between events: every piece is exact, so 1e-4 s and
  // 1e-5 s sub-steps agree to rounding and the event grid. The Stribeck curve is held per sub-step with a
  // midpoint correction: second order.
  const FrictionLaw coulomb_stiction{15.0, 12.0, 10.0, 0.0};
  const std::vector<double> a = chirp_response(coulomb_stiction, 1e-4);
  const std::vector<double> b = chirp_response(coulomb_stiction, 1e-5);
  const double scale = max_abs(b);
  EXPECT_GT(scale, 0.2);
  EXPECT_LT(max_abs_difference(a, b), 1e-9 * scale);
  std::printf("coulomb+stiction: max|y| %.4g, max|dy| 1e-4 vs 1e-5: %.3g\n", scale, max_abs_difference(a, b));

  const FrictionLaw stribeck{15.0, 12.0, 10.0, 0.05};
  const std::vector<double> c = chirp_response(stribeck, 1e-4);
  const std::vector<double> d = chirp_response(stribeck, 1e-5);
  const std::vector<double> e = chirp_response(stribeck, 1e-3);
  const double fine = max_abs_difference(c, d);
  EXPECT_LT(fine, 1e-5 * max_abs(d));
  // Ten times the sub-step, roughly a hundred times the error (second order), at least ten.
  EXPECT_GT(max_abs_difference(e, d), 10.0 * fine);
  std::printf("stribeck: max|y| %.4g, max|dy| 1e-4 vs 1e-5: %.3g, 1e-3 vs 1e-5: %.3g\n", max_abs(d), fine,
              max_abs_difference(e, d));
}

TEST(PlantStickSlip, AMassThatStopsStaysExactlyStillWithoutChattering) {
  // The paper plant with 15 N of Coulomb friction, released from a large command to one inside the friction
  // band of where it came to rest: it stops once and then holds v = 0 exactly at every sample.
  PlantConfig c = PlantConfig::paper();
  c.friction = FrictionLaw{15.0, 15.0, 5.0, 0.02};
  Plant plant(c);
  for (int k = 0; k < 3000; ++k) {
    plant.apply(k < 1000 ? 100.0 : 70.0);
    plant.advance(kT);
  }
  const double rest = plant.state()(0);
  int moving_samples = 0;
  for (int k = 0; k < 2000; ++k) {
    plant.apply(70.0 + 5.0 * std::sin(2.0 * std::numbers::pi * 2.0 * k * kT));  // within the band
    plant.advance(kT);
    moving_samples += plant.state()(1) != 0.0 ? 1 : 0;
    ASSERT_EQ(plant.state()(0), rest) << k;
  }
  EXPECT_EQ(moving_samples, 0);
}

TEST(PlantStickSlip, ASlowRampSlidesWithoutStoppingOnceItBreaksAwayWithoutStiction) {
  // Coulomb friction alone and an overdamped mass: after the breakaway the velocity keeps its sign (a model
  // that chatters would show stops and restarts).
  PlantConfig c = PlantConfig::paper();
  c.friction = FrictionLaw::coulomb(15.0);
  Plant plant(c);
  int stops_after_breakaway = 0;
  bool moving = false;
  for (int k = 0; k < 5000; ++k) {
    plant.apply(2.0 * k * kT * 10.0);  // 20 N/s
    plant.advance(kT);
    const double v = plant.state()(1);
    if (v != 0.0) moving = true;
    if (moving && v <= 0.0) ++stops_after_breakaway;
  }
  EXPECT_TRUE(moving);
  EXPECT_EQ(stops_after_breakaway, 0);
}

TEST(PlantStickSlip, StribeckFrictionMakesARampedSpringMassStickAndSlip) {
  // Breakaway at F_c + F_st = 25 N, sliding friction near 15 N: each slip overshoots, the mass stops, and the
  // ramp has to build the force up again (20 N more, 1 s): stuck and sliding stretches alternate.
  PlantConfig c = PlantConfig::paper();
  c.damping_n_s_per_m = 2.0;  // lightly damped, so a slip overshoots
  c.friction = FrictionLaw{15.0, 15.0, 10.0, 0.01};
  Plant plant(c);
  int slips = 0;
  int shortest_stick = 1 << 30;
  int stick = 0;
  bool was_moving = false;
  for (int k = 0; k < 6000; ++k) {
    plant.apply(20.0 * k * kT);  // 20 N/s: slower than a slip's own speed, so each slip ends in a stop
    plant.advance(kT);
    const bool moving = plant.state()(1) != 0.0;
    if (moving && !was_moving) {
      ++slips;
      if (slips > 1) shortest_stick = std::min(shortest_stick, stick);
    }
    stick = moving ? 0 : stick + 1;
    was_moving = moving;
  }
  EXPECT_GE(slips, 4);
  std::printf("stick-slip: %d slips, shortest stick %d samples\n", slips, shortest_stick);
  EXPECT_GE(shortest_stick, 100);  // a good part of a second stuck between slips, not a chatter from sample to sample
}

TEST(PlantBacklash, TheSpringTakesUpOnlyWhenTheMassHasCrossedHalfTheGap) {
  // A frictionless undamped mass at rest in the middle of a 2 mm gap, pushed by u_k = 0.5 k N: y stays 0
  // exactly until the mass has travelled 1 mm, then the spring is engaged.
  PlantConfig c;
  c.mass_kg = 2.0;
  c.damping_n_s_per_m = 0.0;
  c.stiffness_n_per_m = 1000.0;
  c.backlash_m = 2e-3;
  Plant plant(c);
  double p = 0.0;
  double v = 0.0;
  int contact_sample = -1;
  for (int k = 0; k < 200 && contact_sample < 0; ++k) {
    const double u = 0.5 * k;
    plant.apply(u);
    plant.advance(kT);
    p += v * kT + 0.5 * u / 2.0 * kT * kT;
    v += u / 2.0 * kT;
    if (p > 1e-3) {
      contact_sample = k;
    } else {
      ASSERT_EQ(plant.true_output(), 0.0) << k;
      ASSERT_NEAR(plant.state()(0), p, 1e-15) << k;
    }
  }
  ASSERT_GT(contact_sample, 10);
  EXPECT_GT(plant.true_output(), 0.0);
  EXPECT_LT(plant.true_output(), p - 1e-3 + 1e-12);  // the spring is pushing back from the edge on
}

TEST(PlantBacklash, ASlowTriangleShowsTheDeadBandInYAgainstU) {
  // The paper plant with 0.02 of play under a 0.1 Hz triangle of amplitude 50: around each reversal of the force
  // the mass crosses the gap, and y reads exactly 0 while u moves on through a band; once the spring is
  // engaged again the deflection obeys the linear plant's own equation, so away from the reversals y is the
  // play-free plant's (its transient from the crossing decays with the slow pole).
  PlantConfig c = PlantConfig::paper();
  c.backlash_m = 0.02;
  Plant plant(c);
  Plant linear(PlantConfig::paper());
  const int samples = 20000;
  int stretches = 0;
  int zero_run = 0;
  double p_before_run = 0.0;
  double u_at_run_start = 0.0;
  double smallest_band = 1e9;
  double prev_p = 0.0;
  for (int k = 0; k < samples; ++k) {
    const double t = k * kT;
    const double phase = std::fmod(t + 2.5, 10.0) / 10.0;  // starts at u = 0 going up
    const double u = 50.0 * (phase < 0.5 ? 4.0 * phase - 1.0 : 3.0 - 4.0 * phase);
    plant.apply(u);
    linear.apply(u);
    plant.advance(kT);
    linear.advance(kT);
    if (plant.true_output() == 0.0) {
      if (zero_run == 0) {
        p_before_run = prev_p;
        u_at_run_start = u;
      }
      ++zero_run;
    } else if (zero_run > 0) {
      if (k > 1000) {  // the first crossing starts from the middle of the gap
        ++stretches;
        smallest_band = std::min(smallest_band, std::abs(u - u_at_run_start));
        EXPECT_NEAR(std::abs(plant.state()(0) - p_before_run), c.backlash_m, 0.2 * c.backlash_m) << k;
      }
      zero_run = 0;
    }
    prev_p = plant.state()(0);
    if (k % 250 == 0 && std::abs(u) > 40.0) {
      EXPECT_NEAR(plant.true_output(), linear.true_output(), 0.01 * std::abs(linear.true_output())) << k;
    }
  }
  EXPECT_EQ(stretches, 3);         // reversals at 5, 10, 15 s
  EXPECT_GT(smallest_band, 0.25);  // a band of u in which y does not respond
  std::printf("backlash 0.02: dead band in u at the reversals >= %.3g\n", smallest_band);
}

TEST(PlantBacklash, ZeroBacklashAndSymmetricDampingAreBitIdenticalToTheLinearPlant) {
  PlantConfig plain = PlantConfig::paper();
  PlantConfig zero = plain;
  zero.backlash_m = 0.0;
  zero.damping_negative_n_s_per_m = zero.damping_n_s_per_m;  // the same b both ways
  ASSERT_FALSE(zero.piecewise());
  Plant a(plain);
  Plant b(zero);
  for (int k = 0; k < 2000; ++k) {
    const double u = 50.0 * std::sin(0.01 * k * k * kT);
    a.apply(u);
    b.apply(u);
    a.advance(kT);
    b.advance(kT);
    ASSERT_EQ(a.true_output(), b.true_output()) << k;
  }
}

TEST(PlantDamping, TheNegativeDirectionHasItsOwnViscousDamping) {
  // A bare mass with b+ = 2, b- = 4 N s/m under +-1 N reaches its terminal velocity 1 / b in each direction.
  PlantConfig c = bare_mass(1.0, FrictionLaw{});
  c.damping_n_s_per_m = 2.0;
  c.damping_negative_n_s_per_m = 4.0;
  Plant plant(c);
  for (int k = 0; k < 10000; ++k) {
    plant.apply(1.0);
    plant.advance(kT);
  }
  EXPECT_NEAR(plant.state()(1), 0.5, 1e-6);
  for (int k = 0; k < 10000; ++k) {
    plant.apply(-1.0);
    plant.advance(kT);
  }
  EXPECT_NEAR(plant.state()(1), -0.25, 1e-6);
  EXPECT_DOUBLE_EQ(c.a1(), 2.0);  // the ideal G uses the +p damping
}

TEST(PlantStickSlip, AStepAllocatesNothingOnceItsDiscretizationsAreMade) {
  PlantConfig c = PlantConfig::paper();
  c.friction = FrictionLaw{15.0, 12.0, 10.0, 0.02};
  c.backlash_m = 0.01;
  c.damping_negative_n_s_per_m = 40.0;
  c.fast_mode_hz = 60.0;
  c.drift_std_y_per_sqrt_s = 0.01;
  c.sensor_steps = {{0.5, 0.1}};
  Plant plant(c);
  auto drive = [&](int samples) {
    for (int k = 0; k < samples; ++k) {
      plant.measure();
      plant.apply(60.0 * std::sin(2.0 * std::numbers::pi * 3.0 * plant.time_s()));
      plant.advance(kT);
    }
  };
  drive(3000);  // every mode, level and event kind met once
  const uint64_t before = device::testing::allocation_count();
  drive(3000);
  EXPECT_EQ(device::testing::allocation_count(), before);
}

}  // namespace
}  // namespace sea::plant
