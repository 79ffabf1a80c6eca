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

// Index of the correlation of onsets j and b in ControllerState::glr_corr (symmetric: stored for j <= b).
size_t glr_corr_index(int j, int b) {
  const int lo = j < b ? j : b;
  const int hi = j < b ? b : j;
  return static_cast<size_t>(hi * (hi + 1) / 2 + lo);
}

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
  if (p.glr_enabled && st->started) {
    // sums[j] (onset j samples ago) = sums[j-1] of the previous sample + rho_j e_k; rho_0 = 0.
    const int m = p.glr_window;
    const float level = st->glr_level > p.glr_innovation_var ? st->glr_level : p.glr_innovation_var;
    const float e = clampf(innovation, -st->glr_clip, st->glr_clip);
    for (int j = m - 1; j >= 1; --j) {
      const size_t jj = static_cast<size_t>(j);
      st->glr_sums[jj] = st->glr_sums[jj - 1] + st->glr_rho[jj] * e;
    }
    st->glr_sums[0] = st->glr_rho[0] * e;
    const size_t head = st->glr_head;
    if (st->glr_count >= m) {
      const float old = st->glr_ring[head];
      st->glr_level += kGlrLevelRate * (old * old - st->glr_level);
    }
    st->glr_ring[head] = e;
    st->glr_head = static_cast<uint16_t>(head + 1 < static_cast<size_t>(m) ? head + 1 : 0);
    if (st->glr_count < m) ++st->glr_count;
    float best = 0.0f;
    int best_j = -1;
    for (int j = p.glr_min_onset; j < st->glr_count; ++j) {
      const size_t jj = static_cast<size_t>(j);
      const float l = st->glr_sums[jj] * st->glr_sums[jj] * st->glr_inv_energy[jj];
      if (l > best) {
        best = l;
        best_j = j;
      }
    }
    const float nu = best_j >= 0
                         ? st->glr_sums[static_cast<size_t>(best_j)] * st->glr_inv_energy[static_cast<size_t>(best_j)]
                         : 0.0f;  // ML step size
    // Within a window of a correction of at least glr_min_size, its residual (a misjudged size) is refined
    // whatever its size; such a refinement does not open a new window.
    const bool primary = std::fabs(nu) >= p.glr_min_size;
    if (st->glr_since < m) ++st->glr_since;
    if (best_j >= 0 && best > p.glr_threshold * level && (primary || st->glr_since < m)) {
      if (primary) st->glr_since = 0;
      const size_t jj = static_cast<size_t>(best_j);
      for (int i = 0; i < n; ++i) x[static_cast<size_t>(i)] += nu * st->glr_mu[jj][static_cast<size_t>(i)];
      d += nu * st->glr_mu[jj][static_cast<size_t>(n)];
      // Take the corrected step out of the window's data: each past innovation e_t loses nu rho_{t - onset},
      // so sums[j] loses nu sum_i rho_i rho_{i + best_j - j} (the signature's correlation at that lag) and the
      // chosen hypothesis drops to 0. A residual of a misjudged size or onset is then seen with its true,
      // older onset (restarting the window instead makes a young hypothesis fit it, with a larger opposite
      // size, and the corrections alternate and grow). O(M) with the correlation table.
      for (int j = 0; j < st->glr_count; ++j) {
        st->glr_sums[static_cast<size_t>(j)] -= nu * st->glr_corr[glr_corr_index(j, best_j)];
      }
      // The same for the innovations themselves: age a carries nu rho_{best_j - a}.
      size_t at = st->glr_head;
      for (int a = 0; a <= best_j; ++a) {
        at = at > 0 ? at - 1 : static_cast<size_t>(m - 1);
        st->glr_ring[at] -= nu * st->glr_rho[static_cast<size_t>(best_j - a)];
      }
      ++st->glr_detections;
      st->glr_last_size = nu;
      st->glr_last_onset = static_cast<uint16_t>(best_j);
      *jump = true;
    }
  }
  *d_hat = d;
  return x;
}

// The jump detector's tables: g_0 = (0, 1) (the prior error of (x, d) at the onset of a unit step in d),
// rho_i = c . g_i (rho_0 = 0: y does not see d at once), m_i = g_i - (l, l_d) rho_i (after the update),
// g_{i+1} = A_a m_i with A_a = [[a_d, b_d], [0, 1]].
void glr_tables(const ControllerParams& p, ControllerState* st, int n) {
  std::array<float, kMaxOrder + 1> g{};
  g[static_cast<size_t>(n)] = 1.0f;
  float energy = 0.0f;
  const int m = p.glr_window > kMaxGlrWindow ? kMaxGlrWindow : p.glr_window;
  for (int i = 0; i < m; ++i) {
    const size_t ii = static_cast<size_t>(i);
    float rho = 0.0f;
    for (int j = 0; j < n; ++j) rho += p.c[static_cast<size_t>(j)] * g[static_cast<size_t>(j)];
    std::array<float, kMaxOrder + 1> mu{};
    for (int j = 0; j < n; ++j) {
      const size_t jj = static_cast<size_t>(j);
      mu[jj] = g[jj] - p.observer_l[jj] * rho;
    }
    mu[static_cast<size_t>(n)] = g[static_cast<size_t>(n)] - p.eso_l_d * rho;
    energy += rho * rho;
    st->glr_rho[ii] = rho;
    st->glr_inv_energy[ii] = energy > 0.0f ? 1.0f / energy : 0.0f;
    st->glr_mu[ii] = mu;
    Vec mx{};
    for (int j = 0; j < n; ++j) mx[static_cast<size_t>(j)] = mu[static_cast<size_t>(j)];
    const Vec next = predict(p, mx, mu[static_cast<size_t>(n)], n);
    for (int j = 0; j < n; ++j) g[static_cast<size_t>(j)] = next[static_cast<size_t>(j)];
    g[static_cast<size_t>(n)] = mu[static_cast<size_t>(n)];
  }
  // corr(j, j + lag) = sum_{i <= j} rho_i rho_{i + lag}: a running sum along each diagonal (the index of
  // (j + 1, b + 1) is that of (j, b) plus b + 2). About 2 M^2 / 2 flops, once per enable.
  for (int lag = 0; lag < m; ++lag) {
    float acc = 0.0f;
    int b = lag;
    size_t idx = glr_corr_index(0, lag);
    for (int j = 0; j + lag < m; ++j) {
      acc += st->glr_rho[static_cast<size_t>(j)] * st->glr_rho[static_cast<size_t>(b)];
      st->glr_corr[idx] = acc;
      idx += static_cast<size_t>(b) + 2;
      ++b;
    }
  }
}

GlrTableKey glr_key_of(const ControllerParams& p) {
  GlrTableKey k;
  k.a_d = p.a_d;
  k.b_d = p.b_d;
  k.c = p.c;
  k.observer_l = p.observer_l;
  k.eso_l_d = p.eso_l_d;
  k.order = static_cast<uint8_t>(order_of(p));
  k.window = p.glr_window;
  return k;
}

// The tables for p, computed unless they are valid for p already.
void ensure_glr_tables(const ControllerParams& p, ControllerState* st) {
  const GlrTableKey key = glr_key_of(p);
  if (st->glr_tables_valid && st->glr_key == key) return;
  glr_tables(p, st, order_of(p));
  st->glr_key = key;
  st->glr_tables_valid = true;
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
  st->glr_level = p.glr_innovation_var;
  const float root_h = std::sqrt(p.glr_threshold);
  st->glr_clip = std::sqrt(p.glr_innovation_var) *
                 (kGlrClipFraction * root_h > kGlrClipSigma ? kGlrClipFraction * root_h : kGlrClipSigma);
  st->glr_since = kMaxGlrWindow;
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

void controller_set_applied(ControllerState* st, float u_applied) { st->u = u_applied; }

}  // namespace sea::device
