// The simulated SEA: integrates the PlantConfig physics (plant_config.hpp says what is modelled) in time for a
// sampled controller.
//
// Every sample period T the user does exactly:   y = plant.measure(); u = controller(y);
//                                                 plant.apply(u); plant.advance(T);
// measure() is the sensor now (true output + Gaussian noise + the drifting offset, then ADC quantization; with
// one_sample_delay the reading taken at the start of the previous advance()). apply() holds u (ZOH)
// until the next apply(); saturation |u| <= u_max happens here. With input_delay_s the saturated command
// acts input_delay_s after its apply() (0 before the first one arrives): advance() integrates piecewise,
// switching the held input at each arrival (instants on a 1 ns grid, so a fixed T and delay reuse the same two
// discretizations); the disturbance is not delayed. advance(dt) integrates the linear
// part EXACTLY for a held input: the discrete matrices exp([[A B];[0 0]] dt) are computed once per
// distinct dt and cached. The disturbance d is evaluated at the START of each advance() and held
// over it (so a step at 1 s acts from the advance that starts at t >= 1 s - 1 ns); it adds to u at
// the input: x' = A x + B (u + d).
//
// Friction, backlash, asymmetric damping (PlantConfig::piecewise()): the motion is piecewise linear between
// events, and advance() integrates it event by event on sub-steps of friction_substep_s. Within a sub-step
// the mass is either stuck (v = 0; static friction balances the other forces exactly while they stay within
// the breakaway level) or sliding in one direction with the friction force held (Coulomb exact; a Stribeck
// level from the sub-step's midpoint velocity), in one region of the backlash (in contact above or below, or in
// the gap). Each piece is the exact ZOH solution; an event (the velocity reaching zero while sliding, the net
// force exceeding the breakaway level while stuck, the mass reaching a gap edge) is located by bisection on a
// dyadic grid of the sub-step, to h / 2^kEventLevels (about 1e-10 s at 1e-4 s), from cached exact discretizations
// of h / 2^j. At a stop the mass sticks or, if the net force exceeds the breakaway level the other way,
// reverses: no Karnopp band and no chattering, and the trajectory converges as the sub-step shrinks (for Coulomb
// friction without the fast mode it is exact up to the event grid at any sub-step). A breakaway under a held
// force happens at the sample whose command first makes |net force| exceed breakaway (a force exactly at the
// level still holds).
//
// State (state()): [p mass position m, v velocity m/s] and, with the fast mode, [f actuator force N,
// f' N/s]; p equals the spring deflection x unless backlash_m > 0 (then x = dz(p), spring_deflection()).
// Not thread-safe; one owner drives it. Not a model of hysteresis, pre-sliding displacement or temperature.
#pragma once

#include <Eigen/Dense>
#include <array>
#include <cstdint>
#include <deque>
#include <random>
#include <vector>

#include "sea/lti/transfer_function.hpp"
#include "sea/plant/disturbance.hpp"
#include "sea/plant/plant_config.hpp"

namespace sea::plant {

class Plant {
 public:
  // config must be valid (config.validate() ok; asserted). seed drives the sensor noise and, from a
  // derived stream, the random disturbance.
  explicit Plant(const PlantConfig& config, uint64_t seed = 1);

  // Sensor reading now (noise, quantization, delay). Each call draws fresh noise.
  double measure();
  // Command held until the next apply(); clamped to +-u_max when saturation is on.
  void apply(double u);
  // Integrates dt_s > 0 seconds forward.
  void advance(double dt_s);

  double time_s() const { return time_s_; }
  // y without noise, drift, quantization or delay.
  double true_output() const;
  // The spring deflection x (m): the mass position p less the backlash's dead zone.
  double spring_deflection() const;
  // The sensor's offset now (y units): the random walk plus the steps at or before time_s().
  double sensor_offset() const;
  // The u acting on the plant (after saturation and the input delay), and the last commanded u.
  double applied_input() const { return applied_u_; }
  double commanded_input() const { return commanded_u_; }
  bool saturated() const { return saturated_; }
  // d at time_s() (u units).
  double disturbance();
  const Eigen::VectorXd& state() const { return x_; }
  // The state in the paper's controllable-canonical coordinates of the ideal 2nd-order G:
  // [x1 = y_true / b0, x2 = x1'] (the fast mode, if any, is not part of it).
  Eigen::Vector2d canonical_state() const;

  // Back to t = 0, zero state (the mass in the middle of the backlash), zero input, zero sensor offset, noise,
  // drift and disturbance streams re-seeded (same run again).
  void reset();

  // New noise, drift and disturbance streams from `seed`, from now on (state, time, input and the sensor
  // offset kept; the
  // disturbance profile restarts its clock now, as set_disturbance does). The virtual SEA gives each
  // activity its own streams this way, so a chirp or run does not depend on how long the device
  // sat idle before it.
  void reseed(uint64_t seed);

  // Replaces the disturbance profile and starts its clock now: its start_s counts from the current
  // time_s(). The virtual SEA uses this to start the paper's step when a run begins rather than
  // when the sim started.
  void set_disturbance(const DisturbanceConfig& config);

  // The true linear G(s) from u to y: the 2nd-order part times the fast mode when it is on (no
  // saturation, friction, backlash, damping asymmetry (the +p damping), noise, drift, quantization or delay).
  lti::TransferFunction ideal_transfer_function() const;

  const PlantConfig& config() const { return config_; }

  // Events inside a sub-step are located to h / 2^kEventLevels.
  static constexpr int kEventLevels = 20;

 private:
  struct Discrete {
    double dt_s;
    Eigen::MatrixXd ad;  // n x n
    Eigen::MatrixXd bd;  // n x 2: column 0 the command u, column 1 a force (N) on the mass
  };
  // The piecewise integration's modes: bit 0 = moving in -p with the negative-direction damping, bit 1 = in the
  // backlash gap (no spring force). A ladder holds, per mode, the exact discretizations of h / 2^j (j = 0 ..
  // kEventLevels) of one sub-step h, made when first needed.
  static constexpr int kModes = 4;
  static constexpr size_t kRungs = size_t{kModes} * size_t{kEventLevels + 1};
  struct Ladder {
    double h_s = 0.0;
    std::array<Discrete, kRungs> steps{};
  };
  const Discrete& discrete_for(double dt_s);
  double sensor_reading();
  void step_linear(double dt_s, double force_n);
  void integrate(double dt_s, double load_force_n);
  void integrate_piecewise(double dt_s, double load_force_n);
  Ladder& ladder_for(double h_s);
  const Discrete& rung(Ladder& ladder, int mode, uint32_t size);
  uint32_t slide(Ladder& ladder, uint32_t g, double direction, double load_force_n);
  uint32_t hold(Ladder& ladder, uint32_t g, double load_force_n);
  // Every force on the mass except friction and damping, in state s (p, v, [f, f']).
  double drive_force(const Eigen::VectorXd& s, double load_force_n) const;
  int region(double p) const;  // -1 / +1: spring in contact below / above the gap; 0: in the gap (or no backlash)

  PlantConfig config_;
  uint64_t seed_;
  Eigen::MatrixXd a_;                            // continuous A
  Eigen::MatrixXd b_;                            // continuous B (u, force)
  std::array<Eigen::MatrixXd, kModes> a_modes_;  // A of each piecewise mode (a_modes_[0] == a_)
  std::vector<Discrete> cache_;
  std::vector<Ladder> ladders_;
  Eigen::VectorXd x_;
  Eigen::VectorXd x_next_;  // scratch, so a step allocates nothing
  Eigen::VectorXd x_try_;   // scratch of the piecewise integration
  double time_s_ = 0.0;
  double commanded_u_ = 0.0;
  double applied_u_ = 0.0;
  bool saturated_ = false;
  double delayed_reading_ = 0.0;
  struct PendingInput {
    double arrives_s;  // time_s() at which it starts acting
    double u;          // saturated
  };
  std::deque<PendingInput> pending_;  // input_delay_s > 0: commands on their way, oldest first
  std::mt19937_64 noise_rng_;
  std::normal_distribution<double> normal_{0.0, 1.0};
  std::mt19937_64 drift_rng_;
  std::normal_distribution<double> drift_normal_{0.0, 1.0};
  double drift_offset_y_ = 0.0;  // the random walk's value now
  Disturbance disturbance_;
  double disturbance_t0_s_ = 0.0;
};

}  // namespace sea::plant
