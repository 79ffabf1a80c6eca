// Sensor drift: the noise model of a drifting output and a detector of level steps and random-walk drift in the
// residuals of a fit.
//
// Noise models (--noise-model): "white" is the output-error model y = G u + v with v white. "drift" is the
// integrated-noise model (MATLAB's IntegrateNoise): y = G u + e with e[k] = e[k-1] + w[k] + v[k] - v[k-1] (a
// random-walk sensor level plus white sensor noise), i.e. Δy = G Δu + (1 - c q^-1) ε with ε white. Its
// prediction-error fit is the output-error fit of G on the increments filtered by 1 / (1 - c q^-1)
// (increments(); the filter is linear and time invariant, so G's output on the filtered increments of u is the
// filtered increments of G's output): the fit code is the same, levels drop out (an output level has no
// increments; the system rests at u[0] before the record), and c, the share of the white part, comes from the
// lag-1 autocorrelation of the increments' residuals (ma1_from_lag1()). Both likelihoods are of the same y (the
// increments' transform has a unit Jacobian), so they compare, with BIC's price per parameter; the white model's
// residuals get an AR(1) colour (one parameter) so that a stationary slow disturbance does not pass for drift.
//
// detect_drift(): on a residual r = y - y_sim (a level that may step and wander, plus white noise) a
// likelihood-ratio scan for a step in the mean between two windows of W samples each side of every sample, the
// statistic standardized by a robust (median absolute deviation) noise scale of the increments, thresholded so
// that on white residuals of N samples a false alarm has probability `false_alarm` in the whole record
// (Bonferroni over N / W effectively independent windows); steps are taken greedily, largest first, one per 2 W
// samples, each re-estimated as the difference of the means between its neighbours. The random-walk level: from
// the step-free increments d of r, var(d) = q + 2 s^2 and cov(d_k, d_{k-1}) = -s^2 (q the walk's variance per
// sample, s^2 the white noise's), so q = var(d) + 2 cov1(d); the walk is reported when q is significantly
// positive (beyond 3 of its standard errors). level: the steps plus the walk's smoothed path (a local-level
// Kalman filter and Rauch-Tung-Striebel smoother with q and s^2) for the plots and the drift-corrected fit %.
//
// What a model's misfit also makes (the real logs of data/real): a wrong or slightly short structure leaves slow,
// stationary structure in the residual (a dip of the UNDCMotor's speed for 0.6 s, an initial transient that x0
// does not hold), which a W-sample scan sees as a step and a short-lag variogram as a walk. Neither persists: a
// step of the sensor holds its new level, a misfit returns to zero. So a step found by the scan is kept only when
// it persists (persistence_windows W on each side, no other step within them, the others taken out; a cluster of
// scan steps is a misfit's excursion, as where friction sticks at a chirp's slow start): that longer-window difference
// keeps at least half the step's height and is significant at the same false-alarm rate against the same difference's
// robust spread over the step-free residual (which holds the misfit's low-frequency content); a step closer than
// that to either end of the record cannot be told from a start-up transient and is not kept. A walk is reported
// only when the variogram still grows beyond N/20 (to N/5) by at least half of what the walk's q predicts: a
// stationary misfit's variogram levels off at twice its variance once past its correlation time.
#pragma once

#include <Eigen/Dense>
#include <string>
#include <vector>

#include "sea/identify/dataset.hpp"
#include "sea/identify/error.hpp"
#include "sea/identify/fit.hpp"

namespace sea::identify {

enum class NoiseModel { kAuto, kWhite, kDrift };

// "auto", "white", "drift".
const char* noise_model_name(NoiseModel m);

struct LevelStep {
  Eigen::Index sample = 0;  // the first sample at the new level
  double time_s = 0.0;      // sample * T
  double height = 0.0;      // new level - old level, in y's units
};

struct DriftOptions {
  double false_alarm = 0.01;  // probability of one false step in a white record
  int window_samples = 0;     // W; 0: 1 % of the record, within 10..200 samples
  int max_steps = 20;
  int persistence_windows = 5;  // a step must hold for this many W each side (see above); 0: no check
  // auto chooses drift when its BIC is lower than white's by more than this (as friction's auto): BIC's ln N per
  // parameter prices the parameters, the margin a model near a tie (exp(-5): 150 to 1 in Bayes-factor terms).
  double bic_margin = 10.0;
};

struct DriftFinding {
  std::vector<LevelStep> steps;
  double walk_std_per_sqrt_s = 0.0;  // random-walk level: its std grows as this * sqrt(t)
  bool walk_found = false;           // walk_std significantly above zero at short lags (used for the drift fit's c)
  bool walk_persists = false;        // and the variogram keeps growing past N/20 (a walk, not a stationary misfit)
  double white_std = 0.0;            // the white part of the residual
  Eigen::VectorXd level;             // the steps plus the smoothed walk (same length as the residual)
  int transient_steps = 0;           // scan steps dropped as not persistent (a misfit's excursion, not a level step)

  bool walk_reported() const { return walk_found && walk_persists; }
  bool found() const { return walk_reported() || !steps.empty(); }
  // "the output steps by +0.52 at t = 6.3 s and by -0.48 at t = 11.8 s; drift 0.03 /sqrt(s)" or "no level steps
  // or drift found". `time_offset_s` is added to the times (the log's own clock: trimmed samples).
  std::string text(double time_offset_s = 0.0) const;
};

// The residual must hold at least 4 W samples (else: nothing found, white_std its std).
DriftFinding detect_drift(const Eigen::VectorXd& residual, double sample_time_s, const DriftOptions& options = {});

// The data of the drift noise model: x[k] - x[k-1] (k = 1..N-1, so N-1 samples) for u and y, each filtered by
// 1 / (1 - c q^-1) from rest; c in [0, 1). `steps` are subtracted from y first (a step modelled as a known level
// shift: one increment less).
Dataset increments(const Dataset& data, double c, const std::vector<LevelStep>& steps = {});

// The MA(1) coefficient c of d = (1 - c q^-1) ε with lag-1 autocorrelation rho = -c / (1 + c^2), clamped to
// [0, max_c] (rho >= 0: 0; rho <= -1/2: max_c).
double ma1_from_lag1(double rho, double max_c = 0.95);

// The white and the drift noise models of the same log compared: the drift model fitted on increments() with c
// and the steps from detect_drift() on the white fit's residuals (then once more from the drift fit's own), both
// likelihoods of y[1..N-1] given y[0], BIC with p ln(N-1) (the drift model pays for c and two per step).
struct NoiseModelComparison {
  NoiseModel chosen = NoiseModel::kWhite;
  FitResult drift_fit;  // on `increments` (its y_sim too)
  Dataset increments;   // the data of the drift fit
  double c = 0.0;       // the increments' filter
  double bic_white = 0.0, bic_drift = 0.0;
  bool confirmed = false;             // the drift model's own residual shows a persistent step or a walk
  DriftFinding finding;               // on the chosen model's residuals on the levels (steps and walk)
  Eigen::VectorXd drift_y_sim;        // the drift model simulated on the levels: G u + mean level + steps
  Eigen::VectorXd drift_level_y_sim;  // G u + the found level (steps and the smoothed walk)
};

// `requested`: kAuto (drift when its BIC is lower by more than options.bic_margin and `confirmed`), kDrift (drift
// whatever BIC says).
// `white` is fit_transfer_function(data, fo).
Result<NoiseModelComparison> compare_noise_models(const Dataset& data, const FitResult& white, const FitOptions& fo,
                                                  NoiseModel requested, const DriftOptions& options = {});

}  // namespace sea::identify
