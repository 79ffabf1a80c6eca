// sea-chirp --amplitude auto: a safe first contact with an actuator whose gain is unknown. Probes with short
// bursts from a small amplitude upward, doubling it each time, and stops before a burst could take |y| past a
// target share of the device's y_max (its INFO limit, where it faults), never beyond u_max - |offset|; the
// chirp is then recorded at the chosen amplitude.
//
// A burst at amplitude A is two device activities, the device idle pause_s after each:
//   1. a chirp over the sweep's band (f0..f1) at A for burst_s, after kSettleS at the offset: the rest level
//      y_rest and the noise std of y are read from that settle; the chirp shows a resonance in the band;
//   2. a step from 0 to offset + A held for burst_s: the static gain, which a short chirp misses (it passes the
//      low frequencies in a fraction of a second: on the paper's plant a 1 s chirp burst peaks ~6x below the
//      sweep), and the step's overshoot.
// The response r is the largest |y - y_rest| over both. A linear actuator's response scales with A, so the
// largest |y| at amplitude A' is predicted as |y_rest| + r A' / A. Rules, in order, after each burst:
//   target: the prediction for the next burst (2 A) exceeds target * y_max: choose the A' whose prediction is the
//           target (between A and 2 A; below A when this burst already reached it);
//   snr:    (snr_goal > 0) r / noise >= snr_goal: choose A snr_goal / (r / noise), the smallest that meets it;
//   u limit: A reached u_max - |offset|: choose it.
// What it does not do: see a resonance that a burst_s-long chirp passes too fast to build up (a lightly damped
// mode needs T >> (f1 - f0) / (zeta f_r^2)); the device's y limit still guards the recording itself. Friction
// makes small bursts respond less than in proportion, which errs on the safe side (a smaller amplitude).
#pragma once

#include <expected>
#include <string>
#include <vector>

#include "chirp_session.hpp"

namespace sea::chirp_app {

struct AutoOptions {
  double target_share = 0.5;  // of y_max
  double snr_goal = 0.0;      // 0: no SNR rule
  double start = 0.0;         // first amplitude; 0: u_max / 1000
  double burst_s = 2.0;
  double pause_s = 1.0;
  static constexpr double kSettleS = 0.2;  // rest before the chirp burst: y_rest and the noise
};

struct Burst {
  float amplitude = 0.0f;
  double y_rest = 0.0;
  double noise_std = 0.0;
  double response = 0.0;        // max |y - y_rest| over the chirp burst and the step
  bool step_unsettled = false;  // y still moved over the step's last tenth (the hold is short for this plant)
};

struct AutoChoice {
  float amplitude = 0.0f;
  std::vector<Burst> bursts;
  std::string rule;             // why it stopped: "target" / "snr" / "u limit"
  double predicted_peak = 0.0;  // |y| predicted for the chirp at `amplitude` (linear scaling of the last burst)
  // One line: "bursts 0.8 (|y - rest| 0.011), 1.6 (0.022), ...; chose 321: ...".
  std::string line(const device::InfoMsg& info, const AutoOptions& o) const;
};

// Errors: a burst that did not complete (its ending's exit code: a fault 5, a lost link 4, Ctrl-C 130), CHIRP_START
// refused; kExitBadInput for a device whose y at rest is already above the target.
std::expected<AutoChoice, apps::Failure> choose_amplitude(link::Session& session, const device::InfoMsg& info,
                                                          const io::ChirpConfig& cfg, const AutoOptions& options,
                                                          const ChirpHooks& hooks);

}  // namespace sea::chirp_app
