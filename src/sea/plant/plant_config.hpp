// The simulated SEA's parameters, in physical units, and its switchable non-idealities.
//
// Physics (the paper's high-impedance model, eq. 1-3, plus what a ball-screw drive adds): the motor pushes the
// screw mass m (position p) through a screw with play into the spring k, whose far end is fixed; b is the
// effective viscous damping on the mass, the load force d adds to the motor force at the input:
//     m p'' = input_gain * (u_act + d) - k x - b(sign p') p' + F_friction,    x = dz(p),    y = output_gain * x,
// where u is the command (the paper's u, N), x the spring deflection (m) and y the sensor reading (y units).
//   - Backlash (backlash_m = w > 0): x = dz(p) is the dead zone of total width w centred on p = 0,
//     dz(p) = p - w/2 above w/2, p + w/2 below -w/2, 0 in between. Inside the gap the spring is relaxed (x = 0,
//     y = 0, no spring force on the mass) and the mass moves freely under the motor, the load, the damping and
//     friction; at the gap's edges the spring takes up the force continuously (it is the only compliance, so no
//     impact). The spring side is taken massless: this is the classic dead-zone backlash model, and since the
//     spring's other end is fixed it shows as a flat y = 0 stretch while the force reverses (the mass crossing
//     the gap), not as a static offset of y against u. w = 0: x = p (no backlash).
//   - Friction (friction.hpp's FrictionLaw: per-direction Coulomb levels, a stiction peak, a Stribeck curve)
//     acts on the mass against its velocity; at rest it holds the mass while the other forces are within the
//     breakaway level (exact stick-slip: Plant locates each stop and breakaway inside its sub-step).
//   - Viscous damping: b = damping_n_s_per_m while p' > 0, damping_negative_n_s_per_m while p' < 0 (0 = the same
//     b, symmetric); a1() and the ideal G use the positive-direction b.
// So the ideal plant (no backlash, friction or asymmetry) is G(s) = input_gain output_gain / (m s^2 + b s + k),
// and from_transfer_function() picks m, b, k (input_gain = 1 so d stays in u units) to equal ANY b0 /
// (s^2 + a1 s + a0) exactly. u_act is u after saturation and, if fast_mode_hz > 0, after an
// unmodelled 2nd-order actuator mode wn^2 / (s^2 + 2 zeta wn s + wn^2) (unity DC gain, so it
// changes the plant's order to 4 but not G(0)); the disturbance d is a load force and does not pass
// through that mode.
//
// Sensor: y plus white Gaussian noise, plus a drifting offset (a random walk of drift_std_y_per_sqrt_s: its
// variance grows as drift^2 t, drawn from its own stream so switching it on changes nothing else; and offset steps
// of size_y at t_s on the plant's clock), then ADC quantization, then the optional one-sample delay.
//
// Every non-ideality is off at its zero/false default; paper() is the ideal paper plant. validate()
// says what is wrong with a config (Plant asserts a valid one).
#pragma once

#include <cstdint>
#include <vector>

#include "sea/base/enum_table.hpp"
#include "sea/plant/error.hpp"
#include "sea/plant/friction.hpp"

namespace sea::plant {

enum class DisturbanceKind : uint8_t { kNone, kStep, kSine, kRandom };
// Its names, once: sim.json's and the design config's disturbance.kind, controller.json's prediction, to_string.
inline constexpr base::EnumTable<DisturbanceKind, 4> kDisturbanceKindNames{{{DisturbanceKind::kNone, "none"},
                                                                            {DisturbanceKind::kStep, "step"},
                                                                            {DisturbanceKind::kSine, "sine"},
                                                                            {DisturbanceKind::kRandom, "random"}}};

// The input disturbance d(t), in u units, with t measured from the profile's start (see
// Plant::set_disturbance): 0 before start_s and after start_s + duration_s (duration_s == 0:
// forever).
//   kStep:   amplitude (the paper's test: 200 at start_s = 1 s)
//   kSine:   amplitude sin(2 pi frequency_hz (t - start_s))
//   kRandom: amplitude * N(0,1), a new Gaussian value every hold_s, held in between
//            (band-limited to about 1 / (2 hold_s) Hz); repeatable: drawn from its own stream
//            seeded by the Plant's seed.
struct DisturbanceConfig {
  DisturbanceKind kind = DisturbanceKind::kNone;
  double amplitude = 0.0;     // u units (N in the paper); for kRandom the standard deviation
  double start_s = 0.0;       // onset
  double duration_s = 0.0;    // 0 = until the end
  double frequency_hz = 0.0;  // kSine only
  double hold_s = 0.01;       // kRandom only: time each random value is held
  // For the virtual SEA (sea::sim), which starts the profile when a device activity begins: false =
  // only controller runs see it (the paper's test), so a chirp identifies the undisturbed plant;
  // true = chirps too (to test identification under a load disturbance). The Plant itself ignores
  // this flag.
  bool during_chirp = false;
};

// The longest command delay a Plant models (its queue holds delay / T commands): 10 s, a hundred times the
// virtual SEA's slowest time constant.
inline constexpr double kMaxInputDelayS = 10.0;

// A step of the sensor's offset: from plant time t_s on (Plant::time_s(); the virtual SEA resets the plant at
// the start of each chirp or run, so it counts from there), y reads size_y more.
struct SensorStep {
  double t_s = 0.0;
  double size_y = 0.0;
};

struct PlantConfig {
  // Linear part.
  double mass_kg = 1.0;
  double damping_n_s_per_m = 0.0;  // b while the mass moves in +p (and the b of the ideal G)
  // b while the mass moves in -p (EMPS-style asymmetric viscous friction); 0 = the same as damping_n_s_per_m.
  double damping_negative_n_s_per_m = 0.0;
  double stiffness_n_per_m = 1.0;
  double input_gain = 1.0;   // N of motor force per unit of u
  double output_gain = 1.0;  // y units per m of spring deflection

  // Actuator.
  double u_max = 0.0;  // |u| clamp before the plant; 0 = no saturation
  // Friction on the screw mass (N, m/s: friction.hpp); all zero = off. sim.json's actuator.friction object sets
  // it, the older actuator.coulomb_friction_n a symmetric Coulomb level.
  FrictionLaw friction;
  // Integration sub-step while friction, backlash or asymmetric damping is on. Stops, breakaways and gap edges are
  // located inside it (to 2^-20 of it), so the result converges as it shrinks; it sets the accuracy of the
  // Stribeck curve (held per sub-step with a midpoint correction) and of a breakaway driven by the fast mode.
  double friction_substep_s = 1e-4;
  // Total play of the screw between the mass and the spring (m); 0 = none. See the header.
  double backlash_m = 0.0;
  double fast_mode_hz = 0.0;       // natural frequency of the unmodelled actuator mode; 0 = off
  double fast_mode_damping = 0.7;  // its damping ratio zeta
  // Transport delay of the command: the u applied at t acts on the plant from t + input_delay_s (G(s) e^{-s tau},
  // model.json's input_delay_s); 0 before the first delayed command arrives. 0 = off; at most kMaxInputDelayS.
  double input_delay_s = 0.0;

  // Sensor.
  double noise_std = 0.0;         // white Gaussian noise on y (y units, standard deviation); 0 = off
  int adc_bits = 0;               // 0 = no quantization
  double adc_range = 0.0;         // full span of the ADC in y units: codes cover [-range/2, range/2)
  bool one_sample_delay = false;  // measure() returns the reading taken at the previous advance()
  // Random-walk offset on y: standard deviation after 1 s (y units / sqrt(s)); 0 = off.
  double drift_std_y_per_sqrt_s = 0.0;
  std::vector<SensorStep> sensor_steps;  // offset steps, any order; empty = none

  DisturbanceConfig disturbance;

  // m = 1/|b0|, b = a1 m, k = a0 m, input_gain = 1, output_gain = sign(b0),
  // so that G = b0 / (s^2 + a1 s + a0).
  static PlantConfig from_transfer_function(double b0, double a1, double a0);
  // The paper's G(s) = 0.6945 / (s^2 + 21.57 s + 49.95), every non-ideality off.
  static PlantConfig paper();

  // b0, a1, a0 of the ideal (linear, fast mode off) G = b0/(s^2 + a1 s + a0).
  double b0() const { return input_gain * output_gain / mass_kg; }
  double a1() const { return damping_n_s_per_m / mass_kg; }
  // b for motion in +p (direction >= 0) or -p.
  double damping_for(double direction) const {
    return direction < 0.0 && damping_negative_n_s_per_m > 0.0 ? damping_negative_n_s_per_m : damping_n_s_per_m;
  }
  // Whether Plant needs its event-located (sub-stepped) integration: friction, backlash or asymmetric damping.
  bool piecewise() const {
    return friction.active() || backlash_m > 0.0 ||
           (damping_negative_n_s_per_m > 0.0 && damping_negative_n_s_per_m != damping_n_s_per_m);
  }
  double a0() const { return stiffness_n_per_m / mass_kg; }

  // Ok, or kInvalid naming the first bad field: non-finite anything; mass_kg <= 0; a damping or
  // stiffness < 0; input_gain or output_gain == 0; u_max, a friction level, backlash_m, noise_std,
  // drift_std_y_per_sqrt_s, fast_mode_hz < 0; a sensor step with t_s < 0 or a non-finite size_y; input_delay_s outside
  // 0..kMaxInputDelayS; friction_substep_s <= 0; fast_mode_damping <= 0 when the mode is on; adc_bits outside 0..24 or
  // adc_range <= 0 when adc_bits > 0; disturbance: amplitude/start_s/duration_s non-finite or negative times, kSine
  // with frequency_hz <= 0, kRandom with hold_s <= 0.
  Result<void> validate() const;
};

}  // namespace sea::plant
