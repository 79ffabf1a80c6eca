// The discrete ISMC + DOB controller of the actuator: one call per sample period.
//
// Use: fill ControllerParams (sea-design does it and ships them as a blob: encode()/decode()), check
// them with validate(), call controller_reset() when the loop is enabled (it preloads every filter for the
// current y and the last applied u, so enabling causes no transient), then controller_step() once per sample
// with the reference r and the measured output y. The step is bounded in time and allocates nothing.
//
// Signal conventions (the paper's, stated once here and relied on everywhere):
//   - states are the paper's: x1 = y / c[0] for a plant without zeros, x2 = x1', ...; B = [0 ... 0 1]'.
//   - nominal input   u0  = K x + N r            (plus sign: the paper's u0 = K x, K = [29.95, 12.57]).
//   - sliding variable S = X - Z, Z(0) = X(0), kept incrementally:
//                     S_k = S_{k-1} + X_k - A_d X_{k-1} - B_d u0_{k-1}   (the discrete Z' = A X + B u0).
//   - s2 = s_weight . S (s_weight = e_n, i.e. the paper's s2, for B = [0 ... 1]').
//   - switching input u_d = -D sign(s2)                 (kSign, the paper's -D_max sign(s2)),
//                     u_d = -D sat(s2 / boundary_layer) (kSaturation),
//                     u_d = -clamp(s2 / (s_weight . B_d), -D, D)  (kImplicit: the projection that makes the
//                     next s2 zero whenever |needed u_d| <= D; no chattering in sliding).
//   - D = d_max (DmaxPolicy::kFixed) or max(dob_ratio * |d_e|, d_floor) (DmaxPolicy::kDobRatio).
//   - DOB estimate of the INPUT disturbance d (plant input is u + d):
//                     d_e_k = [Q_d/P_d](y)_k - [Q_d](u)_k, Q_d strictly proper, so it uses u up to k-1.
//     Q_d = q_u filter times one sample delay (q_u is fed the applied u of the previous sample).
//   - or (Estimator::kKalmanEso) d_e = dhat of the extended-state estimator (see eso_l_d), corrected at once
//     by the jump detector when it sees a step in d in the innovations (see glr_enabled).
//   - friction feed-forward u_f = F_c(sign v) sign(v) clamp(|v| / friction_band - 1, 0, 1), v = |c[0]| x2 the
//     estimated velocity (0 when both Coulomb levels are 0; see coulomb_positive).
//   - u = u0 + u_d - d_e + u_f, then clamped to |u| <= u_max; the APPLIED (clamped) u minus u_f feeds the DOB,
//     the observer and S at the next sample (u_f cancels the model's friction: the estimators take the rest).
//
// It does not: check |y| <= y_max (the device state machine does, y_max travels with the params for it), talk
// to hardware, or design anything (that is sea::design on the host).
#pragma once

#include "sea/device/controller_blob.hpp"
#include "sea/device/controller_params.hpp"
#include "sea/device/controller_state.hpp"

namespace sea::device {

// Enable: the plant is assumed at rest at output y with u_prev applied; filters, estimate and S start there
// (the ESO's dhat = the input that holds y at rest minus u_prev). Fills the jump detector's tables (O(M^2) for a
// window of M) unless they are already valid for p's model and gains (glr_key).
void controller_reset(const ControllerParams& p, ControllerState* st, float y, float u_prev);
// Fills the jump detector's tables for p ahead of controller_reset() (the device does it when a run is started,
// outside the sample tick, so the enabling tick stays short). Nothing to do without the detector or when they
// are valid for p already.
void controller_prepare(const ControllerParams& p, ControllerState* st);
ControllerOutput controller_step(const ControllerParams& p, ControllerState* st, float r, float y);
// Host simulation of the paper's case: the whole state x (n entries) is measured; everything else identical.
// With the Kalman ESO, the ESO (and its jump detector) still runs on y from its own state estimate, for the
// disturbance estimate d_e alone; ISMC and the state feedback use the measured x.
ControllerOutput controller_step_full_state(const ControllerParams& p, ControllerState* st, float r, float y,
                                            const float* x);
// If something downstream limited the command further (the device's own u_max), tell the controller what was
// really applied, so the DOB, the observer and S see the truth at the next sample (less the friction
// feed-forward, as after the step).
void controller_set_applied(ControllerState* st, float u_applied);

}  // namespace sea::device
