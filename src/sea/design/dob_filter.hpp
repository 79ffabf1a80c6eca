// The disturbance observer's filters: Q(s) and its discrete realization for the device.
//
// Q(s) is a Butterworth low-pass of order >= the plant's relative degree (the paper: 2nd order at 5 Hz,
// Q = wc^2 / (s^2 + 1.4142 wc s + wc^2)), so Q / Pn is proper. On the device the DOB must neither form an
// algebraic loop nor invert the ZOH sampling zero of the sampled plant P_d(z) = B_d(z) / A_d(z) (that zero sits
// near -1 for relative degree 2: inverting it rings at Nyquist). discretize_dob() therefore builds
//     Q_d(z) = kappa B_d(z) / D(z),   Q_d / P_d = kappa A_d(z) / D(z),
// with D(z) the Butterworth poles mapped by z = exp(p T) (times z^(n - m) when the plant order n exceeds the filter
// order m) and kappa giving Q_d(1) = 1. Both are proper, Q_d is strictly proper (d_e uses u up to k-1), and for the
// nominal plant d_e = Q_d d holds exactly at the samples for a held disturbance. For a plant without finite zeros
// Q_d matches Q(s) up to the sampling zero; a plant with zeros passes them into Q_d (documented trade-off: the
// alternative would invert them). The device runs both as second-order sections (q_u = z Q_d fed with u_{k-1}).
#pragma once

#include <Eigen/Dense>
#include <complex>

#include "sea/design/error.hpp"
#include "sea/device/controller.hpp"
#include "sea/lti/transfer_function.hpp"

namespace sea::design {

// Butterworth Q(s) of the given order with unit DC gain and cutoff (-3 dB) cutoff_hz.
lti::TransferFunction butterworth_q(int order, double cutoff_hz);

struct DiscreteDob {
  lti::TransferFunction q_d;        // Q_d(z), descending powers of z
  lti::TransferFunction q_over_pd;  // Q_d(z) / P_d(z)
  device::SosFilter q_u;            // z Q_d(z) as sections (fed with u_{k-1})
  device::SosFilter q_over_pn;      // Q_d / P_d as sections (fed with y_k)
};

// Errors: kInvalidOption (order < 1, or > 4 after padding, cutoff <= 0 or >= Nyquist), kNumerical.
Result<DiscreteDob> discretize_dob(const lti::TransferFunction& plant, int q_order, double cutoff_hz,
                                   double sample_time_s);

// G(z) with z = exp(j w T) for a TransferFunction holding a discrete G(z).
std::complex<double> eval_discrete(const lti::TransferFunction& g, double w_rad_s, double sample_time_s);

// N(z)/D(z) (descending in z, deg N <= deg D <= 2 * kMaxSections, D monic) as cascaded sections.
Result<device::SosFilter> to_sos(const Eigen::VectorXd& num, const Eigen::VectorXd& den);

// The cascade's response at z = exp(j w T) (for tests and plots).
std::complex<double> sos_response(const device::SosFilter& f, double w_rad_s, double sample_time_s);

}  // namespace sea::design
