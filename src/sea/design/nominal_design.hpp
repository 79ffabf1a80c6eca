// The nominal controller: the plant in the paper's state form and the state feedback u0 = K x + N r.
//
// design_nominal() realizes G(s) in the paper's controllable canonical form (x1 = y / b0 for a plant without
// zeros, x2 = x1', B = [0 ... 1]') and places the poles of A + B K with the PAPER's sign convention u0 = +K x
// (for the companion form: K_i = a_i - alpha_i, where alpha is the desired characteristic polynomial; the paper's
// G and poles -4, -5 give K = [29.95, 12.57]). N gives unit DC gain from r to y in continuous time.
// It refuses: a non-finite, improper or zero-gain model, an unstable one (the identified SEA is stable: an unstable
// fit is almost surely a bad fit), one with a pole-zero cancellation (the cancelled mode is uncontrollable or
// unobservable), the wrong number of poles, poles not in the open left half plane and complex poles without their
// conjugate. It does not discretize (see device_params.hpp).
#pragma once

#include <Eigen/Dense>
#include <complex>
#include <vector>

#include "sea/design/error.hpp"
#include "sea/lti/state_space.hpp"
#include "sea/lti/transfer_function.hpp"

namespace sea::design {

struct NominalDesign {
  lti::TransferFunction plant;       // normalized (den(0) = 1)
  lti::StateSpace realization;       // paper's form
  Eigen::VectorXcd poles;            // requested closed-loop poles (rad/s)
  Eigen::RowVectorXd k;              // u0 = k x + feedforward r
  double feedforward = 0.0;          // N
  Eigen::VectorXd closed_loop_char;  // det(sI - (A + B K)), descending
};

// Checks a model for use by the design. Errors: kInvalidModel.
Result<lti::TransferFunction> check_model(const lti::TransferFunction& g);

// Checks a pole set of the plant's order. Errors: kInvalidPoles.
Result<Eigen::VectorXcd> check_poles(const std::vector<std::complex<double>>& poles, int order);

// Errors: those of check_model and check_poles; kNumerical when C (A + B K)^-1 B = 0 (no unit DC gain possible).
Result<NominalDesign> design_nominal(const lti::TransferFunction& g, const std::vector<std::complex<double>>& poles);

// Default poles when none are given: the paper's -4, -5 for n = 2; for other orders, n real poles spread from -4
// to -4 - (n - 1) (a slow, calm loop like the paper's).
std::vector<std::complex<double>> default_poles(int order);

}  // namespace sea::design
