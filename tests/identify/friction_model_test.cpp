#include "sea/identify/friction_model.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "friction_data.hpp"
#include "sea/identify/oe_model.hpp"
#include "sea/plant/plant.hpp"
#include "support/paper.hpp"

namespace sea::identify {
namespace {

namespace paper = sea::test::paper;
using testing::FrictionLog;
using testing::friction_log_input;

constexpr double kT = 1e-3;

// The first `seconds` of sea-chirp's amplitude-50 sweep (settle 1 s, fade 1 s).
Eigen::VectorXd chirp_input(double seconds, double amplitude = 50.0) {
  FrictionLog c;
  c.amplitude = amplitude;
  const int n = static_cast<int>(seconds / kT);
  Eigen::VectorXd u(n);
  for (int k = 0; k < n; ++k) u(k) = friction_log_input(c, k);
  return u;
}

FrictionModelParameters paper_model(const plant::FrictionLaw& f) {
  FrictionModelParameters p;
  p.b0 = paper::kB0;
  p.a1 = paper::kA1;
  p.a0 = paper::kA0;
  p.friction = f;
  return p;
}

// The virtual SEA's noise-free output on u, integrated at `substep_s`.
Eigen::VectorXd plant_output(const plant::FrictionLaw& f, const Eigen::VectorXd& u, double substep_s) {
  plant::PlantConfig pc = plant::PlantConfig::paper();
  pc.friction = f;
  pc.friction_substep_s = substep_s;
  plant::Plant p(pc);
  Eigen::VectorXd y(u.size());
  for (Eigen::Index k = 0; k < u.size(); ++k) {
    y(k) = p.true_output();
    p.apply(u(k));
    p.advance(kT);
  }
  return y;
}

Eigen::VectorXd model_output(const FrictionModelParameters& p, const Eigen::VectorXd& u, int substeps) {
  Eigen::VectorXd y(u.size());
  EXPECT_TRUE(simulate_friction_model(p, u, kT, y.data(), substeps));
  return y;
}

double max_abs(const Eigen::VectorXd& v) { return v.cwiseAbs().maxCoeff(); }

TEST(FrictionModel, WithoutFrictionIsTheLinearOutputErrorModel) {
  const Eigen::VectorXd u = chirp_input(4.0);
  const Eigen::VectorXd y = model_output(paper_model({}), u, kFrictionSubsteps);
  const OeSimulator lin(OeStructure{}, u, kT);
  const Eigen::VectorXd yl = lin.simulate(Eigen::Vector3d(paper::kB0, paper::kA1, paper::kA0));
  EXPECT_LT(max_abs(y - yl), 1e-12 * max_abs(yl));
}

TEST(FrictionModel, CoulombMatchesTheVirtualSeaIntegratedFinely) {
  // Two independent exact implementations: the Plant integrates event by event (stops located by bisection within
  // each sub-step), the model by the closed form with its stops located to 1e-13 of a sample.
  const Eigen::VectorXd u = chirp_input(3.0);
  const plant::FrictionLaw f = plant::FrictionLaw::coulomb(15.0);
  const Eigen::VectorXd y = model_output(paper_model(f), u, kFrictionSubsteps);
  const Eigen::VectorXd coarse = plant_output(f, u, 1e-4);
  const Eigen::VectorXd fine = plant_output(f, u, 1e-6);
  const double range = max_abs(y);
  EXPECT_GT(range, 0.05);
  EXPECT_LT(max_abs(y - fine), 1e-8 * range);
  EXPECT_LT(max_abs(y - coarse), 1e-8 * range);  // the Plant's sub-step does not matter: both are exact
  // It sticks: some samples in a row with the output unchanged while the input moves.
  int held = 0;
  for (Eigen::Index k = 1200; k < y.size(); ++k) held += y(k) == y(k - 1) && u(k) != u(k - 1);
  EXPECT_GT(held, 100);
}

TEST(FrictionModel, StictionAndStribeckMatchTheVirtualSeaIntegratedFinely) {
  const Eigen::VectorXd u = chirp_input(3.0);
  const plant::FrictionLaw f{10.0, 10.0, 8.0, 0.1};
  const Eigen::VectorXd y = model_output(paper_model(f), u, kFrictionSubsteps);
  const Eigen::VectorXd fine = plant_output(f, u, 1e-6);
  EXPECT_LT(max_abs(y - fine), 5e-4 * max_abs(y));
}

TEST(FrictionModel, AsymmetricCoulombMatchesTheVirtualSea) {
  const Eigen::VectorXd u = chirp_input(3.0);
  const plant::FrictionLaw f{12.0, 6.0, 0.0, 0.0};
  const Eigen::VectorXd y = model_output(paper_model(f), u, kFrictionSubsteps);
  const Eigen::VectorXd fine = plant_output(f, u, 1e-6);
  EXPECT_LT(max_abs(y - fine), 2e-4 * max_abs(y));
}

TEST(FrictionModel, StribeckSimulationConvergesUnderSubStepRefinement) {
  const Eigen::VectorXd u = chirp_input(4.0);
  const plant::FrictionLaw f{10.0, 10.0, 8.0, 0.1};
  const Eigen::VectorXd y8 = model_output(paper_model(f), u, kFrictionSubsteps);
  const Eigen::VectorXd y16 = model_output(paper_model(f), u, 16);
  const Eigen::VectorXd y64 = model_output(paper_model(f), u, 64);
  EXPECT_LT(max_abs(y8 - y64), 1e-6 * max_abs(y64));
  // Fourth order: halving the step cuts the error by about 16.
  EXPECT_LT(max_abs(y16 - y64), 0.25 * max_abs(y8 - y64) + 1e-14);
}

TEST(FrictionModel, StaysStuckBelowTheBreakaway) {
  // A constant input below the breakaway force never moves the mass; one just above it does.
  Eigen::VectorXd u = Eigen::VectorXd::Constant(500, 14.9);
  const plant::FrictionLaw f{10.0, 10.0, 5.0, 0.0};
  EXPECT_EQ(max_abs(model_output(paper_model(f), u, 8)), 0.0);
  u.setConstant(15.1);
  EXPECT_GT(max_abs(model_output(paper_model(f), u, 8)), 0.0);
}

TEST(FrictionModel, RefusesAnUnstableModelOrANegativeLevel) {
  const Eigen::VectorXd u = chirp_input(0.5);
  Eigen::VectorXd y(u.size());
  FrictionModelParameters p = paper_model(plant::FrictionLaw::coulomb(1.0));
  p.a1 = -1.0;
  EXPECT_FALSE(simulate_friction_model(p, u, kT, y.data()));
  p = paper_model(plant::FrictionLaw::coulomb(-1.0));
  EXPECT_FALSE(simulate_friction_model(p, u, kT, y.data()));
}

}  // namespace
}  // namespace sea::identify
