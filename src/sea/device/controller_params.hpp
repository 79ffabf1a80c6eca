// The controller's parameter set: what sea-design computes, the blob carries and the device validates
// (ControllerParams, its field list, its enums and ParamError). The step that uses them and the sign
// conventions of every gain are controller.hpp; the blob's byte layout is controller_blob.hpp.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <tuple>

#include "sea/device/wire_fields.hpp"

namespace sea::device {

inline constexpr int kMaxOrder = 4;
// A filter of up to 4th order: two second-order sections.
inline constexpr int kMaxSections = 2;
// Version of the parameter blob layout; decode() refuses any other.
inline constexpr uint16_t kParamSchemaVersion = 4;
// The jump detector's largest window M (its tables live in ControllerState, sized by this).
inline constexpr int kMaxGlrWindow = 64;
// The lowest detector threshold validate() accepts (a chi-square(1) level: 3 sigma in one look). Below it the
// detector fires on noise every few samples.
inline constexpr float kMinGlrThreshold = 9.0f;

enum class Switching : uint8_t { kSign = 0, kSaturation = 1, kImplicit = 2 };
enum class DmaxPolicy : uint8_t { kFixed = 0, kDobRatio = 1 };
// How the state X is obtained. kFullState is for host simulation only (the paper's simulation measures the
// whole state): validate() refuses it, because a device measures y alone; use controller_step_full_state().
// kKalmanEso: the current estimator with the input disturbance d as an extra state (gains observer_l, eso_l_d);
// its estimate is the d_e that u = u0 + u_d - d_e subtracts (the DOB must be off).
enum class Estimator : uint8_t { kObserver = 0, kFilteredDerivative = 1, kFullState = 2, kKalmanEso = 3 };
// The largest value of each enum (decode() refuses a larger byte as kBadEnum; validate() as well).
constexpr uint8_t enum_max(Switching) { return 2; }
constexpr uint8_t enum_max(DmaxPolicy) { return 1; }
constexpr uint8_t enum_max(Estimator) { return 3; }

// One biquad, Direct Form II transposed: H(z) = (b0 + b1 z^-1 + b2 z^-2) / (1 + a1 z^-1 + a2 z^-2).
struct SecondOrderSection {
  float b0 = 1.0f, b1 = 0.0f, b2 = 0.0f, a1 = 0.0f, a2 = 0.0f;
  static constexpr auto kFields = std::tuple{field("b0", &SecondOrderSection::b0), field("b1", &SecondOrderSection::b1),
                                             field("b2", &SecondOrderSection::b2), field("a1", &SecondOrderSection::a1),
                                             field("a2", &SecondOrderSection::a2)};
};

struct SosFilter {
  uint8_t n_sections = 0;  // 0: the filter is off (output 0)
  std::array<SecondOrderSection, kMaxSections> sections{};
  // controller.json writes each section as one array [b0, b1, b2, a1, a2], hence the field's name.
  static constexpr auto kFields = std::tuple{field("n_sections", &SosFilter::n_sections, Range{0, kMaxSections}),
                                             field("sections_b0_b1_b2_a1_a2", &SosFilter::sections)};
};

struct ControllerParams {
  uint8_t order = 2;  // plant order n, 1..kMaxOrder
  uint32_t sample_rate_hz = 1000;
  // Nominal model discretized (ZOH) at the sample rate, paper's states: x+ = a_d x + b_d u, y = c x.
  // Entries beyond n are ignored (encode writes them, validate does not look at them).
  std::array<std::array<float, kMaxOrder>, kMaxOrder> a_d{};
  std::array<float, kMaxOrder> b_d{};
  std::array<float, kMaxOrder> c{};
  // u0 = k . x + feedforward * r.
  std::array<float, kMaxOrder> k{};
  float feedforward = 0.0f;
  // State estimate.
  Estimator estimator = Estimator::kObserver;
  // Current estimator: xbar = a_d xhat + b_d (u_prev + d_e_prev); xhat = xbar + observer_l (y - c xbar)
  // (d_e_prev = 0 without the DOB: then a constant input disturbance biases the estimate).
  std::array<float, kMaxOrder> observer_l{};
  // Filtered derivative (n = 2 only): x1 = y / c[0]; x2 = derivative of x1 through a first-order low-pass
  // with pole deriv_pole (0 <= pole < 1 in z; 0 = plain backward difference).
  float deriv_pole = 0.0f;
  // Extended-state estimator (kKalmanEso), augmented state (x, d):
  //   xbar = a_d xhat + b_d (u_prev + dhat), dbar = dhat; e = y - c xbar;
  //   xhat = xbar + observer_l e, dhat = dbar + eso_l_d e;   d_e = dhat.
  float eso_l_d = 0.0f;
  // Jump detector (GLR, kKalmanEso only) on the innovations e: for each onset j = 0..glr_window-1 samples ago,
  // l_j = (sum_i rho_i e_{k-j+i})^2 / (glr_innovation_var sum_i rho_i^2), rho_i the innovation i samples after
  // a unit step in d the estimator did not see. When max_j l_j > glr_threshold max(1, level / S), level the mean
  // e^2 of the innovations older than the window, (xhat, dhat) += nu_j mu_j (nu_j the step's ML size, mu_j the
  // estimate's error j samples after a unit step) and the corrected step is taken out of the window's data (see
  // src/sea/device/README.md). Onsets j < glr_min_onset are not tested, and a step whose size |nu_j| is below
  // glr_min_size is left to the linear estimator (and to ISMC, whose switching input covers an estimate's error
  // up to D: sea-design sets glr_min_size to the fixed D), except within glr_window samples of a correction of at
  // least that size, where a residual of any size is refined. The innovations are clipped at
  // sqrt(S) max(kGlrClipSigma, kGlrClipFraction sqrt(h)).
  bool glr_enabled = false;
  uint8_t glr_window = 0;           // M, 2..kMaxGlrWindow when enabled
  uint8_t glr_min_onset = 0;        // j_min: only onsets j_min..M-1 samples ago are tested (1..M-1 when enabled)
  float glr_threshold = 0.0f;       // chi-square(1) level h, >= kMinGlrThreshold
  float glr_innovation_var = 0.0f;  // steady-state innovation variance S = c P c' + R (y^2), > 0
  float glr_min_size = 0.0f;        // smallest |nu| corrected (input units), >= 0
  // ISMC.
  bool ismc_enabled = false;
  Switching switching = Switching::kSign;
  std::array<float, kMaxOrder> s_weight{};
  float boundary_layer = 0.0f;  // s2 units, kSaturation only (> 0 then)
  DmaxPolicy dmax_policy = DmaxPolicy::kFixed;
  float d_max = 0.0f;      // kFixed: D (input units)
  float dob_ratio = 0.0f;  // kDobRatio: D = max(dob_ratio |d_e|, d_floor)
  float d_floor = 0.0f;
  // DOB (d_e = q_over_pn(y) - q_u(u_prev)); off: d_e = 0.
  bool dob_enabled = false;
  SosFilter q_u{};        // z Q_d(z): proper; fed with the applied u of the previous sample
  SosFilter q_over_pn{};  // Q_d(z) / P_d(z): proper; fed with y
  // Limits: |u| <= u_max in the step; |y| <= y_max is the device's fault check.
  float u_max = 0.0f;
  float y_max = 0.0f;
  // Friction compensation (blob version 4): the model's Coulomb friction (plant::FrictionLaw's coulomb_positive /
  // coulomb_negative, in u units, >= 0; both 0: off) added to u as a feed-forward against the estimated velocity
  // v = |c[0]| x[1] (the friction law's v: y' sign(b0), y units per second; order >= 2):
  //   u_f = F_c(sign v) sign(v) clamp(|v| / friction_band - 1, 0, 1),
  // zero while |v| <= friction_band (sea-design: 3 sigma of the estimate's noise at rest, so noise alone does not
  // switch it), full from 2 friction_band on, a linear ramp between (no step anywhere, so a noisy v near the band
  // does not chatter u by F_c). The estimator, the DOB and S see the applied u minus u_f: the friction the
  // feed-forward cancels is not a disturbance to them, they take the rest.
  float coulomb_positive = 0.0f;  // u units, >= 0
  float coulomb_negative = 0.0f;  // u units, >= 0
  float friction_band = 0.0f;     // y units per second, > 0 when either level is

  // The field list, in blob order: the blob encoder/decoder, kParamBytes, validate()'s finiteness check and
  // controller.json's writer and reader all walk it (wire_fields.hpp). The names are controller.json's keys;
  // a Range is what its reader accepts for an integer.
  static constexpr auto kFields =
      std::tuple{field("order", &ControllerParams::order, Range{1, kMaxOrder}),
                 field("sample_rate_hz", &ControllerParams::sample_rate_hz, Range{1, 10000000}),
                 field("a_d", &ControllerParams::a_d),
                 field("b_d", &ControllerParams::b_d),
                 field("c", &ControllerParams::c),
                 field("k", &ControllerParams::k),
                 field("observer_l", &ControllerParams::observer_l),
                 field("s_weight", &ControllerParams::s_weight),
                 field("feedforward", &ControllerParams::feedforward),
                 field("estimator", &ControllerParams::estimator),
                 field("deriv_pole", &ControllerParams::deriv_pole),
                 field("eso_l_d", &ControllerParams::eso_l_d),
                 field("glr_enabled", &ControllerParams::glr_enabled),
                 field("glr_window", &ControllerParams::glr_window, Range{0, kMaxGlrWindow}),
                 field("glr_min_onset", &ControllerParams::glr_min_onset, Range{0, kMaxGlrWindow}),
                 field("glr_threshold", &ControllerParams::glr_threshold),
                 field("glr_innovation_var", &ControllerParams::glr_innovation_var),
                 field("glr_min_size", &ControllerParams::glr_min_size),
                 field("ismc_enabled", &ControllerParams::ismc_enabled),
                 field("switching", &ControllerParams::switching),
                 field("boundary_layer", &ControllerParams::boundary_layer),
                 field("dmax_policy", &ControllerParams::dmax_policy),
                 field("d_max", &ControllerParams::d_max),
                 field("dob_ratio", &ControllerParams::dob_ratio),
                 field("d_floor", &ControllerParams::d_floor),
                 field("dob_enabled", &ControllerParams::dob_enabled),
                 field("q_u", &ControllerParams::q_u),
                 field("q_over_pn", &ControllerParams::q_over_pn),
                 field("u_max", &ControllerParams::u_max),
                 field("y_max", &ControllerParams::y_max),
                 field("coulomb_positive", &ControllerParams::coulomb_positive),
                 field("coulomb_negative", &ControllerParams::coulomb_negative),
                 field("friction_band", &ControllerParams::friction_band)};
};

enum class ParamError : uint8_t {
  kOk = 0,
  kBadLength,          // decode: blob size is not kParamBytes
  kBadMagic,           // decode: not a controller blob
  kBadVersion,         // decode: schema version != kParamSchemaVersion
  kBadEnum,            // an enum field or bool out of range
  kNonFinite,          // a NaN or infinity
  kBadOrder,           // order outside 1..kMaxOrder
  kUnsupportedRate,    // sample rate outside [kMinSampleRateHz, kMaxSampleRateHz]
  kUnstableLoop,       // eigenvalues of a_d + b_d k not strictly inside the unit circle
  kUnstableObserver,   // (I - l c) a_d not strictly inside the unit circle
  kBadFilter,          // a DOB section unstable or n_sections > kMaxSections, or DOB on without filters
  kBadGain,            // negative or zero where a positive value is needed (d_max, ratio, boundary layer, a
                       // friction level < 0 or its band not > 0...)
  kBadLimits,          // u_max or y_max not positive
  kNotMeasurable,      // Estimator::kFullState (host simulation only), a derivative for n != 2, or friction
                       // compensation for n < 2 (no velocity state)
  kEstimatorConflict,  // the DOB on with the ESO (both would estimate d), or the jump detector without the ESO
  kBadDetector,        // jump detector: window outside 2..kMaxGlrWindow, min onset outside 1..window-1,
                       // threshold below kMinGlrThreshold, variance not > 0 or min size < 0
};

inline constexpr uint32_t kMinSampleRateHz = 50;
inline constexpr uint32_t kMaxSampleRateHz = 50000;

const char* to_string(ParamError e);

ParamError validate(const ControllerParams& p);

}  // namespace sea::device
