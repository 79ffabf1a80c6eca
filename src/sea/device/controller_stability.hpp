// Schur stability of a small square matrix (n <= kMaxOrder) without heap: characteristic polynomial by
// Faddeev-LeVerrier, then the Schur-Cohn step-down test (all reflection coefficients |k| < 1 <=> all roots
// strictly inside the unit circle). Used by validate() on the device; double precision because it runs once per
// upload, not per sample. It does not compute the eigenvalues themselves.
#pragma once

#include <array>

#include "sea/device/controller.hpp"

namespace sea::device {

using SmallMatrix = std::array<std::array<double, kMaxOrder>, kMaxOrder>;

// Coefficients c[0..n] of det(zI - M) = z^n + c[1] z^(n-1) + ... + c[n] (c[0] = 1).
std::array<double, kMaxOrder + 1> characteristic_polynomial(const SmallMatrix& m, int n);

// True when every root of the monic polynomial c[0..n] lies strictly inside the unit circle (with a small
// margin `margin` on the reflection coefficients: |k| <= 1 - margin).
bool schur_stable(const std::array<double, kMaxOrder + 1>& c, int n, double margin = 1e-9);

inline bool matrix_schur_stable(const SmallMatrix& m, int n) {
  return schur_stable(characteristic_polynomial(m, n), n);
}

}  // namespace sea::device
