// Cost of the numerics sea_identify and sea_lti take from libraries (issue 12): the Welch H1 estimate on a
// typical log (30 000 samples at 1 kHz, default segments of 2048, 28 of them), the FFT it runs per segment, the
// matrix exponential of c2d_zoh's augmented matrix and of srivc's filter matrices.
// Run: <builddir>/tests/bench/numerics_bench --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <random>

#include "sea/identify/frf.hpp"
#include "sea/lti/discretize.hpp"

namespace {

Eigen::VectorXd uniform_noise(Eigen::Index n, unsigned seed) {
  std::mt19937 rng(seed);
  Eigen::VectorXd x(n);
  for (Eigen::Index k = 0; k < n; ++k) x(k) = static_cast<double>(rng()) / 4294967296.0 - 0.5;
  return x;
}

// A resonant second-order response to white noise, 5 % output noise.
void BM_EstimateFrf(benchmark::State& state) {
  const Eigen::Index n = state.range(0);
  const Eigen::VectorXd u = uniform_noise(n, 1), v = uniform_noise(n, 2);
  Eigen::VectorXd y = Eigen::VectorXd::Zero(n);
  for (Eigen::Index k = 2; k < n; ++k) {
    y(k) = 1.6 * y(k - 1) - 0.8 * y(k - 2) + 0.3 * u(k - 1) + 0.1 * u(k - 2) + 0.05 * v(k);
  }
  for (auto _ : state) benchmark::DoNotOptimize(sea::identify::estimate_frf(u, y, 1e-3));
}

void BM_WelchPsd(benchmark::State& state) {
  const Eigen::VectorXd x = uniform_noise(state.range(0), 3);
  for (auto _ : state) benchmark::DoNotOptimize(sea::identify::welch_psd(x, 1e-3, 2048));
}

void BM_Fft(benchmark::State& state) {
  const Eigen::VectorXd x = uniform_noise(state.range(0), 4);
  Eigen::VectorXcd spectrum;
  for (auto _ : state) {
    sea::identify::fft_real(x, &spectrum);
    benchmark::DoNotOptimize(spectrum.data());
  }
}

// exp of a state-space block of the given order (a stable chain with couplings), scaled by T = 1 ms as the
// callers do.
void BM_Expm(benchmark::State& state) {
  const Eigen::Index n = state.range(0);
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(n, n);
  for (Eigen::Index i = 0; i < n; ++i) {
    a(i, i) = -5.0 * static_cast<double>(i + 1);
    if (i + 1 < n) a(i, i + 1) = 30.0;
    if (i > 0) a(i, i - 1) = -2.0;
  }
  a *= 1e-3;
  for (auto _ : state) benchmark::DoNotOptimize(sea::lti::expm(a));
}

}  // namespace

BENCHMARK(BM_EstimateFrf)->Arg(30000)->Arg(60000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_WelchPsd)->Arg(30000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Fft)->Arg(2048)->Arg(4096)->Arg(3000)->Arg(4099)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Expm)->Arg(3)->Arg(6)->Unit(benchmark::kMicrosecond);

BENCHMARK_MAIN();
