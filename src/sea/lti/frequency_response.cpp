#include "sea/lti/frequency_response.hpp"

#include <cassert>
#include <cmath>
#include <numbers>

namespace sea::lti {
namespace {

std::complex<double> resolvent_gain(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b, const Eigen::MatrixXd& c,
                                    const Eigen::MatrixXd& d, std::complex<double> s) {
  assert(b.cols() == 1 && c.rows() == 1);
  const Eigen::Index n = a.rows();
  if (n == 0) {
    return d(0, 0);
  }
  const Eigen::MatrixXcd m = s * Eigen::MatrixXcd::Identity(n, n) - a.cast<std::complex<double>>();
  const Eigen::VectorXcd x = m.partialPivLu().solve(b.col(0).cast<std::complex<double>>());
  return (c.row(0).cast<std::complex<double>>() * x)(0) + d(0, 0);
}

}  // namespace

Eigen::VectorXcd freqresp(const TransferFunction& g, const Eigen::VectorXd& w_rad_s) {
  Eigen::VectorXcd r(w_rad_s.size());
  for (Eigen::Index i = 0; i < w_rad_s.size(); ++i) {
    r(i) = g.eval(std::complex<double>(0.0, w_rad_s(i)));
  }
  return r;
}

std::complex<double> freqresp(const StateSpace& sys, double w_rad_s) {
  return resolvent_gain(sys.A, sys.B, sys.C, sys.D, std::complex<double>(0.0, w_rad_s));
}

std::complex<double> freqresp(const DiscreteStateSpace& sys, double w_rad_s) {
  const std::complex<double> z = std::polar(1.0, w_rad_s * sys.sample_time_s);
  return resolvent_gain(sys.A, sys.B, sys.C, sys.D, z);
}

Eigen::VectorXd logspace_hz(double f_lo_hz, double f_hi_hz, int n) {
  assert(f_lo_hz > 0.0 && f_hi_hz > 0.0 && n >= 1);
  Eigen::VectorXd f(n);
  if (n == 1) {
    f(0) = f_lo_hz;
    return f;
  }
  const double lo = std::log(f_lo_hz);
  const double step = (std::log(f_hi_hz) - lo) / static_cast<double>(n - 1);
  for (int i = 0; i < n; ++i) {
    f(i) = std::exp(lo + step * static_cast<double>(i));
  }
  f(0) = f_lo_hz;
  f(n - 1) = f_hi_hz;
  return f;
}

double magnitude_db(std::complex<double> g) { return 20.0 * std::log10(std::abs(g)); }

double phase_deg(std::complex<double> g) { return std::arg(g) * 180.0 / std::numbers::pi; }

}  // namespace sea::lti
