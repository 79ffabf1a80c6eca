// The friction model sea-identify fits, and its exact sampled simulation.
//
// Model (2 poles, no zero, the paper's structure; forces in u units, FrictionLaw of sea/plant/friction.hpp):
//     y'' = -a1 y' - a0 y + b0 (u - F),        y_model = y + y_level,   driven by u[k - d] - u_level,
// in the controllable canonical coordinates of oe_model.hpp: x1 = y / b0, x2 = x1'. F is the friction against the
// velocity v = y' sign(b0) = |b0| x2 (y units per second, the unit of the Stribeck velocity): while sliding
// F = sign(v) F_kinetic(v); at rest (x2 = 0) the mass stays stuck while the net other force f = u_eff - a0 x1 (u
// units: the input less the spring) is within breakaway(sign f), and static friction balances it exactly.
//
// The simulation is exact for the model, not approximately right. The input is held over each sample (ZOH), so
//   - stuck: f is constant over the sample (x1 and u are), so the mass stays stuck for the whole sample or breaks
//     away at its start: sticking ends only at sample instants;
//   - sliding with Coulomb friction (no Stribeck curve): F is constant until v reaches 0, the motion is the linear
//     system's under a constant input, integrated by its closed-form 2x2 matrix exponential (no sub-steps), and the
//     instant at which v reaches 0 is located by a bracketing root search on that closed form to 1e-13 of a
//     sample; there the mass sticks (|f| <= breakaway) or reverses (it cannot cross zero twice within a sample:
//     the poles are below the Nyquist frequency);
//   - sliding with a Stribeck curve (F depends on v): classical Runge-Kutta 4 on `substeps` sub-steps per sample
//     (error O(h^4)), the zero of v located inside a sub-step by the same root search on an RK4 step of variable
//     length (the integrator's own trajectory).
// friction_model_test.cpp checks sub-step convergence and the agreement with sea::plant::Plant (an independent
// integrator: exact ZOH sub-steps with Karnopp's stick band) on the same input.
// Without a spring (--integrators 1: G = b0 / (s (s + a1)), a drive's force -> position) a0 is 0 exactly: it is not
// in theta (OeStructure's integrator layout: b0, a1, then x0 and levels), the stuck condition is |u_eff| <=
// breakaway, and a Coulomb piece has no equilibrium: the velocity relaxes to (u_eff - F) / a1 and y integrates it,
// in the same closed form (Stepper::motion). The same simulation and fit serve both.
// What it is not: no other structure than 2 poles / 0 zeros (at most 1 integrator), no Jacobian (friction_fit.cpp
// differentiates it numerically), no pre-sliding displacement.
#pragma once

#include <Eigen/Dense>
#include <cstdint>
#include <string>
#include <vector>

#include "sea/base/enum_table.hpp"
#include "sea/identify/oe_model.hpp"
#include "sea/plant/friction.hpp"

namespace sea::identify {

// What --friction asks for. kAuto: decided by BIC with a margin (friction_fit.hpp).
enum class FrictionChoice : uint8_t { kAuto, kNone, kCoulomb, kStribeck };
inline constexpr base::EnumTable<FrictionChoice, 4> kFrictionChoiceNames{{{FrictionChoice::kAuto, "auto"},
                                                                          {FrictionChoice::kNone, "none"},
                                                                          {FrictionChoice::kCoulomb, "coulomb"},
                                                                          {FrictionChoice::kStribeck, "stribeck"}}};

// What --friction-symmetry asks for. kAuto: F_c+ != F_c- when BIC with the margin asks for it; kSymmetric: one
// Coulomb level for both directions (a drive whose static curve is known to be symmetric); kAsymmetric: two levels.
enum class FrictionSymmetry : uint8_t { kAuto, kSymmetric, kAsymmetric };
inline constexpr base::EnumTable<FrictionSymmetry, 3> kFrictionSymmetryNames{
    {{FrictionSymmetry::kAuto, "auto"},
     {FrictionSymmetry::kSymmetric, "symmetric"},
     {FrictionSymmetry::kAsymmetric, "asymmetric"}}};

// The fitted structure: which friction parameters follow the linear ones in theta.
struct FrictionStructure {
  OeStructure linear;       // poles 2, zeros 0, integrators 0 or 1 (asserted by the simulator); delay, x0, levels
  bool stribeck = false;    // false: Coulomb only; true: also stiction F_st and Stribeck velocity v_s
  bool asymmetric = false;  // F_c+ and F_c- apart (else one F_c for both directions)

  int num_friction() const { return (asymmetric ? 2 : 1) + (stribeck ? 2 : 0); }
  int num_parameters() const { return linear.num_parameters() + num_friction(); }
  int friction_index() const { return linear.num_parameters(); }
};

// "b0", "a1", "a0" (not with the integrator), (x0, levels), then "Fc" or "Fc+", "Fc-", then "Fst", "vs".
std::vector<std::string> friction_parameter_names(const FrictionStructure& s);

// The friction law of theta (its friction entries).
plant::FrictionLaw friction_law(const FrictionStructure& s, const double* theta);

// Sub-steps per sample of the Stribeck integration: 8 at 1 kHz is a 125 us RK4 step, against the 50 ms fast time
// constant of the paper plant and Stribeck velocities of 0.05-0.5 y/s at chirp accelerations of ~20 y/s^2, so
// the h^4 error is below 1e-8 of the output (friction_model_test.cpp: refining to 64 changes y by less than that).
inline constexpr int kFrictionSubsteps = 4;

// The plain parameters of one simulation.
struct FrictionModelParameters {
  double b0 = 0.0, a1 = 0.0, a0 = 0.0;  // G = b0 / (s^2 + a1 s + a0), a1 > 0, a0 >= 0 (0: no spring, s = 0 a pole)
  plant::FrictionLaw friction;          // u units; stribeck_velocity in y units per second
  double x1 = 0.0, x2 = 0.0;            // initial canonical state (x2 != 0: moving)
  double y_level = 0.0, u_level = 0.0;
  int delay_samples = 0;
};

// y[k] = b0 x1[k] + y_level for k = 0..N-1 over the held inputs u[k - delay] - u_level (0 before the record).
// False (y unspecified) when a1 <= 0, a0 < 0, b0 == 0, a pole is beyond the Nyquist frequency, a friction level
// is negative, a Stribeck velocity is not > 0 while stiction is on with one, or a value is not finite.
bool simulate_friction_model(const FrictionModelParameters& p, const Eigen::VectorXd& u, double sample_time_s,
                             double* y, int substeps = kFrictionSubsteps);

class FrictionSimulator {
 public:
  // u is NOT copied: it must outlive the simulator.
  FrictionSimulator(const FrictionStructure& s, const Eigen::VectorXd& u, double sample_time_s,
                    int substeps = kFrictionSubsteps);
  FrictionSimulator(const FrictionStructure&, Eigen::VectorXd&&, double, int) = delete;

  // The parameters theta stands for.
  FrictionModelParameters parameters(const double* theta) const;
  // y (N values); false as simulate_friction_model.
  bool simulate(const double* theta, double* y) const;
  Eigen::VectorXd simulate(const Eigen::VectorXd& theta) const;  // empty when false

  const FrictionStructure& structure() const { return structure_; }
  Eigen::Index num_samples() const { return u_->size(); }

 private:
  FrictionStructure structure_;
  const Eigen::VectorXd* u_;
  double sample_time_s_;
  int substeps_;
};

}  // namespace sea::identify
