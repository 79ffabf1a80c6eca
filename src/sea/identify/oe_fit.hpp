// The output-error (simulation-error) refinement: minimize 1/2 sum_k (y_sim[k](theta) - y[k])^2
// with Ceres (Levenberg-Marquardt, dense QR) from a given stable start. y_sim is the exact ZOH
// simulation of oe_model.hpp; the whole record is ONE residual block of N residuals whose Jacobian
// comes from the exact sensitivity simulation (analytic derivatives, not numeric differences), so
// one evaluation costs one pass over the data with the discrete matrices computed once per
// evaluation. The search runs in the section coordinates of sections.hpp (well conditioned at 6-8
// poles), converted to theta for every evaluation and for the result. Stable poles are enforced by rejection: a trial
// theta whose den is not Hurwitz makes the evaluation fail, which Ceres treats as an unsuccessful step (it shrinks the
// trust region and tries a shorter one), so every accepted iterate, and the result, is stable. The start must be stable
// (callers stabilize it first). What it does not do: choose the start, the delay or the structure (fit.hpp does).
#pragma once

#include <Eigen/Dense>

#include "sea/identify/dataset.hpp"
#include "sea/identify/error.hpp"
#include "sea/identify/oe_model.hpp"

namespace sea::identify {

struct OeFitOptions {
  int max_iterations = 100;
  double function_tolerance = 1e-10;  // relative change of the cost (Ceres' meaning)
  double gradient_tolerance = 1e-12;
  double parameter_tolerance = 1e-10;
};

struct OeFitResult {
  Eigen::VectorXd theta;
  Eigen::VectorXd y_sim;
  Eigen::MatrixXd jtj;  // J^T J at theta
  // T = d theta / d phi at the result (sections.hpp; identity below kSectionsFromPoles) and J^T J in phi, T^T J^T
  // J T: the covariance is inverted from it and mapped back, cov_theta = T cov_phi T^T.
  Eigen::MatrixXd search_jacobian;
  Eigen::MatrixXd jtj_search;
  double ssr = 0.0;   // sum of squared residuals
  double cost = 0.0;  // ssr / 2
  int iterations = 0;
  bool converged = false;
};

// Errors: kDidNotConverge (theta0 not stable / not finite, or Ceres failed without any usable
// iterate).
Result<OeFitResult> fit_output_error(const Dataset& data, const OeStructure& structure, const Eigen::VectorXd& theta0,
                                     const OeFitOptions& options = {});

// The same fit on an existing simulator (avoids copying u again when refitting at several
// starts/delays that share the structure).
Result<OeFitResult> fit_output_error(const OeSimulator& sim, const Eigen::VectorXd& y, const Eigen::VectorXd& theta0,
                                     const OeFitOptions& options = {});

}  // namespace sea::identify
