// What the controller keeps between samples (ControllerState: the run state controller_reset() starts
// afresh, plus the jump detector's tables) and what one step returns (ControllerOutput). Owned by the caller;
// fixed size, no heap.
#pragma once

#include <array>
#include <cstdint>

#include "sea/device/controller_params.hpp"
#include "sea/device/jump_detector.hpp"

namespace sea::device {

// Direct Form II transposed memory of one SosFilter.
struct SosState {
  std::array<std::array<float, 2>, kMaxSections> z{};
};

// What controller_reset() starts afresh at every enable.
struct ControllerRunState {
  std::array<float, kMaxOrder> x{};  // state estimate X_k (after the step)
  std::array<float, kMaxOrder> s{};  // sliding variable S_k
  float u0 = 0.0f;                   // nominal input of the last step
  float u = 0.0f;                    // applied input of the last step (after saturation) minus u_f
  float u_f = 0.0f;                  // friction feed-forward of the last step
  float d_e = 0.0f;                  // last disturbance estimate (DOB, or the ESO's dhat)
  float y = 0.0f;                    // last measured y (filtered derivative)
  float deriv = 0.0f;                // filtered derivative memory
  SosState q_u{};
  SosState q_over_pn{};
  // Jump detector: sums[j] = sum_{i<=j} rho_i e_{k-j+i} over the glr_count innovations since reset (clipped at
  // sqrt(S) max(kGlrClipSigma, kGlrClipFraction sqrt(h))).
  std::array<float, kMaxGlrWindow> glr_sums{};
  // The window's (clipped, step-corrected) innovations, newest at ring[head - 1], and the innovation level: an
  // average of e^2 over those that have left the window (the threshold is h max(S, level)).
  std::array<float, kMaxGlrWindow> glr_ring{};
  uint16_t glr_head = 0;
  float glr_level = 0.0f;
  float glr_clip = 0.0f;  // sqrt(S) max(kGlrClipSigma, kGlrClipFraction sqrt(h)), set by controller_reset()
  uint16_t glr_count = 0;
  uint16_t glr_since = 0;       // samples since the last correction of at least glr_min_size (up to the window)
  uint32_t glr_detections = 0;  // jumps corrected since reset
  float glr_last_size = 0.0f;   // the last correction's step size nu (input units)
  uint16_t glr_last_onset = 0;  // and its onset, samples before the detection
  bool started = false;         // false until the first step after reset (Z(0) = X(0))
  // controller_step_full_state() with the ESO: the ESO's own state estimate from y (x holds the measured state).
  std::array<float, kMaxOrder> x_eso{};
};

// The jump detector's tables (kKalmanEso with glr_enabled), functions of the parameters alone (glr_key), filled
// by controller_prepare() or else by controller_reset() from a_d, b_d, c and the gains: rho[i] innovation
// signature, inv_energy[j] = 1 / sum_{i<=j} rho_i^2 (0 where the sum is 0), mu[j] the error of (x, d) after the
// update j samples after a unit step, corr[b (b + 1) / 2 + j] (j <= b) = sum_{a <= j} rho_{j-a} rho_{b-a}, what
// sums[j] loses per unit of a corrected step of onset b.
struct ControllerState : ControllerRunState {
  std::array<float, kMaxGlrWindow> glr_rho{};
  std::array<float, kMaxGlrWindow> glr_inv_energy{};
  std::array<std::array<float, kMaxOrder + 1>, kMaxGlrWindow> glr_mu{};
  std::array<float, kGlrCorrEntries> glr_corr{};
  GlrTableKey glr_key{};          // the parameters the tables were computed for ...
  bool glr_tables_valid = false;  // ... once they have been
};

struct ControllerOutput {
  float u = 0.0f;    // command after saturation (what the actuator should get)
  float u0 = 0.0f;   // nominal (state feedback + feedforward)
  float u_d = 0.0f;  // switching part
  float u_f = 0.0f;  // friction compensation feed-forward (added: u = u0 + u_d - d_e + u_f)
  float d_e = 0.0f;  // DOB or ESO estimate of the input disturbance (subtracted: u = u0 + u_d - d_e)
  float s2 = 0.0f;   // s_weight . S
  bool saturated = false;
  bool jump = false;  // the jump detector corrected the estimate at this sample
};

}  // namespace sea::device
