// Realizations between transfer functions and state space (SISO).
//
// controllable_canonical() uses the PAPER's form (eq. 13): for
//   G = (b_m s^m + ... + b_0) / (s^n + a_{n-1} s^{n-1} + ... + a_0)
// the states are x1, x1', ..., x1^(n-1) with
//   A = [0 1 0 ...; 0 0 1 ...; ...; -a0 -a1 ... -a_{n-1}],  B = [0 ... 0 1]',
//   C = [b0 b1 ... b_m 0 ...],
// so for the paper's G: A = [0 1; -49.95 -21.57], B = [0; 1], C = [0.6945 0], x1 = y / b0,
// x2 = x1'. A biproper G (deg num = deg den) is split into D = num(0)/den(0) plus a strictly
// proper rest.
//
// to_transfer_function() goes back: den = det(sI - A) from the eigenvalues of A, num from the
// Markov parameters C A^k B (no cancellation, so the tiny numerator of a fast-sampled ZOH model
// keeps its relative accuracy); leading numerator coefficients at rounding level are dropped.
// Accurate for the small orders used here (n <= ~6); not a minimal-realization tool (no pole-zero
// cancellation).
#pragma once

#include "sea/lti/state_space.hpp"
#include "sea/lti/transfer_function.hpp"

namespace sea::lti {

StateSpace controllable_canonical(const TransferFunction& g);

// SISO only (B one column, C one row); den monic.
TransferFunction to_transfer_function(const StateSpace& sys);

// The same for a discrete system: the result is G(z) in descending powers of z.
TransferFunction to_transfer_function(const DiscreteStateSpace& sys);

}  // namespace sea::lti
