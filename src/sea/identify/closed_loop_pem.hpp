// The refinement of a closed-loop plant fit by the direct prediction-error method (Ljung, System Identification,
// 2nd ed., 13.4; Forssell and Ljung 1999). The two-stage fit (closed_loop.hpp) is consistent but throws away the
// part of u that the loop's noise drives, which carries most of the information; the direct method uses the measured
// u as it is and stays consistent under feedback when its noise model describes the disturbance. Needing no model of
// the controller, it suits the (nonlinear) ISMC. The model is a load at the plant input:
//
//   y = G(s) (u + d) + level + v,   d[k+1] = alpha d[k] + eta[k],   v, eta white, var eta / var v = q,
//
// G's exact ZOH discretization (lti::c2d_zoh, the delay of the start or none) with d as one more state held over the
// sample; the criterion is the sum of the squared innovations of its steady-state Kalman predictor, run over the whole
// log from rest (the first 0.5 s not counted), minimized by Levenberg-Marquardt over phi = [G's b and a, logit alpha,
// ln q, level] with the Jacobian by forward differences (a pass over the log per parameter: ~0.5 s on 60 000
// samples). The load's spectrum then has G's poles, so the noise, which the loop feeds to u, informs G instead of
// biasing it. A load anywhere else (at the output, a drifting sensor) or far from AR(1) is not this model: then the
// specification check below usually rejects the refinement.
//
// The second load model (load_hold_samples H > 1): a load held over H samples, a new independent value every H
// samples (a load commanded at a lower rate; the virtual SEA's random load, held 10 ms), its phase the one of the H
// with the lowest criterion. The predictor is then periodic (H Kalman gains, the load state kept within a hold and
// replaced at its end) and the criterion the concentrated likelihood (the innovations scaled per phase by
// exp((mean ln S - ln S_p) / 2), S_p their variance). On the virtual SEA this is the exact model: its sigma is the
// Cramer-Rao bound of the experiment, and it reaches it (tests/bench/closed_loop_identify_bench.cpp, 60 s square
// wave, 90 seeds: RMSE b0 3.8 %, a1 3.9 %, a0 3.1 % against a mean sigma 3.9, 4.0, 3.3 %; the AR(1) default 5.1, 5.0,
// 4.4 % against 5.1, 5.1, 4.2 %). No stationary load model closes that gap: the AR(1) misses only the load's
// cyclostationarity (in the band where the load dominates y, below ~10 Hz, a 10 ms hold is white to 3 %); on seeds
// 1-30 ARMA(1,1) gave the AR(1)'s RMSE within 1 % with sigma not determined (the MA zero) on half the runs, and AR(2)
// failed 3 of 30 fits (its 27 others 3.2, 3.3, 2.8 %, sigma 4.6 %), so the AR(1) stays the default.
//
// The two-stage fit is the start and the fallback: the refinement is kept only when it lowers the criterion of the
// start (G of the two-stage fit with alpha and q fitted to it); otherwise the start stands and `note` says why. At the
// start's delay the two G are compared (a Hausman-type check: chi^2 of their difference by their summed covariances,
// the start's in the sandwich form): beyond its 99 % point a warning says the load model may be wrong. sigma: sigma^2
// (J^T J)^-1 of phi, G's block, the PEM covariance, valid under feedback (tests/bench/closed_loop_identify_bench.cpp:
// 83-90 % of 60 s square-wave runs within 1 sigma on seeds 1-30, 72-77 % on seeds 31-90). The initial state and the
// levels of G's output on the measured u over the start's samples (the plots, fit %, model.json) are fitted to G by
// linear least squares; their sigma from the sandwich form.
#pragma once

#include <Eigen/Dense>
#include <string>

#include "sea/identify/error.hpp"
#include "sea/identify/fit.hpp"

namespace sea::identify {

inline constexpr int kMaxPemIterations = 50;

struct PemRefinement {
  bool used = false;               // the refinement's criterion is lower than the start's: `fit` replaces the start
  FitResult fit;                   // G with the measured u on the samples [from, to) (its y_sim, theta, sigma)
  double alpha = 0.0;              // the load's pole per sample
  double disturbance_ratio = 0.0;  // the load's innovation std over the sensor noise's
  int hold_samples = 0;            // > 0: the load was modelled as held over this many samples (load_hold_samples)
  int hold_phase = 0;              // its phase: a new value at the samples k with (k + phase) % hold == 0
  int iterations = 0;              // Levenberg-Marquardt steps of the kept delay
  int delay_samples = 0;           // the delay the criterion chose
  double start_rms = 0.0;          // sqrt(criterion / M) of the two-stage G (its innovations' rms)
  double refined_rms = 0.0;        // the same for the refined G
  Eigen::VectorXd innovations;     // the predictor's innovations on the last samples (at most to - from)
  Eigen::VectorXd innovations_u;   // u on the same samples (for the residual tests)
  // The one-step-ahead prediction fit on the same samples, 100 (1 - |e| / |y - mean y|) with e the innovations
  // (MATLAB's compare at horizon 1): what the method minimises. fit.fit_percent is G alone simulated on the measured
  // u, which a large load (the part of y the predictor explains from past y) keeps low.
  double prediction_fit_percent = 0.0;
  // The refined G against the start, by their summed covariances (gap_limit 0: not checked, another delay).
  double gap_chi2 = 0.0, gap_limit = 0.0;
  std::string note;  // why the start stands, when it does
};

// u, y: the measured (preprocessed) log, whole; [from, to): the samples the start was fitted on (from >= 1), where
// `start` (a fit of some input -> y, its structure and delay kept) is refined with the measured u; load_hold_samples
// > 1: the load held over that many samples, else AR(1). Errors:
// kTooFewSamples (fewer than 20 samples per parameter of the joint model), kNumerical (G's start not simulable on u).
Result<PemRefinement> refine_under_feedback(const Eigen::VectorXd& u, const Eigen::VectorXd& y, Eigen::Index from,
                                            Eigen::Index to, double sample_time_s, const FitResult& start,
                                            int load_hold_samples = 0);

}  // namespace sea::identify
