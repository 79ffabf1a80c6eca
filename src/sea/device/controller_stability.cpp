#include "sea/device/controller_stability.hpp"

#include <cmath>

namespace sea::device {

SmallPolynomial characteristic_polynomial(const SmallMatrix& m, int n) {
  // Faddeev-LeVerrier: M_1 = I, c_k = -tr(A M_k) / k, M_{k+1} = A M_k + c_k I.
  SmallPolynomial c{};
  c[0] = 1.0;
  SmallMatrix mk{};
  for (int i = 0; i < n; ++i) mk[static_cast<size_t>(i)][static_cast<size_t>(i)] = 1.0;
  for (int k = 1; k <= n; ++k) {
    SmallMatrix am{};
    for (int i = 0; i < n; ++i) {
      for (int j = 0; j < n; ++j) {
        double acc = 0.0;
        for (int l = 0; l < n; ++l) {
          acc += m[static_cast<size_t>(i)][static_cast<size_t>(l)] * mk[static_cast<size_t>(l)][static_cast<size_t>(j)];
        }
        am[static_cast<size_t>(i)][static_cast<size_t>(j)] = acc;
      }
    }
    double trace = 0.0;
    for (int i = 0; i < n; ++i) trace += am[static_cast<size_t>(i)][static_cast<size_t>(i)];
    c[static_cast<size_t>(k)] = -trace / static_cast<double>(k);
    for (int i = 0; i < n; ++i) {
      for (int j = 0; j < n; ++j) {
        mk[static_cast<size_t>(i)][static_cast<size_t>(j)] =
            am[static_cast<size_t>(i)][static_cast<size_t>(j)] + (i == j ? c[static_cast<size_t>(k)] : 0.0);
      }
    }
  }
  return c;
}

bool schur_stable(const SmallPolynomial& c, int n, double margin) {
  SmallPolynomial a = c;
  for (int m = n; m >= 1; --m) {
    if (!std::isfinite(a[0]) || a[0] == 0.0) return false;
    const double k = a[static_cast<size_t>(m)] / a[0];
    if (!std::isfinite(k) || std::fabs(k) >= 1.0 - margin) return false;
    SmallPolynomial b{};
    for (int i = 0; i < m; ++i) {
      b[static_cast<size_t>(i)] = (a[static_cast<size_t>(i)] - k * a[static_cast<size_t>(m - i)]) / (1.0 - k * k);
    }
    a = b;
  }
  return true;
}

}  // namespace sea::device
