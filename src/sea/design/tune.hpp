// --tune: NLopt chooses the free knobs of the design for the selected estimator:
//  - the Butterworth DOB (any estimator but the Kalman ESO): the Q cutoff and the D_max floor, with robust
//    stability (peak |Delta Q| <= 1 - margin) and the noise budget as constraints;
//  - the Kalman ESO (estimator kalman-eso, kalman.hpp): the disturbance-rate intensity (log scale) and the fixed D
//    (the D policy becomes fixed), with the robustness aim of issue 11 as the constraint: every prediction plant
//    stays bounded (|y| <= y_max) and its max |e1| within eso_spread (2x) of the nominal plant's.
// Both minimize
//   cost = sum over the prediction plants of ( max |e1| + chatter_weight * HF RMS of u )
// for the selected controller on one scenario, with |u| <= u_max (no saturated sample) a constraint too;
// constraints are penalties (BOBYQA on the normalized box). The ESO's cost (its jump detector makes it noisy in
// the noise realization) is the mean over eso_seeds noise seeds (scenario.seed, seed + 1, ...), and BOBYQA starts
// from the best of the start point and a coarse grid (eso_grid x eso_grid). The start point is the given
// design; the best point seen is returned, so the cost never gets worse. It does not tune the poles or the
// switching law (a person's choice).
#pragma once

#include <vector>

#include "sea/design/design.hpp"
#include "sea/design/error.hpp"
#include "sea/design/prediction.hpp"

namespace sea::design {

struct TuneOptions {
  double q_min_hz = 1.0;
  double q_max_hz = 50.0;  // also capped below a tenth of the rate unless force
  double floor_max = 100.0;
  double chatter_weight = 0.01;
  int max_evaluations = 60;  // BOBYQA's (the ESO's grid comes on top)
  // The Kalman ESO's box (configs' tune.eso_intensity_min/max, tune.eso_dmax_min_u/max_u) and cost.
  double eso_intensity_min = 0.1;  // u^2/s
  double eso_intensity_max = 1e4;
  double eso_d_min = 20.0;  // u units
  double eso_d_max = 250.0;
  double eso_spread = kEsoSpread;  // every plant's max |e1| <= eso_spread * the nominal's (robustness_on_plants)
  int eso_seeds = 3;               // noise seeds averaged (>= 1)
  int eso_grid = 6;                // grid points per knob before BOBYQA (0: none)
};

struct TuneResult {
  Design design;
  bool eso = false;  // which knobs: the ESO's (intensity, D) or the DOB's (Q cutoff, floor)
  double q_hz = 0.0;
  double floor = 0.0;
  double intensity = 0.0;  // eso: u^2/s
  double d = 0.0;          // eso: the fixed D
  double cost = 0.0;
  double before_q_hz = 0.0;
  double before_floor = 0.0;
  double before_intensity = 0.0;
  double before_d = 0.0;
  double before_cost = 0.0;
  int evaluations = 0;
};

// The cost of a design as --tune measures it (+infinity-like penalty when a constraint fails): for a Kalman ESO
// design the ESO's constraints on one seed (the scenario's), else the DOB's.
double tune_cost(const Design& d, const std::vector<PlantCase>& plants, const Scenario& scenario, double chatter_weight,
                 double eso_spread = kEsoSpread);

// Errors: those of design_controller for the start point; kInvalidOption for empty plants or bad bounds.
Result<TuneResult> tune_design(const lti::TransferFunction& g, const DesignOptions& base,
                               const std::vector<PlantCase>& plants, const Scenario& scenario,
                               const TuneOptions& options);

}  // namespace sea::design
