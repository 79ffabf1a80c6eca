#include "sea/lti/transfer_function.hpp"

#include <cassert>
#include <cmath>
#include <string>

namespace sea::lti {
namespace {

Eigen::VectorXd to_vector(const std::vector<double>& v) {
  Eigen::VectorXd r(static_cast<Eigen::Index>(v.size()));
  for (size_t i = 0; i < v.size(); ++i) {
    r(static_cast<Eigen::Index>(i)) = v[i];
  }
  return r;
}

// Index of the first non-zero coefficient, or size when all are zero.
Eigen::Index first_nonzero(const Eigen::VectorXd& p) {
  Eigen::Index i = 0;
  while (i < p.size() && p(i) == 0.0) {
    ++i;
  }
  return i;
}

}  // namespace

int TransferFunction::order() const { return static_cast<int>(den.size()) - 1; }

int TransferFunction::relative_degree() const {
  const Eigen::Index lead = first_nonzero(num);
  const Eigen::Index deg_num = lead >= num.size() ? 0 : num.size() - 1 - lead;
  return order() - static_cast<int>(deg_num);
}

std::complex<double> TransferFunction::eval(std::complex<double> s) const {
  return poly_eval(num, s) / poly_eval(den, s);
}

double TransferFunction::dc_gain() const {
  assert(num.size() > 0 && den.size() > 0);
  return num(num.size() - 1) / den(den.size() - 1);
}

TransferFunction TransferFunction::normalized() const {
  assert(den.size() > 0 && den(0) != 0.0);
  return TransferFunction{poly_trim(num) / den(0), den / den(0)};
}

Result<TransferFunction> make_transfer_function(std::vector<double> num, std::vector<double> den) {
  if (num.empty()) {
    return fail(ErrorCode::kInvalid, "numerator is empty: expected at least one coefficient");
  }
  if (den.empty()) {
    return fail(ErrorCode::kInvalid, "denominator is empty: expected at least one coefficient");
  }
  for (size_t i = 0; i < num.size(); ++i) {
    if (!std::isfinite(num[i])) {
      return fail(ErrorCode::kInvalid, "numerator coefficient " + std::to_string(i) + " is not a finite number");
    }
  }
  for (size_t i = 0; i < den.size(); ++i) {
    if (!std::isfinite(den[i])) {
      return fail(ErrorCode::kInvalid, "denominator coefficient " + std::to_string(i) + " is not a finite number");
    }
  }
  if (den.front() == 0.0) {
    return fail(ErrorCode::kInvalid,
                "denominator's leading coefficient (highest power of s) is 0: expected a non-zero "
                "value (drop leading zeros)");
  }
  TransferFunction g{poly_trim(to_vector(num)), to_vector(den)};
  const int deg_num = static_cast<int>(g.num.size()) - 1;
  if (deg_num > g.order()) {
    return fail(ErrorCode::kInvalid, "improper transfer function: numerator degree " + std::to_string(deg_num) +
                                         " exceeds denominator degree " + std::to_string(g.order()));
  }
  return g;
}

Eigen::VectorXcd poles(const TransferFunction& g) { return poly_roots(g.den); }

Eigen::VectorXcd zeros(const TransferFunction& g) { return poly_roots(g.num); }

TransferFunction series(const TransferFunction& a, const TransferFunction& b) {
  return TransferFunction{poly_mul(a.num, b.num), poly_mul(a.den, b.den)};
}

TransferFunction feedback(const TransferFunction& g, const TransferFunction& h) {
  // g / (1 + g h) = (ng dh) / (dg dh + ng nh)
  return TransferFunction{poly_mul(g.num, h.den), poly_add(poly_mul(g.den, h.den), poly_mul(g.num, h.num))};
}

}  // namespace sea::lti
