// Cost of the simulated SEA and of the lti basics it stands on. The plant step (measure, apply,
// advance at 1 kHz) is what the virtual SEA and sea-design's closed-loop prediction pay per sample;
// its inverse is the plant's share of "times real time". Run: <builddir>/tests/bench/plant_bench
#include <benchmark/benchmark.h>

#include <cmath>

#include "sea/lti/discretize.hpp"
#include "sea/lti/simulate.hpp"
#include "sea/plant/plant.hpp"
#include "support/paper.hpp"

namespace paper = sea::test::paper;

namespace {

constexpr double kT = 1e-3;

void run_plant(benchmark::State& state, const sea::plant::PlantConfig& config) {
  sea::plant::Plant plant(config, 1);
  double u = 0.0;
  for (auto _ : state) {
    const double y = plant.measure();
    u = 20.0 * std::sin(plant.time_s()) - 5.0 * y;  // a cheap stand-in for a controller
    plant.apply(u);
    plant.advance(kT);
    benchmark::DoNotOptimize(y);
  }
  state.counters["x_real_time"] =
      benchmark::Counter(kT * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}

void BM_PlantStepIdeal(benchmark::State& state) { run_plant(state, sea::plant::PlantConfig::paper()); }

void BM_PlantStepSimJsonDefaults(benchmark::State& state) {
  sea::plant::PlantConfig c = sea::plant::PlantConfig::paper();
  c.u_max = 1000.0;
  c.noise_std = 0.002;
  c.adc_bits = 12;
  c.adc_range = 20.0;
  c.disturbance = {.kind = sea::plant::DisturbanceKind::kStep, .amplitude = 200.0, .start_s = 1.0};
  run_plant(state, c);
}

void BM_PlantStepFastMode(benchmark::State& state) {
  sea::plant::PlantConfig c = sea::plant::PlantConfig::paper();
  c.fast_mode_hz = 60.0;
  run_plant(state, c);
}

void BM_PlantStepFriction(benchmark::State& state) {
  sea::plant::PlantConfig c = sea::plant::PlantConfig::paper();
  c.friction = sea::plant::FrictionLaw::coulomb(2.0);  // 10 sub-steps per sample at the default 0.1 ms
  run_plant(state, c);
}

// configs/sim-ballscrew.json's screw: Coulomb 15 N with a 5 N stiction peak on a Stribeck curve and 5 mm of
// play, under the same drive (it sticks, slips and crosses the gap at every reversal).
void BM_PlantStepBallScrew(benchmark::State& state) {
  sea::plant::PlantConfig c = sea::plant::PlantConfig::paper();
  c.friction = sea::plant::FrictionLaw{15.0, 15.0, 5.0, 0.05};
  c.backlash_m = 0.005;
  run_plant(state, c);
}

// A drifting sensor: one more Gaussian draw per sample.
void BM_PlantStepDriftingSensor(benchmark::State& state) {
  sea::plant::PlantConfig c = sea::plant::PlantConfig::paper();
  c.noise_std = 0.002;
  c.drift_std_y_per_sqrt_s = 0.01;
  c.sensor_steps = {{2.0, 0.1}, {5.0, -0.05}};
  run_plant(state, c);
}

void BM_C2dZohSecondOrder(benchmark::State& state) {
  const sea::lti::TransferFunction g{Eigen::VectorXd::Constant(1, paper::kB0),
                                     Eigen::Vector3d(1.0, paper::kA1, paper::kA0)};
  for (auto _ : state) benchmark::DoNotOptimize(sea::lti::c2d_zoh(g, kT));
}

void BM_SimulateZoh10k(benchmark::State& state) {
  const sea::lti::TransferFunction g{Eigen::VectorXd::Constant(1, paper::kB0),
                                     Eigen::Vector3d(1.0, paper::kA1, paper::kA0)};
  const Eigen::VectorXd u = Eigen::VectorXd::LinSpaced(10000, -1.0, 1.0);
  for (auto _ : state) benchmark::DoNotOptimize(sea::lti::simulate_zoh(g, u, kT));
  state.SetItemsProcessed(state.iterations() * u.size());
}

BENCHMARK(BM_PlantStepIdeal);
BENCHMARK(BM_PlantStepSimJsonDefaults);
BENCHMARK(BM_PlantStepFastMode);
BENCHMARK(BM_PlantStepFriction);
BENCHMARK(BM_PlantStepBallScrew);
BENCHMARK(BM_PlantStepDriftingSensor);
BENCHMARK(BM_C2dZohSecondOrder);
BENCHMARK(BM_SimulateZoh10k);

}  // namespace

BENCHMARK_MAIN();
