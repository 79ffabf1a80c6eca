#include "sea/plant/plant.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <set>

#include "sea/lti/simulate.hpp"
#include "support/paper.hpp"

namespace paper = sea::test::paper;

namespace sea::plant {
namespace {

constexpr double kT = 1e-3;  // 1 kHz, the paper's device rate

// A linear chirp 0.1 -> 20 Hz over the given number of samples, amplitude 50.
Eigen::VectorXd chirp(int n) {
  Eigen::VectorXd u(n);
  const double duration_s = n * kT;
  for (int k = 0; k < n; ++k) {
    const double t = k * kT;
    u(k) = 50.0 * std::sin(2.0 * std::numbers::pi * (0.1 * t + (20.0 - 0.1) * t * t / (2.0 * duration_s)));
  }
  return u;
}

// Drives the plant with u in the documented order and returns the measurements.
Eigen::VectorXd run(Plant& plant, const Eigen::VectorXd& u, double dt_s = kT) {
  Eigen::VectorXd y(u.size());
  for (Eigen::Index k = 0; k < u.size(); ++k) {
    y(k) = plant.measure();
    plant.apply(u(k));
    plant.advance(dt_s);
  }
  return y;
}

TEST(Plant, IdealPlantEqualsTheZohSimulationOfThePapersGOverAChirp) {
  Plant plant(PlantConfig::paper());
  const Eigen::VectorXd u = chirp(10000);
  const Eigen::VectorXd y = run(plant, u);
  const lti::TransferFunction g = *lti::make_transfer_function({paper::kB0}, {1.0, paper::kA1, paper::kA0});
  const Eigen::VectorXd expected = lti::simulate_zoh(g, u, kT);
  for (Eigen::Index k = 0; k < u.size(); ++k) {
    ASSERT_NEAR(y(k), expected(k), 1e-9) << "sample " << k;
  }
  EXPECT_NEAR(plant.time_s(), 10.0, 1e-9);
}

TEST(Plant, IdealTransferFunctionIsThePapersG) {
  const lti::TransferFunction g = Plant(PlantConfig::paper()).ideal_transfer_function();
  ASSERT_EQ(g.order(), 2);
  EXPECT_NEAR(g.num(0), paper::kB0, 1e-15);
  EXPECT_NEAR(g.den(1), paper::kA1, 1e-13);
  EXPECT_NEAR(g.den(2), paper::kA0, 1e-13);
}

TEST(Plant, StepDisturbanceOf200SettlesAtTheDcGainTimes200) {
  PlantConfig c = PlantConfig::paper();
  c.disturbance = {.kind = DisturbanceKind::kStep, .amplitude = 200.0, .start_s = 1.0};
  Plant plant(c);
  for (int k = 0; k < 1000; ++k) {
    EXPECT_EQ(plant.disturbance(), 0.0) << k;
    plant.apply(0.0);
    plant.advance(kT);
  }
  EXPECT_EQ(plant.true_output(), 0.0);
  EXPECT_EQ(plant.disturbance(), 200.0);  // from the step that starts at t = 1 s
  // The slow pole (-2.64 /s) decays to 1e-9 of the step in 8 s.
  for (int k = 0; k < 8000; ++k) {
    plant.apply(0.0);
    plant.advance(kT);
  }
  EXPECT_NEAR(plant.true_output(), paper::kB0 * 200.0 / paper::kA0, 1e-8);
}

TEST(Plant, DisturbanceAddsToTheInput) {
  // x' = A x + B (u + d): u = -d cancels it exactly.
  PlantConfig c = PlantConfig::paper();
  c.disturbance = {.kind = DisturbanceKind::kSine, .amplitude = 30.0, .frequency_hz = 3.0};
  Plant plant(c);
  for (int k = 0; k < 2000; ++k) {
    plant.apply(-plant.disturbance());
    plant.advance(kT);
    ASSERT_NEAR(plant.true_output(), 0.0, 1e-15);
  }
}

TEST(Plant, SetDisturbanceStartsItsClockNow) {
  Plant plant(PlantConfig::paper());
  for (int k = 0; k < 500; ++k) plant.advance(kT);
  plant.set_disturbance({.kind = DisturbanceKind::kStep, .amplitude = 200.0, .start_s = 1.0});
  for (int k = 0; k < 1000; ++k) {
    ASSERT_EQ(plant.disturbance(), 0.0) << k;
    plant.advance(kT);
  }
  EXPECT_EQ(plant.disturbance(), 200.0);
}

TEST(Plant, SaturationClampsTheAppliedInput) {
  PlantConfig c = PlantConfig::paper();
  c.u_max = 100.0;
  Plant plant(c);
  plant.apply(250.0);
  EXPECT_EQ(plant.applied_input(), 100.0);
  EXPECT_EQ(plant.commanded_input(), 250.0);
  EXPECT_TRUE(plant.saturated());
  plant.apply(-1e9);
  EXPECT_EQ(plant.applied_input(), -100.0);
  plant.apply(99.0);
  EXPECT_EQ(plant.applied_input(), 99.0);
  EXPECT_FALSE(plant.saturated());
  // The output is that of the clamped input.
  Plant clamped(c);
  Plant ideal(PlantConfig::paper());
  for (int k = 0; k < 3000; ++k) {
    clamped.apply(500.0);
    ideal.apply(100.0);
    clamped.advance(kT);
    ideal.advance(kT);
  }
  EXPECT_DOUBLE_EQ(clamped.true_output(), ideal.true_output());
}

TEST(Plant, NonFiniteCommandActsAsZero) {
  Plant plant(PlantConfig::paper());
  plant.apply(std::nan(""));
  plant.advance(kT);
  EXPECT_EQ(plant.applied_input(), 0.0);
  EXPECT_EQ(plant.true_output(), 0.0);
}

TEST(Plant, SensorNoiseHasTheConfiguredStdAndIsRepeatableBySeed) {
  PlantConfig c = PlantConfig::paper();
  c.noise_std = 0.01;
  Plant a(c, 42);
  Plant b(c, 42);
  Plant other(c, 43);
  const int n = 20000;
  double sum = 0.0, sum2 = 0.0;
  int same_as_other = 0;
  for (int k = 0; k < n; ++k) {
    const double ya = a.measure();
    EXPECT_EQ(b.measure(), ya);
    if (other.measure() == ya) ++same_as_other;
    sum += ya;
    sum2 += ya * ya;
  }
  const double mean = sum / n;
  EXPECT_NEAR(std::sqrt(sum2 / n - mean * mean), 0.01, 0.0002);
  EXPECT_NEAR(mean, 0.0, 0.0003);
  EXPECT_EQ(same_as_other, 0);
  // reset() replays the same noise.
  a.reset();
  Plant fresh(c, 42);
  for (int k = 0; k < 10; ++k) EXPECT_EQ(a.measure(), fresh.measure());
}

TEST(Plant, QuantizationStepIsRangeOverTwoToTheBits) {
  PlantConfig c = PlantConfig::paper();
  c.adc_bits = 12;
  c.adc_range = 20.0;
  const double q = 20.0 / 4096.0;
  Plant plant(c);
  std::set<long> codes;
  const Eigen::VectorXd y = run(plant, chirp(3000));
  for (Eigen::Index k = 0; k < y.size(); ++k) {
    const double code = y(k) / q;
    ASSERT_NEAR(code, std::round(code), 1e-9);
    codes.insert(std::lround(code));
  }
  EXPECT_GT(codes.size(), 20u);  // the chirp crosses many codes
  // Each reading is the nearest code to the true output: error within half a step.
  Plant ideal(PlantConfig::paper());
  const Eigen::VectorXd y_true = run(ideal, chirp(3000));
  for (Eigen::Index k = 0; k < y.size(); ++k) ASSERT_LE(std::abs(y(k) - y_true(k)), q / 2 + 1e-12);
}

TEST(Plant, AdcClipsAtTheEndsOfItsRange) {
  PlantConfig c = PlantConfig::paper();
  c.adc_bits = 8;
  c.adc_range = 2.0;  // [-1, 1)
  Plant plant(c);
  for (int k = 0; k < 5000; ++k) {
    plant.apply(1000.0);  // y -> 13.9
    plant.advance(kT);
  }
  EXPECT_DOUBLE_EQ(plant.measure(), 127.0 * 2.0 / 256.0);
  for (int k = 0; k < 5000; ++k) {
    plant.apply(-1000.0);
    plant.advance(kT);
  }
  EXPECT_DOUBLE_EQ(plant.measure(), -1.0);
}

TEST(Plant, OneSampleDelayShiftsTheMeasurementByExactlyOneSample) {
  PlantConfig c = PlantConfig::paper();
  c.adc_bits = 14;
  c.adc_range = 4.0;
  Plant direct(c);
  c.one_sample_delay = true;
  Plant delayed(c);
  const Eigen::VectorXd u = chirp(2000);
  const Eigen::VectorXd y0 = run(direct, u);
  const Eigen::VectorXd y1 = run(delayed, u);
  EXPECT_EQ(y1(0), 0.0);
  for (Eigen::Index k = 1; k < u.size(); ++k) ASSERT_EQ(y1(k), y0(k - 1)) << k;
  EXPECT_EQ(delayed.true_output(), direct.true_output());  // the physics is not delayed
}

TEST(Plant, FrictionMakesASmallInputProduceNoMotion) {
  PlantConfig c = PlantConfig::paper();
  c.friction = sea::plant::FrictionLaw::coulomb(5.0);  // N; u is in N (input_gain 1)
  Plant plant(c);
  for (int k = 0; k < 2000; ++k) {
    plant.apply(4.9 * std::sin(0.01 * k));
    plant.advance(kT);
    ASSERT_EQ(plant.true_output(), 0.0) << k;
    ASSERT_EQ(plant.state()(1), 0.0);
  }
}

TEST(Plant, FrictionStopsALargerStepInsideTheStictionBand) {
  PlantConfig c = PlantConfig::paper();
  c.friction = sea::plant::FrictionLaw::coulomb(5.0);
  Plant plant(c);
  for (int k = 0; k < 10000; ++k) {
    plant.apply(50.0);
    plant.advance(kT);
  }
  // At rest, k x = u - F_c +- (static band): sliding from below, the overdamped mass creeps up to
  // the kinetic-friction equilibrium (u - F_c) / k and stays there, short of the frictionless u /
  // k.
  const double k_n_per_m = c.stiffness_n_per_m;
  const double x = plant.state()(0);
  EXPECT_NEAR(x, (50.0 - 5.0) / k_n_per_m, 1e-6);
  EXPECT_LT(std::abs(plant.state()(1)), 1e-6);
  // Releasing the command to u = 48: the spring force change (2 N) is inside the friction band: no
  // motion.
  const double before = plant.true_output();
  for (int k = 0; k < 3000; ++k) {
    plant.apply(48.0);
    plant.advance(kT);
  }
  EXPECT_NEAR(plant.true_output(), before, 1e-6);
  EXPECT_EQ(plant.state()(1), 0.0);
}

TEST(Plant, FastModeMakesItFourthOrderAndLeavesTheDcGainUnchanged) {
  PlantConfig c = PlantConfig::paper();
  c.fast_mode_hz = 60.0;
  c.fast_mode_damping = 0.3;
  Plant plant(c);
  const lti::TransferFunction g = plant.ideal_transfer_function();
  EXPECT_EQ(g.order(), 4);
  EXPECT_EQ(plant.state().size(), 4);
  EXPECT_NEAR(g.dc_gain(), paper::kB0 / paper::kA0, 1e-15);
  for (int k = 0; k < 8000; ++k) {
    plant.apply(10.0);
    plant.advance(kT);
  }
  EXPECT_NEAR(plant.true_output(), 10.0 * paper::kB0 / paper::kA0, 1e-8);
  // And the plant's response equals the ZOH simulation of its 4th-order G.
  Plant fresh(c);
  const Eigen::VectorXd u = chirp(4000);
  const Eigen::VectorXd y = run(fresh, u);
  const Eigen::VectorXd expected = lti::simulate_zoh(g, u, kT);
  // Relative 1e-8: the 4th-order canonical form has coefficients up to wn^2 a0 ~ 7e6, which costs
  // digits.
  for (Eigen::Index k = 0; k < u.size(); ++k) ASSERT_NEAR(y(k), expected(k), 1e-8) << k;
}

TEST(Plant, FastModeChangesTheHighFrequencyResponse) {
  PlantConfig c = PlantConfig::paper();
  c.fast_mode_hz = 30.0;
  c.fast_mode_damping = 0.2;
  const lti::TransferFunction g4 = Plant(c).ideal_transfer_function();
  const lti::TransferFunction g2 = Plant(PlantConfig::paper()).ideal_transfer_function();
  const std::complex<double> s(0.0, 2.0 * std::numbers::pi * 30.0);
  EXPECT_NEAR(std::abs(g4.eval(s)) / std::abs(g2.eval(s)), 1.0 / (2.0 * 0.2), 1e-9);
}

TEST(Plant, CanonicalStateIsThePapersX1AndX2) {
  Plant plant(PlantConfig::paper());
  for (int k = 0; k < 300; ++k) {
    plant.apply(20.0);
    plant.advance(kT);
  }
  // Same input through the paper's realization: x1 = y / b0.
  const Eigen::Vector2d z = plant.canonical_state();
  EXPECT_NEAR(z(0), plant.true_output() / paper::kB0, 1e-12);
  Plant next = plant;
  next.advance(1e-6);
  EXPECT_NEAR(z(1), (next.canonical_state()(0) - z(0)) / 1e-6, 1e-3 * std::abs(z(1)) + 1e-6);
}

TEST(Plant, ResetReplaysTheSameRun) {
  PlantConfig c = PlantConfig::paper();
  c.noise_std = 0.01;
  c.disturbance = {.kind = DisturbanceKind::kRandom, .amplitude = 20.0, .hold_s = 0.02};
  Plant plant(c, 5);
  const Eigen::VectorXd u = chirp(1000);
  const Eigen::VectorXd first = run(plant, u);
  plant.reset();
  EXPECT_EQ(plant.time_s(), 0.0);
  const Eigen::VectorXd second = run(plant, u);
  for (Eigen::Index k = 0; k < u.size(); ++k) ASSERT_EQ(first(k), second(k));
}

TEST(Plant, WorksWithAnyStepSize) {
  // 4 kHz and 250 Hz steps land on the same trajectory at common instants.
  Plant fine(PlantConfig::paper());
  Plant coarse(PlantConfig::paper());
  fine.apply(30.0);
  coarse.apply(30.0);
  for (int k = 0; k < 100; ++k) {
    coarse.advance(4e-3);
    for (int i = 0; i < 16; ++i) fine.advance(2.5e-4);
    ASSERT_NEAR(fine.true_output(), coarse.true_output(), 1e-12);
  }
}

}  // namespace
}  // namespace sea::plant

namespace sea::plant {
namespace {

TEST(Plant, DisturbanceIsHeldOverEachStepAtItsValueAtTheStepStart) {
  // A step at 1.0005 s with 1 ms samples first acts over the step that starts at 1.001 s.
  PlantConfig c = PlantConfig::paper();
  c.disturbance = {.kind = DisturbanceKind::kStep, .amplitude = 200.0, .start_s = 1.0005};
  Plant disturbed(c);
  Plant reference(PlantConfig::paper());
  for (int k = 0; k < 1001; ++k) {
    disturbed.advance(kT);
    reference.advance(kT);
  }
  EXPECT_EQ(disturbed.true_output(), 0.0);
  for (int k = 0; k < 500; ++k) {
    disturbed.advance(kT);
    reference.apply(200.0);  // the same force applied as an input from the same instant
    reference.advance(kT);
    ASSERT_NEAR(disturbed.true_output(), reference.true_output(), 1e-12) << k;
  }
}

TEST(Plant, FrictionWithTheFastModeStillHoldsASmallInput) {
  PlantConfig c = PlantConfig::paper();
  c.friction = sea::plant::FrictionLaw::coulomb(5.0);
  c.fast_mode_hz = 50.0;
  c.fast_mode_damping = 0.2;  // the motor force rings past the command; still below the friction
  Plant plant(c);
  for (int k = 0; k < 2000; ++k) {
    plant.apply(k < 1000 ? 2.0 : -2.0);  // peaks: 2 * 1.53 = 3.1 N, then -2 - 4 * 0.53 = -4.1 N
    plant.advance(kT);
    ASSERT_EQ(plant.true_output(), 0.0) << k;
  }
  // A large command breaks it away and it settles near the kinetic-friction equilibrium.
  for (int k = 0; k < 10000; ++k) {
    plant.apply(60.0);
    plant.advance(kT);
  }
  EXPECT_NEAR(plant.state()(0), (60.0 - 5.0) / c.stiffness_n_per_m, 1e-4);
}

TEST(Plant, RandomDisturbanceDoesNotDependOnTheNoiseSetting) {
  PlantConfig quiet = PlantConfig::paper();
  quiet.disturbance = {.kind = DisturbanceKind::kRandom, .amplitude = 10.0, .hold_s = 0.005};
  PlantConfig noisy = quiet;
  noisy.noise_std = 0.05;
  Plant a(quiet, 3);
  Plant b(noisy, 3);
  for (int k = 0; k < 1000; ++k) {
    (void)b.measure();
    ASSERT_EQ(a.disturbance(), b.disturbance());
    a.advance(kT);
    b.advance(kT);
  }
  EXPECT_EQ(a.true_output(), b.true_output());
}

// The plant's input delay (PlantConfig::input_delay_s): the command acts input_delay_s after its apply(), as the
// identified G(s) e^{-s tau} says, for a whole number of samples and for a fraction of one.
TEST(PlantInputDelay, AWholeNumberOfSamplesEqualsTheZohSimulationWithThatDelay) {
  PlantConfig cfg = PlantConfig::paper();
  cfg.input_delay_s = 0.03;  // 30 samples, a delay of the size sea-identify finds
  Plant plant(cfg);
  const Eigen::VectorXd u = chirp(4000);
  const Eigen::VectorXd y = run(plant, u, kT);
  const Eigen::VectorXd ref = lti::simulate_zoh(plant.ideal_transfer_function(), u, kT, 30);
  EXPECT_EQ(y.head(31).cwiseAbs().maxCoeff(), 0.0);  // nothing arrives before 30 ms
  EXPECT_LT((y - ref).cwiseAbs().maxCoeff(), 1e-9 * ref.cwiseAbs().maxCoeff());
}

TEST(PlantInputDelay, AFractionOfASampleSwitchesTheHeldInputInsideTheStep) {
  // 2.5 samples: the same plant at T/2 with each command held for two half steps, delayed by 5 half steps.
  PlantConfig cfg = PlantConfig::paper();
  cfg.input_delay_s = 2.5 * kT;
  Plant delayed(cfg);
  Plant fine(PlantConfig::paper());
  const Eigen::VectorXd u = chirp(3000);
  Eigen::VectorXd u_half = Eigen::VectorXd::Zero(2 * u.size());
  for (Eigen::Index k = 0; k < u.size(); ++k) {
    if (2 * k + 5 < u_half.size()) u_half(2 * k + 5) = u(k);
    if (2 * k + 6 < u_half.size()) u_half(2 * k + 6) = u(k);
  }
  const Eigen::VectorXd y = run(delayed, u, kT);
  const Eigen::VectorXd y_half = run(fine, u_half, 0.5 * kT);
  double worst = 0.0;
  for (Eigen::Index k = 0; k < u.size(); ++k) worst = std::max(worst, std::fabs(y(k) - y_half(2 * k)));
  EXPECT_LT(worst, 1e-9 * y.cwiseAbs().maxCoeff());
  EXPECT_GT(y.cwiseAbs().maxCoeff(), 0.01);
}

TEST(PlantInputDelay, ResetEmptiesTheCommandsOnTheirWay) {
  PlantConfig cfg = PlantConfig::paper();
  cfg.input_delay_s = 0.005;
  Plant plant(cfg);
  plant.apply(100.0);
  plant.advance(kT);
  plant.reset();
  for (int k = 0; k < 20; ++k) {
    plant.apply(0.0);
    plant.advance(kT);
  }
  EXPECT_EQ(plant.true_output(), 0.0);
}

TEST(PlantInputDelay, ValidateRefusesANegativeNonFiniteOrTooLongDelayByName) {
  for (const double bad : {-1e-3, std::nan(""), std::numeric_limits<double>::infinity(), kMaxInputDelayS * 2.0}) {
    PlantConfig cfg = PlantConfig::paper();
    cfg.input_delay_s = bad;
    const auto r = cfg.validate();
    ASSERT_FALSE(r) << bad;
    EXPECT_NE(r.error().message.find("input_delay_s"), std::string::npos) << r.error().message;
  }
}

}  // namespace
}  // namespace sea::plant
