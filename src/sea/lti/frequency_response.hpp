// Frequency responses: G(jw) of a continuous transfer function or state-space model, and G(e^{jwT})
// of a discrete state-space model, at angular frequencies in rad/s; plus a log-spaced frequency
// grid in Hz for Bode plots and FRF comparisons. Frequencies above Nyquist are allowed for the
// discrete response (it is periodic); the caller decides what makes sense.
#pragma once

#include <Eigen/Dense>
#include <complex>

#include "sea/lti/state_space.hpp"
#include "sea/lti/transfer_function.hpp"

namespace sea::lti {

Eigen::VectorXcd freqresp(const TransferFunction& g, const Eigen::VectorXd& w_rad_s);
// SISO continuous state space: C (jw I - A)^-1 B + D.
std::complex<double> freqresp(const StateSpace& sys, double w_rad_s);
// SISO discrete state space: C (e^{jwT} I - A)^-1 B + D.
std::complex<double> freqresp(const DiscreteStateSpace& sys, double w_rad_s);

// n >= 2 frequencies from f_lo_hz to f_hi_hz (both > 0, included), equally spaced in log(f); n == 1
// gives [f_lo_hz].
Eigen::VectorXd logspace_hz(double f_lo_hz, double f_hi_hz, int n);

// 20 log10 |g| and the phase in degrees (in (-180, 180]).
double magnitude_db(std::complex<double> g);
double phase_deg(std::complex<double> g);

}  // namespace sea::lti
