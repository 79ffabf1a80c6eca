#include "sea/design/friction_comp.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

#include "sea/design/design.hpp"
#include "sea/design/prediction.hpp"

namespace sea::design {
namespace {

// P = F P F' + g g' (F stable) by doubling: P_{k+1} = P_k + F_k P_k F_k', F_{k+1} = F_k^2; quadratic
// convergence, 2^60 samples of the series after 60 steps.
Eigen::MatrixXd lyapunov(Eigen::MatrixXd f, const Eigen::VectorXd& g) {
  Eigen::MatrixXd p = g * g.transpose();
  for (int i = 0; i < 60; ++i) {
    const Eigen::MatrixXd next = p + f * p * f.transpose();
    const double change = (next - p).norm();
    p = next;
    f = f * f;
    if (change <= 1e-15 * p.norm()) break;
  }
  return p;
}

}  // namespace

bool compensates(FrictionCompensation mode, const plant::FrictionLaw& friction) {
  const bool has = friction.coulomb_positive > 0.0 || friction.coulomb_negative > 0.0;
  return mode == FrictionCompensation::kOn || (mode == FrictionCompensation::kAuto && has);
}

double velocity_noise_std(const device::ControllerParams& p, double measurement_var) {
  const int n = p.order;
  if (n < 2 || n > device::kMaxOrder || !(measurement_var > 0.0)) return 0.0;
  const double c0 = std::fabs(static_cast<double>(p.c[0]));
  if (p.estimator == device::Estimator::kFilteredDerivative) {
    // |c0| x2 = |(1 - q) (y_k - y_{k-1}) fs + q |c0| x2_{k-1}|: white noise through (1 - q) fs (1 - z^-1) / (1 - q
    // z^-1), whose impulse response has sum h^2 = (1 - q)^2 fs^2 2 / (1 + q).
    const double q = static_cast<double>(p.deriv_pole);
    const double fs = static_cast<double>(p.sample_rate_hz);
    return std::sqrt(measurement_var * 2.0 / (1.0 + q)) * (1.0 - q) * fs;
  }
  if (p.estimator != device::Estimator::kObserver && p.estimator != device::Estimator::kKalmanEso) return 0.0;
  // Current estimator, error e = z - zhat: e+ = (I - L c) A e - L w (w the noise on y); the ESO with the state d.
  const bool eso = p.estimator == device::Estimator::kKalmanEso;
  const int na = eso ? n + 1 : n;
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(na, na);
  Eigen::RowVectorXd c = Eigen::RowVectorXd::Zero(na);
  Eigen::VectorXd l = Eigen::VectorXd::Zero(na);
  for (int i = 0; i < n; ++i) {
    const auto ii = static_cast<size_t>(i);
    for (int j = 0; j < n; ++j) a(i, j) = static_cast<double>(p.a_d[ii][static_cast<size_t>(j)]);
    if (eso) a(i, n) = static_cast<double>(p.b_d[ii]);
    c(i) = static_cast<double>(p.c[ii]);
    l(i) = static_cast<double>(p.observer_l[ii]);
  }
  if (eso) {
    a(n, n) = 1.0;
    l(n) = static_cast<double>(p.eso_l_d);
  }
  Eigen::MatrixXd ilc = -l * c;  // evaluated first: Eigen's lazy (I - l c) a trips -Wnull-dereference
  ilc.diagonal().array() += 1.0;
  const Eigen::MatrixXd f = ilc * a;
  if (!(f.eigenvalues().cwiseAbs().maxCoeff() < 1.0)) return 0.0;  // validate() refuses it anyway
  const Eigen::MatrixXd cov = lyapunov(f, l * std::sqrt(measurement_var));
  return c0 * std::sqrt(std::max(0.0, cov(1, 1)));
}

device::ControllerParams with_friction_compensation(device::ControllerParams p, const plant::FrictionLaw& friction,
                                                    double measurement_var, double share) {
  p.coulomb_positive = static_cast<float>(share * friction.coulomb_positive);
  p.coulomb_negative = static_cast<float>(share * friction.coulomb_negative);
  p.friction_band = static_cast<float>(kFrictionBandSigmas * velocity_noise_std(p, measurement_var));
  return p;
}

Scenario friction_tracking_scenario(const Scenario& stored, double y_max) {
  Scenario track = stored;
  track.name = "reference step (friction compensation)";
  track.disturbance = {};
  if (track.reference_amplitude == 0.0) track.reference_amplitude = 0.1 * y_max;
  track.reference_start_s = 0.5;
  track.duration_s = 3.0;
  return track;
}

void choose_friction_share(Design* d, const plant::PlantConfig& plant, const Scenario& stored) {
  d->friction_trials.clear();
  if (!d->friction_compensated) return;
  const Scenario track = friction_tracking_scenario(stored, d->options.y_max);
  const auto mean_max_e1 = [&](const device::ControllerParams& p, const Scenario& scenario) {
    double sum = 0.0;
    for (int i = 0; i < kFrictionShareSeeds; ++i) {
      Scenario sc = scenario;
      sc.seed = scenario.seed + static_cast<uint64_t>(i);
      sum += trace_metrics(simulate_loop(p, plant, sc)).max_abs_e;
    }
    return sum / kFrictionShareSeeds;
  };
  size_t best = 0;
  for (int i = 1; i <= kFrictionShareSteps; ++i) {
    const double share = static_cast<double>(i) / kFrictionShareSteps;
    const device::ControllerParams p =
        with_friction_compensation(d->params, d->options.friction, d->friction_measurement_var, share);
    d->friction_trials.push_back({share, mean_max_e1(p, stored), mean_max_e1(p, track)});
    if (d->friction_trials.back().cost() <= d->friction_trials[best].cost()) best = d->friction_trials.size() - 1;
  }
  d->friction_share = d->friction_trials[best].share;
  d->options.friction_share = d->friction_share;
  d->params =
      with_friction_compensation(d->params, d->options.friction, d->friction_measurement_var, d->friction_share);
}

}  // namespace sea::design
