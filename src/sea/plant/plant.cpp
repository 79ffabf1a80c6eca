#include "sea/plant/plant.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <numbers>

#include "sea/lti/discretize.hpp"

namespace sea::plant {
namespace {

// The random disturbance gets its own stream so switching sensor noise on or off does not change
// d(t).
uint64_t disturbance_seed(uint64_t seed) {
  uint64_t z = seed + 0x9E3779B97F4A7C15ULL;  // splitmix64 finalizer
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

// Old discretizations kept per plant; a controller uses one dt, a friction sub-step a second one.
constexpr size_t kMaxCachedSteps = 8;

}  // namespace

Plant::Plant(const PlantConfig& config, uint64_t seed)
    : config_(config), seed_(seed), noise_rng_(seed), disturbance_(config.disturbance, disturbance_seed(seed)) {
  assert(config.validate().has_value());
  const double m = config.mass_kg;
  const double k = config.stiffness_n_per_m;
  const double b = config.damping_n_s_per_m;
  const double g_in = config.input_gain;
  const bool fast = config.fast_mode_hz > 0.0;
  const Eigen::Index n = fast ? 4 : 2;
  a_ = Eigen::MatrixXd::Zero(n, n);
  b_ = Eigen::MatrixXd::Zero(n, 2);
  a_(0, 1) = 1.0;
  a_(1, 0) = -k / m;
  a_(1, 1) = -b / m;
  b_(1, 1) = 1.0 / m;  // force column: load (g_in d) and friction act on the mass directly
  if (fast) {
    // f'' = wn^2 (g_in u - f) - 2 zeta wn f': the motor force f lags the command.
    const double wn = 2.0 * std::numbers::pi * config.fast_mode_hz;
    a_(1, 2) = 1.0 / m;
    a_(2, 3) = 1.0;
    a_(3, 2) = -wn * wn;
    a_(3, 3) = -2.0 * config.fast_mode_damping * wn;
    b_(3, 0) = wn * wn * g_in;
  } else {
    b_(1, 0) = g_in / m;
  }
  x_ = Eigen::VectorXd::Zero(n);
  x_next_ = Eigen::VectorXd::Zero(n);
}

void Plant::reset() {
  x_.setZero();
  time_s_ = 0.0;
  commanded_u_ = 0.0;
  applied_u_ = 0.0;
  saturated_ = false;
  delayed_reading_ = 0.0;
  pending_.clear();
  noise_rng_.seed(seed_);
  normal_.reset();
  disturbance_ = Disturbance(config_.disturbance, disturbance_seed(seed_));
  disturbance_t0_s_ = 0.0;
}

void Plant::reseed(uint64_t seed) {
  seed_ = seed;
  noise_rng_.seed(seed_);
  normal_.reset();
  set_disturbance(disturbance_.config());
}

void Plant::set_disturbance(const DisturbanceConfig& config) {
  disturbance_ = Disturbance(config, disturbance_seed(seed_));
  disturbance_t0_s_ = time_s_;
}

double Plant::true_output() const { return config_.output_gain * x_(0); }

Eigen::Vector2d Plant::canonical_state() const {
  const double scale = config_.output_gain / config_.b0();  // x1 = y / b0
  return Eigen::Vector2d(scale * x_(0), scale * x_(1));
}

double Plant::disturbance() { return disturbance_.value(time_s_ - disturbance_t0_s_); }

double Plant::sensor_reading() {
  double y = true_output();
  if (config_.noise_std > 0.0) {
    y += config_.noise_std * normal_(noise_rng_);
  }
  if (config_.adc_bits > 0) {
    // Mid-tread ADC over [-range/2, range/2): codes -2^(bits-1) .. 2^(bits-1) - 1, clipping
    // outside.
    const double half_codes = std::ldexp(1.0, config_.adc_bits - 1);
    const double q = config_.adc_range / (2.0 * half_codes);
    const double code = std::clamp(std::round(y / q), -half_codes, half_codes - 1.0);
    y = code * q;
  }
  return y;
}

double Plant::measure() {
  if (config_.one_sample_delay) {
    return delayed_reading_;
  }
  return sensor_reading();
}

void Plant::apply(double u) {
  // A driver refuses a non-finite command; the plant sees 0 rather than a NaN that would poison the
  // state.
  commanded_u_ = std::isfinite(u) ? u : 0.0;
  double acting = commanded_u_;
  saturated_ = false;
  if (config_.u_max > 0.0 && std::abs(acting) > config_.u_max) {
    acting = std::copysign(config_.u_max, acting);
    saturated_ = true;
  }
  if (config_.input_delay_s > 0.0) {
    pending_.push_back({time_s_ + config_.input_delay_s, acting});
  } else {
    applied_u_ = acting;
  }
}

const Plant::Discrete& Plant::discrete_for(double dt_s) {
  for (const Discrete& d : cache_) {
    if (d.dt_s == dt_s) {
      return d;
    }
  }
  if (cache_.size() >= kMaxCachedSteps) {
    cache_.erase(cache_.begin());
  }
  const lti::DiscreteStateSpace d =
      lti::c2d_zoh(lti::StateSpace{a_, b_, Eigen::MatrixXd::Zero(1, a_.rows()), Eigen::MatrixXd::Zero(1, 2)}, dt_s);
  cache_.push_back(Discrete{dt_s, d.A, d.B});
  return cache_.back();
}

void Plant::step_linear(double dt_s, double force_n) {
  const Discrete& d = discrete_for(dt_s);
  x_next_.noalias() = d.ad * x_;
  x_next_ += d.bd.col(0) * applied_u_ + d.bd.col(1) * force_n;
  x_.swap(x_next_);
}

void Plant::step_with_friction(double dt_s, double load_force_n) {
  const FrictionLaw& fr = config_.friction;
  const auto substeps = static_cast<int>(std::ceil(dt_s / config_.friction_substep_s - 1e-9));
  const double h = dt_s / static_cast<double>(std::max(substeps, 1));
  const bool fast = x_.size() == 4;
  for (int i = 0; i < std::max(substeps, 1); ++i) {
    const double v = x_(1);
    const double motor_n = fast ? x_(2) : config_.input_gain * applied_u_;
    // Every force on the mass except friction, at the start of the sub-step.
    const double other_n = motor_n + load_force_n - config_.stiffness_n_per_m * x_(0) - config_.damping_n_s_per_m * v;
    // Karnopp's stick band: a velocity that friction alone would cancel within one sub-step counts
    // as rest. Without it an overdamped mass creeping towards equilibrium (v -> 0 without a sign
    // change) would slide forever instead of sticking.
    const double stick_speed = fr.kinetic_magnitude(v) * h / config_.mass_kg;
    if (std::abs(v) <= stick_speed && std::abs(other_n) <= fr.breakaway(other_n)) {
      // Stuck: static friction balances the rest exactly; the mass stays put (the actuator mode, if
      // any, still evolves).
      const double pos = x_(0);
      step_linear(h, load_force_n - other_n);
      x_(0) = pos;
      x_(1) = 0.0;
      continue;
    }
    // Sliding (or breaking away): kinetic friction opposes the motion, or the net force when at
    // rest.
    const double direction = v != 0.0 ? std::copysign(1.0, v) : std::copysign(1.0, other_n);
    const double friction_n = v != 0.0 ? fr.kinetic_magnitude(v) : fr.breakaway(direction);
    step_linear(h, load_force_n - friction_n * direction);
    // A velocity reversal inside the sub-step means the mass stopped in it: stick there instead of
    // letting friction push it backwards (the chattering a naive sign(v) model shows).
    if (x_(1) * direction <= 0.0) {
      x_(1) = 0.0;
    }
  }
}

void Plant::advance(double dt_s) {
  assert(dt_s > 0.0 && std::isfinite(dt_s));
  if (config_.one_sample_delay) {
    delayed_reading_ = sensor_reading();
  }
  // The disturbance is held over the step at its value at the step's start.
  const double load_force_n = config_.input_gain * disturbance();
  double done_s = 0.0;  // of dt_s
  // Delayed commands that arrive within this step switch the held input there. Their offsets are rounded to
  // 1 ns: the accumulated time_s_ carries rounding, and the same T and delay should give bit-identical
  // segments (one cached discretization each, the same trajectory whatever the step number).
  constexpr double kGridS = 1e-9;
  while (!pending_.empty()) {
    const double at_s = std::round((pending_.front().arrives_s - time_s_) / kGridS) * kGridS;
    if (at_s >= dt_s - 0.5 * kGridS) break;  // arrives in a later step
    if (at_s > done_s + 0.5 * kGridS) {
      integrate(at_s - done_s, load_force_n);
      done_s = at_s;
    }
    applied_u_ = pending_.front().u;
    pending_.pop_front();
  }
  if (done_s == 0.0) {
    integrate(dt_s, load_force_n);
  } else if (dt_s - done_s > 0.5 * kGridS) {
    integrate(dt_s - done_s, load_force_n);
  }
  time_s_ += dt_s;
}

void Plant::integrate(double dt_s, double load_force_n) {
  if (config_.friction.active()) {
    step_with_friction(dt_s, load_force_n);
  } else {
    step_linear(dt_s, load_force_n);
  }
}

lti::TransferFunction Plant::ideal_transfer_function() const {
  lti::TransferFunction g{Eigen::VectorXd::Constant(1, config_.b0()), Eigen::Vector3d(1.0, config_.a1(), config_.a0())};
  if (config_.fast_mode_hz > 0.0) {
    const double wn = 2.0 * std::numbers::pi * config_.fast_mode_hz;
    const lti::TransferFunction mode{Eigen::VectorXd::Constant(1, wn * wn),
                                     Eigen::Vector3d(1.0, 2.0 * config_.fast_mode_damping * wn, wn * wn)};
    g = lti::series(g, mode);
  }
  return g;
}

}  // namespace sea::plant
