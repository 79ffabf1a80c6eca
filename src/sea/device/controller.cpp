#include "sea/device/controller.hpp"

#include <cmath>

#include "sea/device/controller_math.hpp"
#include "sea/device/controller_sos.hpp"
#include "sea/device/jump_detector.hpp"

namespace sea::device {

using controller_detail::clampf;
using controller_detail::dot;
using controller_detail::order_of;
using controller_detail::predict;
using controller_detail::Vec;

namespace {

// The state estimate from y (observer or filtered derivative). *d_hat: the ESO's disturbance estimate (else
// untouched); *jump: whether the jump detector corrected the estimate.
Vec estimate(const ControllerParams& p, ControllerState* st, float y, int n, float* d_hat, bool* jump) {
  Vec x{};
  if (p.estimator == Estimator::kFilteredDerivative) {
    const float x1 = p.c[0] != 0.0f ? y / p.c[0] : 0.0f;
    const float x1_prev = p.c[0] != 0.0f ? st->y / p.c[0] : 0.0f;
    if (st->started) {
      const float raw = (x1 - x1_prev) * static_cast<float>(p.sample_rate_hz);
      st->deriv = p.deriv_pole * st->deriv + (1.0f - p.deriv_pole) * raw;
    }
    x[0] = x1;
    if (n > 1) x[1] = st->deriv;
    return x;
  }
  // Current estimator: predict with the input the plant really gets, the applied u plus (with the DOB or the
  // ESO) the estimated input disturbance (without it, a constant d biases the estimate by a full step response),
  // then correct with this sample's y.
  const bool eso = p.estimator == Estimator::kKalmanEso;
  const float u_plant = p.dob_enabled || eso ? st->u + st->d_e : st->u;
  const Vec xbar = st->started ? predict(p, st->x, u_plant, n) : st->x;
  const float innovation = y - dot(p.c, xbar, n);
  for (int i = 0; i < n; ++i) {
    x[static_cast<size_t>(i)] = xbar[static_cast<size_t>(i)] + p.observer_l[static_cast<size_t>(i)] * innovation;
  }
  if (!eso) return x;
  float d = st->d_e + p.eso_l_d * innovation;
  if (p.glr_enabled && st->started && glr_update(p, st, innovation, n, &x, &d)) *jump = true;
  *d_hat = d;
  return x;
}

// The friction feed-forward u_f for the state estimate x (controller_params.hpp: coulomb_positive, friction_band).
float friction_feedforward(const ControllerParams& p, const Vec& x, int n) {
  if (n < 2 || !(p.coulomb_positive > 0.0f || p.coulomb_negative > 0.0f)) return 0.0f;
  const float v = std::fabs(p.c[0]) * x[1];
  const float ramp = clampf(std::fabs(v) / p.friction_band - 1.0f, 0.0f, 1.0f);
  return v > 0.0f ? p.coulomb_positive * ramp : -p.coulomb_negative * ramp;
}

ControllerOutput step_with_state(const ControllerParams& p, ControllerState* st, float r, float y, const Vec& x, int n,
                                 float d_hat) {
  ControllerOutput out;
  out.d_e = d_hat;
  out.u0 = dot(p.k, x, n) + p.feedforward * r;

  // S_k = S_{k-1} + X_k - (a_d X_{k-1} + b_d u0_{k-1}); S = 0 at the first step (Z(0) = X(0)).
  if (st->started) {
    const Vec nominal = predict(p, st->x, st->u0, n);
    for (int i = 0; i < n; ++i) {
      const size_t ii = static_cast<size_t>(i);
      st->s[ii] += x[ii] - nominal[ii];
    }
  } else {
    st->s = Vec{};
  }
  out.s2 = dot(p.s_weight, st->s, n);

  // DOB: q_u is fed the previous applied u, so Q_d u uses u up to k-1 (no algebraic loop).
  if (p.dob_enabled) {
    out.d_e = sos_step(p.q_over_pn, &st->q_over_pn, y) - sos_step(p.q_u, &st->q_u, st->u);
  }

  if (p.ismc_enabled) {
    float d = p.d_max;
    if (p.dmax_policy == DmaxPolicy::kDobRatio) {
      d = p.dob_ratio * std::fabs(out.d_e);
      if (d < p.d_floor) d = p.d_floor;
    }
    switch (p.switching) {
      case Switching::kSign: out.u_d = out.s2 > 0.0f ? -d : (out.s2 < 0.0f ? d : 0.0f); break;
      case Switching::kSaturation: out.u_d = -d * clampf(out.s2 / p.boundary_layer, -1.0f, 1.0f); break;
      case Switching::kImplicit: {
        const float g = dot(p.s_weight, p.b_d, n);
        out.u_d = g != 0.0f ? -clampf(out.s2 / g, -d, d) : 0.0f;
        break;
      }
    }
  }

  out.u_f = friction_feedforward(p, x, n);
  const float u = out.u0 + out.u_d - out.d_e + out.u_f;
  out.u = clampf(u, -p.u_max, p.u_max);
  out.saturated = out.u != u;

  st->x = x;
  st->u0 = out.u0;
  // What the linear model's input is: the friction the feed-forward cancels is not the estimator's or the DOB's.
  st->u = out.u - out.u_f;
  st->u_f = out.u_f;
  st->d_e = out.d_e;
  st->y = y;
  st->started = true;
  return out;
}

}  // namespace

void controller_prepare(const ControllerParams& p, ControllerState* st) {
  if (p.estimator == Estimator::kKalmanEso && p.glr_enabled) ensure_glr_tables(p, st);
}

void controller_reset(const ControllerParams& p, ControllerState* st, float y, float u_prev) {
  const int n = order_of(p);
  static_cast<ControllerRunState&>(*st) = ControllerRunState{};
  // At rest in the companion (paper) form only x1 is nonzero: y = c[0] x1.
  st->x[0] = p.c[0] != 0.0f ? y / p.c[0] : 0.0f;
  st->u = u_prev;
  st->u0 = u_prev;
  st->y = y;
  if (p.dob_enabled) {
    st->d_e = sos_preload(p.q_over_pn, &st->q_over_pn, y) - sos_preload(p.q_u, &st->q_u, u_prev);
  }
  if (p.estimator == Estimator::kKalmanEso) {
    // At rest x = a_d x + b_d (u + d): the input that holds x is ((I - a_d) x)_i / b_d[i], read on the row with
    // the largest |b_d[i]|; dhat is that input minus the applied u_prev.
    int row = 0;
    for (int i = 1; i < n; ++i) {
      if (std::fabs(p.b_d[static_cast<size_t>(i)]) > std::fabs(p.b_d[static_cast<size_t>(row)])) row = i;
    }
    const size_t rr = static_cast<size_t>(row);
    float rest = st->x[rr];
    for (int j = 0; j < n; ++j) rest -= p.a_d[rr][static_cast<size_t>(j)] * st->x[static_cast<size_t>(j)];
    st->d_e = p.b_d[rr] != 0.0f ? rest / p.b_d[rr] - u_prev : 0.0f;
    if (p.glr_enabled) ensure_glr_tables(p, st);
  }
  st->x_eso = st->x;
  glr_reset(p, st);
  st->started = false;
}

ControllerOutput controller_step(const ControllerParams& p, ControllerState* st, float r, float y) {
  const int n = order_of(p);
  float d_hat = 0.0f;
  bool jump = false;
  const Vec x = estimate(p, st, y, n, &d_hat, &jump);
  ControllerOutput out = step_with_state(p, st, r, y, x, n, d_hat);
  out.jump = jump;
  return out;
}

ControllerOutput controller_step_full_state(const ControllerParams& p, ControllerState* st, float r, float y,
                                            const float* x_measured) {
  const int n = order_of(p);
  Vec x{};
  for (int i = 0; i < n; ++i) x[static_cast<size_t>(i)] = x_measured[i];
  float d_hat = 0.0f;
  bool jump = false;
  if (p.estimator == Estimator::kKalmanEso) {
    // estimate() predicts from st->x: give it the ESO's own estimate, then put the measured state back for ISMC.
    const Vec measured_prev = st->x;
    st->x = st->x_eso;
    st->x_eso = estimate(p, st, y, n, &d_hat, &jump);
    st->x = measured_prev;
  }
  ControllerOutput out = step_with_state(p, st, r, y, x, n, d_hat);
  out.jump = jump;
  return out;
}

void controller_set_applied(ControllerState* st, float u_applied) { st->u = u_applied - st->u_f; }

}  // namespace sea::device
