// The global stage of the fit, for data where a local start can miss the optimum (a lightly damped
// resonance, a narrow-band input): NLopt searches the pole locations only, and for every candidate
// set of poles the numerator comes from linear least squares (the output of B(s)/A(s) is linear in
// b: it is the states of 1/A(s), simulated exactly under ZOH, times b). This variable projection
// leaves a search space of n dimensions instead of n + m + 1:
//   each pole pair as s^2 + 2 zeta w s + w^2 with log w in [log(0.5 * 2 pi / record length), log(pi
//   / T)] (one cycle over the record up to Nyquist) and log zeta in [log 0.005, log 20] (zeta > 1
//   covers two real poles, so real and complex pairs are one continuous space); an odd n adds one
//   real pole s + w.
// The search is DIRECT-L (deterministic, bounded, global) followed by a BOBYQA polish of its best
// point; fit.cpp then refines the result with the full output-error fit (oe_fit.hpp). Zero initial
// state here. What it does not do: estimate the delay or the initial state; guarantee the optimum
// within the budget.
#pragma once

#include <Eigen/Dense>

#include "sea/identify/error.hpp"
#include "sea/identify/oe_model.hpp"

namespace sea::identify {

struct GlobalOptions {
  int max_evaluations = 0;  // DIRECT-L budget; 0: 100 per searched dimension (poles), at least 200
  int polish_evaluations = 100;
  double min_damping = 0.005;
  double max_damping = 20.0;
};

struct GlobalResult {
  Eigen::VectorXd theta;      // [b_m..b_0, a_{n-1}..a_0] (no initial state)
  double output_level = 0.0;  // the least-squares level when the structure estimates one
  double ssr = 0.0;
  int evaluations = 0;
};

// sim: the structure to search, y: the measured output. Its output level and initial state, when
// estimated, are absorbed by the linear step (a constant and the free-response columns); its
// u_level is not (an initial state covers it).
// Errors: kDidNotConverge (no candidate gave a finite least-squares fit or NLopt failed).
Result<GlobalResult> global_pole_search(const OeSimulator& sim, const Eigen::VectorXd& y,
                                        const GlobalOptions& options = {});

}  // namespace sea::identify
