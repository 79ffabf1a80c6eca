// Continuous -> discrete conversion.
//
// expm(): the matrix exponential, Eigen's MatrixFunctions exp(): scaling and squaring with a Pade
// approximant of degree 3 to 13 chosen by the norm (Higham 2005, the method of MATLAB's expm); accurate to
// ~1e-15 relative for the well-scaled matrices of this project. The one name the layers above call.
// balancing_scaling() / expm_balanced(): Osborne's diagonal balancing (as LAPACK's gebal, by powers of
// two, so the similarity D^-1 M D is exact) and exp(M) = D exp(D^-1 M D) D^-1. A companion matrix at
// 8 poles and 1e3 rad/s has entries from 1 to 1e24, on which scaling and squaring loses everything
// (the result is not finite); balanced, its entries are all of the poles' size.
// c2d_zoh(): EXACT zero-order-hold discretization, exp([[A B];[0 0]] T) = [[Ad Bd];[0 I]] (by expm_balanced), so the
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

// The diagonal d (powers of two) with D^-1 m D balanced: row and column i of every off-diagonal part
// within a factor 2 of each other in 1-norm. A zero row or column is left alone; a non-finite m gets d = 1.
Eigen::VectorXd balancing_scaling(const Eigen::MatrixXd& m);
Eigen::MatrixXd expm_balanced(const Eigen::MatrixXd& m);

// sample_time_s > 0 (asserted).
DiscreteStateSpace c2d_zoh(const StateSpace& sys, double sample_time_s);
// Via controllable_canonical(g) (its state coordinates; the exponential is balanced either way).
DiscreteStateSpace c2d_zoh(const TransferFunction& g, double sample_time_s);
// The same system in the coordinates x = D z where A is balanced (balancing_scaling): A' = D^-1 A D,
// B' = D^-1 B, C' = C D. The transfer function is unchanged; a high-order companion form becomes a
// realization whose exponential and whose simulated states stay finite and accurate.
StateSpace balanced_realization(const StateSpace& sys);
DiscreteStateSpace c2d_tustin(const StateSpace& sys, double sample_time_s);

}  // namespace sea::lti
