// The plant's input delay (PlantConfig::input_delay_s): the command acts input_delay_s after its apply(), as the
// identified G(s) e^{-s tau} says, for a whole number of samples and for a fraction of one.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>

#include "sea/lti/simulate.hpp"
#include "sea/plant/plant.hpp"

namespace sea::plant {
namespace {

constexpr double kT = 1e-3;

Eigen::VectorXd chirp(int n) {
  Eigen::VectorXd u(n);
  for (int k = 0; k < n; ++k) {
    const double t = k * kT;
    u(k) = 50.0 * std::sin(2.0 * std::numbers::pi * (0.1 * t + 10.0 * t * t / (2.0 * n * kT)));
  }
  return u;
}

Eigen::VectorXd run(Plant& plant, const Eigen::VectorXd& u, double dt_s) {
  Eigen::VectorXd y(u.size());
  for (Eigen::Index k = 0; k < u.size(); ++k) {
    y(k) = plant.measure();
    plant.apply(u(k));
    plant.advance(dt_s);
  }
  return y;
}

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
