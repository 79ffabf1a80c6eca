// Real polynomials as Eigen vectors of coefficients in DESCENDING powers: p = [p0 p1 ... pn] means
// p0 s^n + p1 s^(n-1) + ... + pn (MATLAB's convention, so numbers can be compared with the paper
// and with MATLAB/Octave output directly). These are the small building blocks of transfer-function
// algebra: evaluation (Horner), products, sums, roots (eigenvalues of the companion matrix) and the
// inverse, the polynomial with given roots. Not a general polynomial library: no division, no
// GCD/cancellation.
#pragma once

#include <Eigen/Dense>
#include <complex>

namespace sea::lti {

// p(s) by Horner's rule. An empty polynomial evaluates to 0.
std::complex<double> poly_eval(const Eigen::VectorXd& p, std::complex<double> s);

// The product p * q (coefficient convolution).
Eigen::VectorXd poly_mul(const Eigen::VectorXd& p, const Eigen::VectorXd& q);

// The sum p + q (aligned at the constant term).
Eigen::VectorXd poly_add(const Eigen::VectorXd& p, const Eigen::VectorXd& q);

// p scaled by c.
Eigen::VectorXd poly_scale(const Eigen::VectorXd& p, double c);

// p without leading coefficients whose magnitude is <= tol * max|p_i| (exact zeros when tol = 0).
// Keeps at least one coefficient.
Eigen::VectorXd poly_trim(const Eigen::VectorXd& p, double tol = 0.0);

// The roots of p (leading zeros trimmed first): eigenvalues of its companion matrix. A constant has
// none. Exact zero trailing coefficients give roots exactly 0 (listed last).
Eigen::VectorXcd poly_roots(const Eigen::VectorXd& p);

// The monic polynomial prod (s - r_i) with REAL coefficients: complex roots are expected in
// conjugate pairs (any imaginary part left over by rounding is dropped). An empty root list gives
// [1].
Eigen::VectorXd poly_from_roots(const Eigen::VectorXcd& roots);

}  // namespace sea::lti
