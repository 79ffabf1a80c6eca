// The steady-state Kalman extended-state estimator (ESO) and its jump detector's threshold, for the device's
// Estimator::kKalmanEso.
//
// Model (discrete, at the device rate): the plant's ZOH x+ = A_d x + B_d (u + d), y = C x + v, with the input
// disturbance as a random walk d+ = d + w. Augmented z = (x, d): A_a = [[A_d, B_d], [0, 1]], C_a = [C, 0],
// process covariance Q_a = diag(0, ..., 0, q T) (q: the disturbance-rate intensity, u^2/s), measurement
// variance R (y^2: the sensor's noise_std^2 plus, if given, the ADC step^2 / 12).
// solve_filter_dare() finds the stabilizing prior covariance P of
//     P = A P A' - A P C' (C P C' + R)^-1 C P A' + Q
// by the structured doubling algorithm (quadratic convergence, then a residual check); kalman_eso() gives the
// current-estimator gain L = P C_a' / S with S = C_a P C_a' + R, the innovation variance. glr_threshold() is
// the chi-square(1) level h of the matched-filter test: each onset's statistic is chi-square(1) under noise
// alone (white innovations of variance S); with m onsets tested per sample (j_min..M-1) and fs samples per
// second, a union (Bonferroni) bound over onsets and samples gives at most 3600 fs m P(chi2_1 > h) false
// alarms per hour (whatever the correlation between them); h makes that equal to the requested rate.
// It does not simulate or choose q (design.cpp and the tune do).
#pragma once

#include <Eigen/Dense>

#include "sea/design/error.hpp"
#include "sea/lti/state_space.hpp"

namespace sea::design {

struct DareSolution {
  Eigen::MatrixXd p;      // the stabilizing solution (symmetric, >= 0)
  int iterations = 0;     // doubling steps
  double residual = 0.0;  // ||P - Ric(P)||_F / max(||P||_F, tiny)
};

// Errors: kInvalidModel (sizes, R not > 0, no convergence or a residual above 1e-9: not stabilizable or
// detectable).
Result<DareSolution> solve_filter_dare(const Eigen::MatrixXd& a, const Eigen::MatrixXd& c, const Eigen::MatrixXd& q,
                                       const Eigen::MatrixXd& r);

// ||P - Ric(P)||_F / ||P||_F for the filter Riccati map above (R 1 x 1 or p x p).
double filter_dare_residual(const Eigen::MatrixXd& a, const Eigen::MatrixXd& c, const Eigen::MatrixXd& q,
                            const Eigen::MatrixXd& r, const Eigen::MatrixXd& p);

struct KalmanEso {
  Eigen::MatrixXd a_aug;        // (n+1) x (n+1)
  Eigen::RowVectorXd c_aug;     // 1 x (n+1)
  Eigen::MatrixXd p;            // prior covariance
  Eigen::VectorXd l;            // (n+1): observer_l = l.head(n), eso_l_d = l(n)
  double innovation_var = 0;    // S
  double measurement_var = 0;   // R
  double intensity = 0;         // q (u^2/s)
  Eigen::VectorXcd error_eigs;  // eig((I - L C_a) A_a)
};

// Errors: kInvalidOption (measurement_var or intensity not > 0, or not finite); kInvalidModel when d is not
// detectable from y (the DC gain C (I - A_d)^-1 B_d below 1e-9 of |C| |(I - A_d)^-1 B_d|: a zero at or next to
// s = 0); those of solve_filter_dare.
Result<KalmanEso> kalman_eso(const lti::DiscreteStateSpace& plant_d, double measurement_var, double intensity);

// P(chi2_1 > h) = erfc(sqrt(h / 2)).
double chi2_1_tail(double h);
// The h with 3600 fs tested_onsets chi2_1_tail(h) = false_alarms_per_hour (tested_onsets >= 1, rate, fs > 0).
double glr_threshold(double false_alarms_per_hour, int tested_onsets, double sample_rate_hz);

}  // namespace sea::design
