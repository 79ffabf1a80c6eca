// A continuous-time SISO transfer function G(s) = num(s) / den(s), coefficients in DESCENDING
// powers of s (see polynomial.hpp), e.g. the paper's plant: num = [0.6945], den =
// [1, 21.57, 49.95]. Invariant: den is non-empty with den(0) != 0 and deg num <= deg den (proper).
// Code that builds one from numbers a person typed should use make_transfer_function(), which
// checks that and says what is wrong; the rest of the layer asserts it. The same struct holds a
// discrete G(z) when a caller says so (the algebra is the same); freqresp() and dc_gain() here
// interpret it as continuous. What it is not: no pole-zero cancellation, no time delay term (delays
// are samples in simulate_zoh).
#pragma once

#include <Eigen/Dense>
#include <complex>
#include <vector>

#include "sea/lti/error.hpp"
#include "sea/lti/polynomial.hpp"

namespace sea::lti {

struct TransferFunction {
  Eigen::VectorXd num;  // descending powers of s
  Eigen::VectorXd den;  // descending powers of s, den(0) != 0

  // deg den.
  int order() const;
  // deg den - deg num (after trimming leading zeros of num); 0 for a biproper G.
  int relative_degree() const;
  // G(s) at a complex s.
  std::complex<double> eval(std::complex<double> s) const;
  // G(0) = num(end) / den(end); +-infinity (or NaN for 0/0) when G has a pole at the origin.
  double dc_gain() const;
  // The same G with den(0) = 1 and leading zero coefficients of num trimmed.
  TransferFunction normalized() const;
};

// Validating constructor for numbers from a file or a command line. Errors (kInvalid, message names
// the argument): empty num or den, a non-finite coefficient, den's leading coefficient zero,
// all-zero den, improper (deg num > deg den after trimming num's leading zeros). Leading zeros of
// num are trimmed.
Result<TransferFunction> make_transfer_function(std::vector<double> num, std::vector<double> den);

// Roots of den (poles) and of num (zeros).
Eigen::VectorXcd poles(const TransferFunction& g);
Eigen::VectorXcd zeros(const TransferFunction& g);

// Products and feedback for block diagrams: series(a, b) = a * b; feedback(g, h) = g / (1 + g h)
// (negative feedback). The results are not simplified (common factors stay).
TransferFunction series(const TransferFunction& a, const TransferFunction& b);
TransferFunction feedback(const TransferFunction& g, const TransferFunction& h);

}  // namespace sea::lti
