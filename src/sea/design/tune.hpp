// --tune: NLopt chooses the free knobs of the design, here the Q cutoff and the D_max floor, to minimize
//   cost = sum over the prediction plants of ( max |e1| + chatter_weight * HF RMS of u )
// for the selected controller on one scenario, with robust stability (peak |Delta Q| <= 1 - margin), the noise
// budget and |u| <= u_max (no saturated sample) as constraints, enforced as penalties (BOBYQA on the
// normalized box [log cutoff, floor]). The start point is the given design; the best point seen is returned, so
// the cost never gets worse. It does not tune the poles or the switching law (a person's choice).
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
  int max_evaluations = 60;
};

struct TuneResult {
  Design design;
  double q_hz = 0.0;
  double floor = 0.0;
  double cost = 0.0;
  double before_q_hz = 0.0;
  double before_floor = 0.0;
  double before_cost = 0.0;
  int evaluations = 0;
};

// The cost of a design as --tune measures it (+infinity-like penalty when a constraint fails).
double tune_cost(const Design& d, const std::vector<PlantCase>& plants, const Scenario& scenario,
                 double chatter_weight);

// Errors: those of design_controller for the start point; kInvalidOption for empty plants or bad bounds.
Result<TuneResult> tune_design(const lti::TransferFunction& g, const DesignOptions& base,
                               const std::vector<PlantCase>& plants, const Scenario& scenario,
                               const TuneOptions& options);

}  // namespace sea::design
