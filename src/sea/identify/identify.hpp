// identify(): the whole of sea-identify as a library call, the Options + Summary way: fill IdentifyOptions,
// hand it the logged signals (and optionally a validation log), get an IdentifyResult that holds every
// intermediate a report, a plot or model.json needs, plus report() (the block sea-identify prints) and
// brief_report() (one paragraph).
//
// Steps: preprocess (data checks, trim, offsets) -> fit_transfer_function (or, with `orders`, every
// structure in the range, ranked by BIC: order_selection.hpp) -> metrics and residual tests on the
// estimation data, metrics on the validation data when given (preprocessed with the same options, model
// replayed with its own levels and initial state, replay_fit()) -> the H1 frequency response estimate for the Bode
// comparison -> warnings. It does not read files (sea::io does; the app converts io::LogSignals into Signals), print,
// or plot.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "sea/identify/closed_loop.hpp"
#include "sea/identify/drift.hpp"
#include "sea/identify/error.hpp"
#include "sea/identify/fit.hpp"
#include "sea/identify/frf.hpp"
#include "sea/identify/friction_fit.hpp"
#include "sea/identify/metrics.hpp"
#include "sea/identify/order_selection.hpp"
#include "sea/identify/preprocess.hpp"
#include "sea/identify/residual_tests.hpp"

namespace sea::identify {

struct IdentifyOptions {
  PreprocessOptions preprocess;
  FitOptions fit;                    // poles, zeros, delay; ignored structure-wise when `orders` is set
  std::optional<OrderRange> orders;  // --orders 1:4
  ResidualTestOptions residuals;
  FrfOptions frf;
  // A parameter whose 1-sigma is above this share of its value is reported as poorly determined.
  double max_relative_std = 0.1;
  // A model whose estimation fit is below this (or that did not converge) is not a result:
  // identify() returns kNoAcceptableModel. nullopt: no fit threshold (convergence still required).
  std::optional<double> min_fit_percent;
  // Decide the initial state from the data when fit.estimate_initial_state is false (fit.hpp).
  bool auto_initial_state = true;
  // The output's noise model (drift.hpp): auto screens the white model's residuals for level steps and, when it
  // finds one (persistent or not), fits the drift model too and keeps it when its BIC is lower by drift.bic_margin
  // and its own residual confirms the drift (a persistent step, or a walk whose variogram keeps growing); the
  // detector of level steps and drift runs on the residuals in every case but white. With an order range, an
  // explicit friction model (--friction coulomb | stribeck) or a refined closed-loop fit, auto is white.
  // Default auto: the screen's persistence test keeps the real logs of data/real (slow, stationary residuals of a
  // slightly wrong structure, which once passed for steps and drift there) on the white model.
  NoiseModel noise_model = NoiseModel::kAuto;
  DriftOptions drift;
  // --friction: a friction model at the plant input fitted with G (2 poles, 0 zeros), by default when BIC with a
  // margin asks for it (friction_fit.hpp). coulomb / stribeck for another structure are refused by validate().
  FrictionChoice friction = FrictionChoice::kAuto;
  // --friction-symmetry: F_c+ != F_c- decided by BIC (auto), or forced one way; not with --friction none.
  FrictionSymmetry friction_symmetry = FrictionSymmetry::kAuto;
  // A log with a reference column (Signals::r): the plant by the two-stage method, or the loop r -> y
  // (closed_loop.hpp). The validation log of a plant is replayed from its measured u.
  ClosedLoopOptions closed_loop;

  std::optional<std::string> validate() const;
};

// The paper's form G(s) = 1 / (m s^2 + b s + k) for a 2-pole, no-zero model b0 / (s^2 + a1 s + a0):
// m = 1 / b0, b = a1 / b0, k = a0 / b0. The actuator's input gain (force per unit u) and output gain
// (y per metre) are folded into m, b, k: their units are u per (y s^-2), per (y s^-1) and per y.
struct PhysicalForm {
  double m = 0.0, b = 0.0, k = 0.0;
  double m_std = 0.0, b_std = 0.0, k_std = 0.0;  // first-order propagation of the covariance
};

struct IdentifyResult {
  std::string source;           // estimation file
  PreprocessResult estimation;  // with closed loop, data.u is the input fitted (u's part explained by r, or r)
  ClosedLoopSummary closed_loop;
  std::optional<PreprocessResult> validation;
  std::string validation_source;
  FitResult fit;
  FitMetrics metrics;  // on the estimation data
  std::optional<FitMetrics> validation_metrics;
  Eigen::VectorXd validation_y_sim;              // the model on the validation data (empty if none)
  ResidualTestResult residuals;                  // e = y - y_sim on the estimation data
  std::optional<FrequencyResponseEstimate> frf;  // nullopt when the record is too short
  std::optional<OrderSelectionResult> order_selection;
  std::optional<PhysicalForm> physical;  // 2 poles, 0 zeros only
  // Levels in the units of the log (preprocessing's start value plus the fitted remainder) when the
  // fit estimated them (--offset estimate), with their 1-sigma; else the offsets removed.
  double y_level = 0.0, y_level_std = 0.0;
  double u_level = 0.0, u_level_std = 0.0;
  bool y_level_estimated = false, u_level_estimated = false;
  // How the +-1 sigma were computed: "white" (sigma^2 (J^T J)^-1, residuals white) or the sandwich
  // form for coloured residuals (covariance.hpp), with its lag window.
  std::string covariance_method;
  std::string validation_note;          // what the validation replay estimated (own levels, x0)
  Eigen::VectorXd validation_nuisance;  // its values, named validation_nuisance_names
  std::vector<std::string> validation_nuisance_names;
  std::vector<std::string> warnings;  // preprocessing, fit and judgement warnings, one line each
  // The friction decision and, when kept, its model (then fit, metrics and residuals are the friction model's:
  // fit.theta holds its linear parameters, friction.fit the whole theta with the levels and their covariance).
  FrictionOutcome friction;

  // The noise model (drift.hpp). With drift chosen, `fit` is the fit on the increments (its y_sim the model on the
  // log's levels, with the level mean added) and metrics/residuals are of the increments; other_fit is the white
  // model's. With white chosen after a comparison, other_fit is the drift model's.
  NoiseModel noise_model = NoiseModel::kWhite;
  std::string noise_model_note;        // what was compared and chosen (empty: white, not compared)
  std::optional<FitResult> other_fit;  // the model of the noise model not chosen (when fitted)
  std::optional<DriftFinding> drift;   // level steps and drift found in the residuals (when looked for)
  double level_fit_percent = 0.0;      // drift: the fit % on the log with the found level added to the model
  bool dc_gain_sign_differs = false;   // the two noise models' DC (or velocity) gains differ in sign

  // The stdout block: G(s) with each coefficient +- sigma, poles, natural frequency and damping, DC gain,
  // physical form, fit %, metrics, residual verdict, warnings.
  std::string report() const;
  // One paragraph.
  std::string brief_report() const;
};

// The fit % the low-fit warning and --min-fit judge, and its name in their messages: the simulation fit, but for a
// fit refined under feedback the one-step-ahead prediction fit of its innovations predictor (what the method
// minimises; G simulated on the measured u alone misses the load, which may dominate y) and with the drift noise
// model the fit of the model plus the level found.
struct JudgedFit {
  double percent = 0.0;
  std::string label;
};
JudgedFit judged_fit(const IdentifyResult& r);

// Errors: those of preprocess() (kBadData, kTooFewSamples, kNotExcited; messages name the file and line),
// of fit_transfer_function() / select_order(), kInvalidOptions, and kNoAcceptableModel (the fit did
// not converge, or its fit % is below min_fit_percent; the message gives the reason on one line).
Result<IdentifyResult> identify(const Signals& estimation, const Signals* validation, const IdentifyOptions& options);

// The low-frequency gain of a model with `integrators` poles at the origin: lim s->0 s^K G(s) (K = 0: the DC gain).
double low_frequency_gain(const lti::TransferFunction& g, int integrators);

// "0.6945 s + 1.2" style text of a polynomial in descending powers of s.
std::string polynomial_text(const Eigen::VectorXd& p, const char* var = "s");

}  // namespace sea::identify
