// Continuous -> discrete conversion.
//
// expm(): the matrix exponential, Eigen's MatrixFunctions exp(): scaling and squaring with a Pade
// approximant of degree 3 to 13 chosen by the norm (Higham 2005, the method of MATLAB's expm); accurate to
// ~1e-15 relative for the well-scaled matrices of this project. The one name the layers above call.
// c2d_zoh(): EXACT zero-order-hold discretization, exp([[A B];[0 0]] T) = [[Ad Bd];[0 I]], so the
// discrete model reproduces the continuous one exactly at the sample instants when the input is
// held constant between them (what a DAC and a microcontroller do). Any number of inputs.
// c2d_tustin(): bilinear (trapezoidal) map s = (2/T)(z-1)/(z+1), no prewarping; it matches the
// continuous frequency response well below Nyquist and is what a filter designer may want, not
// what a sampled plant does (use ZOH for the plant).
#pragma once

#include <Eigen/Dense>

#include "sea/lti/state_space.hpp"
#include "sea/lti/transfer_function.hpp"

namespace sea::lti {

Eigen::MatrixXd expm(const Eigen::MatrixXd& m);

// sample_time_s > 0 (asserted).
DiscreteStateSpace c2d_zoh(const StateSpace& sys, double sample_time_s);
// Via controllable_canonical(g).
DiscreteStateSpace c2d_zoh(const TransferFunction& g, double sample_time_s);
DiscreteStateSpace c2d_tustin(const StateSpace& sys, double sample_time_s);

}  // namespace sea::lti
