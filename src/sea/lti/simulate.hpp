// Time-domain simulation of discrete SISO systems.
// simulate(): y[k] = C x[k] + D u[k], then x[k+1] = A x[k] + B u[k]; y has the length of u. For a
// strictly proper plant y[0] = C x0, i.e. y[k] depends on u[0..k-1]: the order "measure, compute,
// apply, wait" that a sampled controller and plant::Plant follow. simulate_zoh(): a continuous G(s)
// driven by u held over each period T (exact, via c2d_zoh of its balanced companion realization), with an optional
// integer input delay: the input acting during period k is u[k - input_delay_samples] (0 before).
#pragma once

#include <Eigen/Dense>

#include "sea/lti/state_space.hpp"
#include "sea/lti/transfer_function.hpp"

namespace sea::lti {

// x0 empty means zero initial state. SISO: B one column, C one row (asserted).
Eigen::VectorXd simulate(const DiscreteStateSpace& sys, const Eigen::VectorXd& u, const Eigen::VectorXd& x0 = {});

Eigen::VectorXd simulate_zoh(const TransferFunction& g, const Eigen::VectorXd& u, double sample_time_s,
                             int input_delay_samples = 0);

}  // namespace sea::lti
