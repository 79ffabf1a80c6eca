// The friction law of a screw drive, written once: the virtual SEA's physics (plant.hpp), the friction model
// sea-identify fits (identify/friction_*.hpp), model.json's "friction" object and the design's prediction and
// compensation all use this struct and these functions.
//
// Friction acts at the plant input, against the velocity v of the mechanical mode, in the units of the force it
// opposes: N on the screw mass for the virtual SEA; u units for an identified model (where v is the output's rate
// y' times sign(b0), in y units per second, so that it has the sign of the mass's velocity whatever the sensor's
// sign). While sliding (v != 0) it is
//     F(v) = -sign(v) * (F_c(dir) + F_st * exp(-(v / v_s)^2)),       dir = sign(v)
// with F_c(+) = coulomb_positive, F_c(-) = coulomb_negative (asymmetric friction when they differ), F_st >= 0 the
// stiction peak above Coulomb and v_s the Stribeck velocity (v_s = 0: no Stribeck curve, the peak acts only at
// rest). At rest (v == 0) the mass stays stuck while the net other force f satisfies |f| <= breakaway(sign f) =
// F_c(sign f) + F_st; static friction then balances f exactly. Everything zero: no friction.
// What it is not: no viscous term (that is the plant's linear damping, or a1), no pre-sliding (Dahl, LuGre)
// displacement, no dependence on temperature or load.
#pragma once

#include <cmath>

namespace sea::plant {

struct FrictionLaw {
  double coulomb_positive = 0.0;   // F_c while moving in +v (>= 0)
  double coulomb_negative = 0.0;   // F_c while moving in -v (>= 0); equal to coulomb_positive when symmetric
  double stiction = 0.0;           // F_st: breakaway minus Coulomb (>= 0); 0 = no stiction peak
  double stribeck_velocity = 0.0;  // v_s (> 0 for a Stribeck curve; 0 = none)

  // Symmetric Coulomb friction of level fc.
  static FrictionLaw coulomb(double fc) { return FrictionLaw{fc, fc, 0.0, 0.0}; }

  bool active() const { return coulomb_positive > 0.0 || coulomb_negative > 0.0 || stiction > 0.0; }
  bool symmetric() const { return coulomb_positive == coulomb_negative; }
  // The Coulomb level for a motion (or a net force) of sign `direction` (>= 0: positive).
  double coulomb_for(double direction) const { return direction >= 0.0 ? coulomb_positive : coulomb_negative; }
  // The largest net force the mass holds at rest in that direction.
  double breakaway(double direction) const { return coulomb_for(direction) + stiction; }
  // |F(v)| while sliding at v (v != 0).
  double kinetic_magnitude(double v) const {
    double f = coulomb_for(v);
    if (stiction > 0.0) {
      if (stribeck_velocity > 0.0) {
        const double r = v / stribeck_velocity;
        f += stiction * std::exp(-r * r);
      }
    }
    return f;
  }
  // The friction force while sliding at v != 0 (opposes v).
  double sliding_force(double v) const { return v > 0.0 ? -kinetic_magnitude(v) : kinetic_magnitude(v); }
  // The mean of the two Coulomb levels (the symmetric part).
  double coulomb_mean() const { return 0.5 * (coulomb_positive + coulomb_negative); }
};

// The friction law scaled from one unit system to another: forces times force_scale (> 0), velocities times
// velocity_scale (> 0). The virtual SEA built from an identified model (PlantConfig::from_transfer_function,
// input_gain 1, output_gain sign(b0)) uses scale 1 for both.
inline FrictionLaw scaled(const FrictionLaw& f, double force_scale, double velocity_scale) {
  return FrictionLaw{f.coulomb_positive * force_scale, f.coulomb_negative * force_scale, f.stiction * force_scale,
                     f.stribeck_velocity * velocity_scale};
}

}  // namespace sea::plant
