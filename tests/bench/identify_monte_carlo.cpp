// Monte Carlo check of sea-identify's statistics (issue 4): many noise realizations of the paper plant
// G(s) = 0.6945 / (s^2 + 21.57 s + 49.95), each a 60 s linear chirp 0.1-20 Hz (amplitude 100, after 0.5 s
// at rest) sampled at 1 kHz with white output noise of 5 % of the noise-free output's std, fitted the way
// sea-identify fits (fit_transfer_function, 2 poles, 0 zeros, delay searched 0..50 or fixed at 0).
// For each parameter it prints
//   RMSE     sqrt(mean (theta_hat - theta_true)^2) over the runs,
//   CRB      the Cramer-Rao bound sqrt(diag(sigma^2 (J^T J)^-1)), J = d y_sim / d theta at the truth on
//            the same input (central differences of the exact ZOH simulation), sigma the true noise std:
//            no unbiased estimator does better; aim RMSE / CRB <= 1.1,
//   mean std the mean reported 1-sigma, which should match the observed spread,
//   in 1 sigma the share of runs whose truth lies within theta_hat +- reported sigma (aim ~68 %),
// and the share of runs that found delay 0 and converged.
// Run: build/<dir>/tests/bench/identify_monte_carlo [runs=50] [auto|fixed]
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "../identify/chirp_data.hpp"
#include "sea/identify/fit.hpp"
#include "sea/identify/preprocess.hpp"
#include "sea/lti/simulate.hpp"

namespace {

using sea::identify::testing::ChirpLog;

Eigen::VectorXd simulate_theta(const Eigen::Vector3d& th, const Eigen::VectorXd& u, double dt) {
  sea::lti::TransferFunction g;
  g.num = Eigen::VectorXd::Constant(1, th(0));
  g.den = Eigen::Vector3d(1.0, th(1), th(2));
  return sea::lti::simulate_zoh(g, u, dt, 0);
}

}  // namespace

int main(int argc, char** argv) {
  const int runs = argc > 1 ? std::max(2, std::atoi(argv[1])) : 50;
  const bool fixed_delay = argc > 2 && std::strcmp(argv[2], "fixed") == 0;
  const Eigen::Vector3d truth(0.6945, 21.57, 49.95);
  const char* names[] = {"b0", "a1", "a0"};
  ChirpLog c;  // defaults: 60 s, 0.1-20 Hz, 1 kHz, 5 % noise

  // The input and the noise-free output are the same in every run; only the noise changes.
  Eigen::VectorXd y_clean;
  const sea::identify::Signals s0 = sea::identify::testing::make_chirp_log(sea::identify::testing::paper_plant(), c, &y_clean);
  const double dt = 1.0 / c.sample_rate_hz;
  const Eigen::VectorXd u = Eigen::Map<const Eigen::VectorXd>(s0.u.data(), static_cast<Eigen::Index>(s0.u.size()));
  const double noise_std = c.noise_fraction * std::sqrt((y_clean.array() - y_clean.mean()).square().mean());

  // Cramer-Rao bound for white Gaussian output noise: sigma^2 (J^T J)^-1.
  Eigen::MatrixXd jac(u.size(), 3);
  for (int i = 0; i < 3; ++i) {
    const double h = 1e-6 * std::abs(truth(i));
    Eigen::Vector3d p = truth, m = truth;
    p(i) += h;
    m(i) -= h;
    jac.col(i) = (simulate_theta(p, u, dt) - simulate_theta(m, u, dt)) / (2.0 * h);
  }
  const Eigen::Matrix3d crb = noise_std * noise_std * (jac.transpose() * jac).inverse();

  sea::identify::FitOptions options;  // what sea-identify uses by default: --delay auto
  if (fixed_delay) options.delay_samples = 0;
  Eigen::Vector3d sq = Eigen::Vector3d::Zero(), bias = Eigen::Vector3d::Zero(), std_sum = Eigen::Vector3d::Zero();
  Eigen::Vector3i inside = Eigen::Vector3i::Zero();
  int ok = 0, delay0 = 0, converged = 0;
  for (int r = 0; r < runs; ++r) {
    c.seed = 1000u + static_cast<unsigned>(r);
    const sea::identify::Signals s = sea::identify::testing::make_chirp_log(sea::identify::testing::paper_plant(), c);
    sea::identify::PreprocessOptions po;
    po.offset = sea::identify::OffsetRemoval::kNone;  // the plant has no offsets; removing a noisy one adds error
    auto pre = sea::identify::preprocess(s, po);
    if (!pre) {
      std::fprintf(stderr, "run %d: %s\n", r, pre.error().message.c_str());
      continue;
    }
    auto fit = sea::identify::fit_transfer_function(pre->data, options);
    if (!fit) {
      std::fprintf(stderr, "run %d: %s\n", r, fit.error().message.c_str());
      continue;
    }
    ++ok;
    if (fit->delay_samples == 0) ++delay0;
    if (fit->converged) ++converged;
    for (int i = 0; i < 3; ++i) {
      const double e = fit->theta(i) - truth(i);
      sq(i) += e * e;
      bias(i) += e;
      std_sum(i) += fit->std(i);
      if (std::abs(e) <= fit->std(i)) ++inside(i);
    }
  }
  if (ok == 0) return 1;
  std::printf("Monte Carlo: paper plant, %d of %d runs fitted, 60 s chirp 0.1-20 Hz at 1 kHz, noise std %.4g "
              "(5 %% of the output std), delay %s\n",
              ok, runs, noise_std, fixed_delay ? "fixed 0" : "searched 0..50");
  std::printf("  %-4s %10s %12s %12s %12s %8s %12s %10s\n", "par", "truth", "bias", "RMSE", "CRB", "RMSE/CRB",
              "mean std", "in 1 sigma");
  for (int i = 0; i < 3; ++i) {
    const double rmse = std::sqrt(sq(i) / ok);
    const double bound = std::sqrt(crb(i, i));
    std::printf("  %-4s %10.5g %12.3g %12.4g %12.4g %8.3f %12.4g %9.1f%%\n", names[i], truth(i), bias(i) / ok, rmse,
                bound, rmse / bound, std_sum(i) / ok, 100.0 * inside(i) / ok);
  }
  std::printf("  delay 0 found in %d/%d runs, converged in %d/%d\n", delay0, ok, converged, ok);
  std::printf("(aims: RMSE/CRB <= 1.1; about 68 %% of runs within 1 sigma; with %d runs the 68 %% share has a "
              "standard error of %.0f %%)\n",
              ok, 100.0 * std::sqrt(0.68 * 0.32 / ok));
  return 0;
}
