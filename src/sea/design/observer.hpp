// State estimation from y alone, for the device: a discrete current estimator or a filtered derivative.
//
// The current estimator predicts with the applied input and corrects with this sample's y:
//   xbar = A_d xhat + B_d u_prev,  xhat = xbar + L (y - C xbar),  error dynamics e+ = (A_d - L C A_d) e.
// observer_gain() places those eigenvalues at exp(p T) for continuous poles p (Ackermann on the pair
// (A_d, C A_d)). default_observer_poles() takes the controller's poles times a factor (faster than the loop, so
// the estimate settles before the loop notices). The filtered derivative (n = 2 only) is x1 = y / c1 and
// x2 = low-passed backward difference; its pole is exp(-2 pi f T).
// Neither models the disturbance: under a constant input disturbance the observer's x2 is biased, which the
// prediction shows. It does not choose between them (DesignOptions does).
#pragma once

#include <Eigen/Dense>
#include <complex>
#include <vector>

#include "sea/design/error.hpp"
#include "sea/lti/state_space.hpp"

namespace sea::design {

// Errors: kInvalidPoles (wrong count or not conjugate-closed), kInvalidModel (the pair is not observable).
Result<Eigen::VectorXd> observer_gain(const lti::DiscreteStateSpace& plant_d,
                                      const std::vector<std::complex<double>>& poles_rad_s);

std::vector<std::complex<double>> default_observer_poles(const Eigen::VectorXcd& controller_poles, double factor);

double derivative_pole(double cutoff_hz, double sample_time_s);

}  // namespace sea::design
