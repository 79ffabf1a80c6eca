// The simulated SEA: integrates the PlantConfig physics in time for a sampled controller.
//
// Every sample period T the user does exactly:   y = plant.measure(); u = controller(y);
//                                                 plant.apply(u); plant.advance(T);
// measure() is the sensor now (true output + Gaussian noise, then ADC quantization; with
// one_sample_delay the reading taken at the start of the previous advance()). apply() holds u (ZOH)
// until the next apply(); saturation |u| <= u_max happens here. With input_delay_s the saturated command
// acts input_delay_s after its apply() (0 before the first one arrives): advance() integrates piecewise,
// switching the held input at each arrival (instants on a 1 ns grid, so a fixed T and delay reuse the same two
// discretizations); the disturbance is not delayed. advance(dt) integrates the linear
// part EXACTLY for a held input: the discrete matrices exp([[A B];[0 0]] dt) are computed once per
// distinct dt and cached. The disturbance d is evaluated at the START of each advance() and held
// over it (so a step at 1 s acts from the advance that starts at t >= 1 s - 1 ns); it adds to u at
// the input: x' = A x + B (u + d). With friction on (friction.hpp), advance() sub-steps at
// friction_substep_s and uses a stick-slip model (Karnopp): the screw sticks (v = 0) while the
// other forces are within the breakaway level and its speed is below what friction removes in one
// sub-step; a velocity sign change inside a sub-step ends in sticking rather than chattering.
//
// State (state()): [x deflection m, v velocity m/s] and, with the fast mode, [f actuator force N,
// f' N/s]. Not thread-safe; one owner drives it. Not a model of backlash, hysteresis or
// temperature.
#pragma once

#include <Eigen/Dense>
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
  // y without noise, quantization or delay.
  double true_output() const;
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

  // Back to t = 0, zero state, zero input, noise and disturbance streams re-seeded (same run
  // again).
  void reset();

  // New noise and disturbance streams from `seed`, from now on (state, time and input kept; the
  // disturbance profile restarts its clock now, as set_disturbance does). The virtual SEA gives each
  // activity its own streams this way, so a chirp or run does not depend on how long the device
  // sat idle before it.
  void reseed(uint64_t seed);

  // Replaces the disturbance profile and starts its clock now: its start_s counts from the current
  // time_s(). The virtual SEA uses this to start the paper's step when a run begins rather than
  // when the sim started.
  void set_disturbance(const DisturbanceConfig& config);

  // The true linear G(s) from u to y: the 2nd-order part times the fast mode when it is on (no
  // saturation, friction, noise, quantization or delay).
  lti::TransferFunction ideal_transfer_function() const;

  const PlantConfig& config() const { return config_; }

 private:
  struct Discrete {
    double dt_s;
    Eigen::MatrixXd ad;  // n x n
    Eigen::MatrixXd bd;  // n x 2: column 0 the command u, column 1 a force (N) on the mass
  };
  const Discrete& discrete_for(double dt_s);
  double sensor_reading();
  void step_linear(double dt_s, double force_n);
  void integrate(double dt_s, double load_force_n);
  void step_with_friction(double dt_s, double load_force_n);

  PlantConfig config_;
  uint64_t seed_;
  Eigen::MatrixXd a_;  // continuous A
  Eigen::MatrixXd b_;  // continuous B (u, force)
  std::vector<Discrete> cache_;
  Eigen::VectorXd x_;
  Eigen::VectorXd x_next_;  // scratch, so a step allocates nothing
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
  Disturbance disturbance_;
  double disturbance_t0_s_ = 0.0;
};

}  // namespace sea::plant
