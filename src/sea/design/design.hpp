// The whole controller design: from G(s) and DesignOptions to the device's ControllerParams.
//
// design_controller() runs the steps of the issue in order: nominal state feedback (nominal_design.hpp),
// discretization at the device rate (exact ZOH of the paper's realization, discrete feedforward for unit DC
// gain, eigenvalues of A_d + B_d K checked), the state estimate (observer or filtered derivative), the ISMC
// (switching law, D_max policy, boundary layer), the DOB (Butterworth Q of order >= the plant's relative degree,
// fixed or automatic cutoff with robust-stability and noise margins, discrete filters) and fills the selected
// ControllerParams, which device::validate() must accept. variant_params() derives the other controllers of the
// comparison table (state feedback alone, ISMC per law, DOB alone, ISMC+DOB per law) from the same design.
// It does not simulate (prediction.hpp) or read files (apps do).
#pragma once

#include <Eigen/Dense>
#include <complex>
#include <string>
#include <vector>

#include "sea/design/dob_filter.hpp"
#include "sea/design/error.hpp"
#include "sea/design/friction_comp.hpp"
#include "sea/design/kalman.hpp"
#include "sea/design/nominal_design.hpp"
#include "sea/design/robust_q.hpp"
#include "sea/device/controller.hpp"
#include "sea/lti/state_space.hpp"
#include "sea/plant/plant_config.hpp"

namespace sea::design {

// The longest input delay sea-design designs for, in samples of the device rate (250: 0.25 s at 1 kHz; the
// paper's loop, poles -4/-5 with the state measured, stays stable to about 0.1 s, and ISMC's fast switching
// tolerates much less). Also at most plant::kMaxInputDelayS, the simulated plant's bound.
inline constexpr int kMaxDesignDelaySamples = 250;

// The jump detector's window M (samples): at least 2, at most what the device's tables hold. The design
// config's reader and DesignOptions::validate() both take the range from here.
inline constexpr int kMinGlrWindow = 2;
inline constexpr int kMaxGlrWindow = device::kMaxGlrWindow;

struct DesignOptions {
  std::vector<std::complex<double>> poles;  // rad/s; empty: default_poles(n) (the paper's -4, -5)
  double sample_rate_hz = 1000.0;
  // The plant's input delay (model.json's input_delay_s): G(s) e^{-s tau}. The device does not compensate it (no
  // predictor, no delay states: the blob is unchanged); the design takes it into account where it can: the
  // discrete loop's check (delayed_loop_radius), the DOB's robust-stability term (Uncertainty::delay_s, so
  // |Delta Q| carries e^{-s tau} - 1), and every prediction plant has it (prediction_plants), hence the ESO's
  // robustness rule and the stored prediction.
  double input_delay_s = 0.0;
  // State estimate on the device (the prediction can also measure the full state, see Scenario).
  device::Estimator estimator = device::Estimator::kObserver;
  std::vector<std::complex<double>> observer_poles;  // rad/s; empty: poles * observer_pole_factor
  double observer_pole_factor = 10.0;
  double derivative_cutoff_hz = 50.0;
  // Kalman ESO (kalman.hpp): the disturbance-rate intensity q (u^2/s) and the ADC step (y units, 0: none;
  // its step^2 / 12 adds to noise_std^2). The ESO rows of the comparison table use it too.
  double eso_intensity = 10.0;
  double adc_step = 0.0;
  // Jump detector on the ESO's innovations: window M (2..64) and the false alarms per hour the threshold
  // allows at the identified noise (Bonferroni bound, kalman.hpp).
  bool glr = true;
  int glr_window = 64;
  int glr_min_onset = 15;  // youngest onset tested (samples, 1..window-1): younger ones fit a step too loosely
  double glr_false_alarms_per_hour = 0.1;
  // ... and at least 1 / precision^2: a correction is made once the step's size is known to this relative
  // standard deviation (at the threshold, std(nu) / nu = 1 / sqrt(h)); a lower level corrects earlier but by a
  // size that is off more, and the refinements that follow alternate.
  double glr_size_precision = 0.12;
  // The smallest step size the detector corrects (u); a smaller one is left to the linear estimator and to ISMC.
  // Negative: automatic, the D that ISMC's switching input guarantees (the fixed D, or the DOB-scaled policy's
  // floor; 0 without ISMC). A smooth load the slow estimator lags then stays with ISMC, which covers an error up
  // to D, instead of being followed by a staircase of corrections.
  double glr_min_size = -1.0;
  // ISMC.
  bool ismc = true;
  device::Switching switching = device::Switching::kSign;          // the paper's
  double boundary_layer = 0.0;                                     // s2 units; 0: automatic, 2 T D
  device::DmaxPolicy dmax_policy = device::DmaxPolicy::kDobRatio;  // the paper's ISMC+DOB: 0.15 |d_e|
  double d_max = 250.0;     // fixed D (the paper's 250 for a disturbance bound of 200)
  double dob_ratio = 0.15;  // the paper's eq. 15
  double d_floor = 0.0;     // lower bound on the DOB-scaled D
  // DOB.
  bool dob = true;
  bool q_auto = false;
  double q_cutoff_hz = 5.0;  // the paper's
  int q_order = 0;           // 0: the plant's relative degree (the paper: 2)
  // Allow a cutoff at or above a tenth of the sample rate (up to 0.45 of it): sea-design --accept-high-cutoff,
  // the design config's dob.force.
  bool accept_high_cutoff = false;
  // Robust stability for auto Q and the report.
  std::vector<ParameterSigma> sigmas;
  double k_sigma = 3.0;
  double computation_delay_s = 0.0;
  double extra_delay_s = 0.0;
  lti::TransferFunction extra_dynamics;  // empty: none
  double required_margin = 0.3;
  double noise_std = 0.0;  // y units (model.json's noise_std)
  double noise_budget = 10.0;
  double auto_q_min_hz = 0.2;
  // The model's friction (model.json's friction: plant::FrictionLaw in u units, v = y' sign(b0) in y units per
  // second; all zero = none): the prediction plants have it (prediction_plants), and with the compensation on the
  // device's feed-forward cancels its Coulomb levels, or the share of them choose_friction_share keeps
  // (friction_comp.hpp), in every controller of the table.
  plant::FrictionLaw friction;
  FrictionCompensation friction_compensation = FrictionCompensation::kAuto;  // auto: on when the model has friction
  // The share of the Coulomb levels the feed-forward applies, in (0, 1]: 1 (the whole F_c) unless sea-design's
  // choose_friction_share set it (which --tune then keeps while it tunes the rest, and chooses again after).
  double friction_share = 1.0;
  // Limits that travel with the parameters.
  double u_max = 1000.0;
  double y_max = 100.0;

  // Every option's own range and the rules between options (kInvalidOption; kDelayNotTolerated for an input
  // delay beyond kMaxDesignDelaySamples or plant::kMaxInputDelayS), each message naming the option:
  // design_controller() calls it first. It does not look at the model.
  Result<void> validate() const;
};

struct Design {
  DesignOptions options;
  NominalDesign nominal;
  lti::DiscreteStateSpace plant_d;      // ZOH of the realization
  Eigen::VectorXcd discrete_loop_eigs;  // eig(A_d + B_d K)
  // With the input delay (options.input_delay_s > 0): the spectral radius of the state-feedback loop
  // u_k = K x_k through the delayed ZOH plant, x+ = A_d x + B_late u_{k-D} + B_early u_{k-D-1} (tau = D T + phi,
  // B_late the ZOH over T - phi, B_early the rest), in the state [x, u_{k-1} .. u_{k-D-1}]. 0 without a delay.
  double delayed_loop_radius = 0.0;
  int delay_samples = 0;        // D = floor(tau / T)
  double delay_fraction = 0.0;  // phi / T
  double feedforward_d = 0.0;   // discrete N (unit DC gain at the samples)
  std::vector<std::complex<double>> observer_poles;
  Eigen::VectorXd observer_l;
  double derivative_pole = 0.0;
  KalmanEso eso;                   // the ESO's gains (designed whenever the noise is known; see eso_assumed_noise)
  bool eso_assumed_noise = false;  // no noise_std / adc_step: the ESO rows assume noise_std = 1e-4
  // Whether kalman_eso() solved its DARE: always when the ESO is selected (else the design fails); otherwise
  // eso_error says why not and comparison_variants(d) leaves the ESO rows out.
  bool eso_designed = false;
  std::string eso_error;
  double glr_threshold = 0.0;  // chi-square(1) level
  int q_order = 0;
  lti::TransferFunction q;  // continuous Q(s)
  QMargins q_margins;
  Uncertainty uncertainty;
  DiscreteDob dob;
  double boundary_layer = 0.0;
  // Friction compensation: on (DesignOptions::friction_compensation and the model's friction), the measurement
  // variance its band is sized from (noise_std^2 + adc_step^2 / 12, or the ESO rows' assumed 1e-8), and the
  // selected controller's velocity noise std and band (y units per second).
  bool friction_compensated = false;
  double friction_measurement_var = 0.0;
  double friction_velocity_std = 0.0;
  double friction_band = 0.0;
  // The share of the model's Coulomb levels the feed-forward applies (options.friction_share from design_controller;
  // choose_friction_share sets both by simulation, friction_trials its figures per share tried).
  double friction_share = 1.0;
  std::vector<FrictionShareTrial> friction_trials;
  device::ControllerParams params;  // the selected controller
  std::vector<std::string> warnings;
};

// Errors: kInvalidOption for an input delay that is not finite or negative ("model: input_delay_s: ..."),
// kDelayNotTolerated for one above kMaxDesignDelaySamples (or plant::kMaxInputDelayS) or whose delayed
// state-feedback loop is not stable (delayed_loop_radius >= 1); those of design_nominal, observer_gain, discretize_dob,
// auto_q_cutoff, and kalman_eso's when the ESO is the selected estimator (message "estimator.kind: kalman-eso does not
// design for this plant: ..."; when it is not, its failure only leaves the ESO rows out, see Design::eso_designed);
// kInvalidOption (rate, negative D_max / ratio / floor / boundary layer, cutoff >= rate / 10 without force);
// kUnstableDesign (discrete loop not stable, device::validate refuses the parameters: message names the ParamError).
Result<Design> design_controller(const lti::TransferFunction& g, const DesignOptions& options);

// One controller of the comparison table.
struct VariantSpec {
  std::string name;
  bool ismc = false;
  bool dob = false;
  device::Switching switching = device::Switching::kSign;
  device::DmaxPolicy dmax_policy = device::DmaxPolicy::kFixed;
  // The Kalman ESO instead of the design's estimator (dob must be false), with or without the jump detector.
  bool eso = false;
  bool glr = false;
};

// State feedback, ISMC (fixed D) sign / saturation / implicit, DOB alone, ISMC+DOB (ratio policy) per law,
// then the Kalman ESO alone, ESO + jump detector, and ESO + jump detector + ISMC implicit (D from |dhat|).
std::vector<VariantSpec> comparison_variants();
// The same without the ESO rows when the design has no ESO (Design::eso_designed false).
std::vector<VariantSpec> comparison_variants(const Design& d);

device::ControllerParams variant_params(const Design& d, const VariantSpec& v);

// The jump detector's smallest corrected step (DesignOptions::glr_min_size, or its automatic value for a
// controller with or without ISMC and that D policy).
double glr_min_size(const DesignOptions& o, bool ismc, device::DmaxPolicy policy);
const char* to_string(device::Switching s);
const char* to_string(device::DmaxPolicy p);
const char* to_string(device::Estimator e);
const char* to_string(plant::DisturbanceKind k);  // "none", "step", "sine", "random" (names.hpp)

}  // namespace sea::design
