#include "sea/device/controller.hpp"

#include <cmath>

#include "sea/device/controller_sos.hpp"

namespace sea::device {
namespace {

using Vec = std::array<float, kMaxOrder>;

float dot(const Vec& a, const Vec& b, int n) {
  float acc = 0.0f;
  for (int i = 0; i < n; ++i) acc += a[static_cast<size_t>(i)] * b[static_cast<size_t>(i)];
  return acc;
}

// a_d x + b_d u
Vec predict(const ControllerParams& p, const Vec& x, float u, int n) {
  Vec out{};
  for (int i = 0; i < n; ++i) {
    float acc = p.b_d[static_cast<size_t>(i)] * u;
    for (int j = 0; j < n; ++j) {
      acc += p.a_d[static_cast<size_t>(i)][static_cast<size_t>(j)] * x[static_cast<size_t>(j)];
    }
    out[static_cast<size_t>(i)] = acc;
  }
  return out;
}

float clampf(float v, float lo, float hi) { return v < lo ? lo : (v > hi ? hi : v); }

int order_of(const ControllerParams& p) {
  return p.order < 1 ? 1 : (p.order > kMaxOrder ? kMaxOrder : static_cast<int>(p.order));
}

// The state estimate from y (observer or filtered derivative).
Vec estimate(const ControllerParams& p, ControllerState* st, float y, int n) {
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
  // Current estimator: predict with the input the plant really gets, the applied u plus (with the DOB) the
  // estimated input disturbance (without it, a constant d biases the estimate by a full step response), then
  // correct with this sample's y.
  const float u_plant = p.dob_enabled ? st->u + st->d_e : st->u;
  const Vec xbar = st->started ? predict(p, st->x, u_plant, n) : st->x;
  const float innovation = y - dot(p.c, xbar, n);
  for (int i = 0; i < n; ++i) {
    x[static_cast<size_t>(i)] = xbar[static_cast<size_t>(i)] + p.observer_l[static_cast<size_t>(i)] * innovation;
  }
  return x;
}

ControllerOutput step_with_state(const ControllerParams& p, ControllerState* st, float r, float y, const Vec& x,
                                 int n) {
  ControllerOutput out;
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

  const float u = out.u0 + out.u_d - out.d_e;
  out.u = clampf(u, -p.u_max, p.u_max);
  out.saturated = out.u != u;

  st->x = x;
  st->u0 = out.u0;
  st->u = out.u;
  st->d_e = out.d_e;
  st->y = y;
  st->started = true;
  return out;
}

}  // namespace

void controller_reset(const ControllerParams& p, ControllerState* st, float y, float u_prev) {
  const int n = order_of(p);
  *st = ControllerState{};
  // At rest in the companion (paper) form only x1 is nonzero: y = c[0] x1.
  st->x[0] = p.c[0] != 0.0f ? y / p.c[0] : 0.0f;
  (void)n;
  st->u = u_prev;
  st->u0 = u_prev;
  st->y = y;
  if (p.dob_enabled) {
    st->d_e = sos_preload(p.q_over_pn, &st->q_over_pn, y) - sos_preload(p.q_u, &st->q_u, u_prev);
  }
  st->started = false;
}

ControllerOutput controller_step(const ControllerParams& p, ControllerState* st, float r, float y) {
  const int n = order_of(p);
  const Vec x = estimate(p, st, y, n);
  return step_with_state(p, st, r, y, x, n);
}

ControllerOutput controller_step_full_state(const ControllerParams& p, ControllerState* st, float r, float y,
                                            const float* x_measured) {
  const int n = order_of(p);
  Vec x{};
  for (int i = 0; i < n; ++i) x[static_cast<size_t>(i)] = x_measured[i];
  return step_with_state(p, st, r, y, x, n);
}

void controller_set_applied(ControllerState* st, float u_applied) { st->u = u_applied; }

}  // namespace sea::device
