// Identification under feedback: a log recorded with the controller running (sea-run's `r`, `u`, `y`), where
// the load and the sensor noise reach u through the loop, so u is correlated with the output's disturbance and
// the output-error fit of u -> y is biased (issue 21: b0 -40 %, a1 -40 % on the virtual SEA). The reference r is
// independent of that noise, and the method uses it without knowing the controller (the ISMC is nonlinear):
//
//   two-stage / projection (Van den Hof and Schrama 1993; Forssell and Ljung 1999): stage 1 fits the part of u
//   that r explains, u_r = F(q) r, by linear least squares: a long non-causal FIR of r (its taps over a 100th of (at
//   least 1 s of) the record, an eighth of that ahead; on a periodic r it spans every response to r with r's harmonics,
//   the ISMC's nonlinear switching around a step included) and a constant, fitted where every tap sees the log. No slow
//   smooth filters: their decaying start spans the low frequencies where the load's noise in u lives and handed the
//   open-loop bias back (b0 -16 % on the log, +5 % without). Stage 2 is the usual output-error fit (fit.hpp) of
//   u_r -> y on those samples (the initial state there estimated). The noise part u
//   - u_r is orthogonal to r, so it moves to the output's disturbance, y = G u_r + G (u - u_r) + v, and the fit stays
//   consistent. Its residuals are coloured (G (u - u_r) is low-pass), so sigma comes from the sandwich covariance
//   (covariance.hpp) of those residuals. It is optimistic under feedback: it does not see the share of the loop's noise
//   that the FIR hands to u_r (tests/bench/closed_loop_identify_bench.cpp: 27-37 % of 60 s square-wave runs within 1
//   sigma, not 68 %). By default (ClosedLoopOptions::refine) the two-stage fit is then only the start of the direct
//   prediction-error method with the measured u (closed_loop_pem.hpp, refine_closed_loop()): 3.5 % RMSE instead of
//   8.5 % on those logs, its sigma valid under feedback; the two-stage fit stands when the refinement fails its checks.
//
// The closed loop r -> y itself is the other model a user may ask for (ClosedLoopModel::kReference): the fit of
// r -> y, with r as the input. Whether a log is closed loop: ClosedLoop::kAuto says yes when the log has a
// reference column that varies. What it does not do: know or fit the controller, use a reference that is
// constant (a loop run at r = 0 has no instrument: the open-loop fit is then biased and a warning says so).
#pragma once

#include <Eigen/Dense>
#include <cstdint>
#include <optional>
#include <string>

#include "sea/base/enum_table.hpp"
#include "sea/identify/error.hpp"
#include "sea/identify/fit.hpp"
#include "sea/identify/preprocess.hpp"

namespace sea::identify {

enum class ClosedLoop : uint8_t { kAuto, kYes, kNo };
inline constexpr base::EnumTable<ClosedLoop, 3> kClosedLoopNames{
    {{ClosedLoop::kAuto, "auto"}, {ClosedLoop::kYes, "yes"}, {ClosedLoop::kNo, "no"}}};

// What a closed-loop log is fitted for: the plant G (u -> y, with r as the instrument) or the loop r -> y.
enum class ClosedLoopModel : uint8_t { kPlant, kReference };
inline constexpr base::EnumTable<ClosedLoopModel, 2> kClosedLoopModelNames{
    {{ClosedLoopModel::kPlant, "plant"}, {ClosedLoopModel::kReference, "reference"}}};

struct ClosedLoopOptions {
  ClosedLoop mode = ClosedLoop::kAuto;
  ClosedLoopModel model = ClosedLoopModel::kPlant;
  std::string reference_name = "r";  // the column, for messages
  bool check_excitation = true;      // the single-frequency refusal on r (off for a validation log: it fits nothing)
  bool refine = true;  // kPlant: refine the two-stage fit by the direct prediction-error method (closed_loop_pem.hpp)
  // > 1: the refinement models the load as held over this many samples (a load updated at a lower rate, as the
  // virtual SEA's random load is: its exact model, whose sigma is then the Cramer-Rao bound); else AR(1).
  int load_hold_samples = 0;
};

// Stage 1: u's part explained by r.
struct ReferenceProjection {
  Eigen::VectorXd u_r;  // the fitted part of u (same length)
  int regressors = 0;   // the FIR's taps and the constant
  int fir_taps = 0;     // of which the long FIR's taps
  int fir_lead = 0;     // FIR taps ahead of the sample (non-causal)
  // The samples the fit used, [fit_from, fit_to): where every tap sees the log. Outside, u_r is not determined
  // (a periodic r leaves the taps beyond its period free), so stage 2 leaves those samples out too.
  Eigen::Index fit_from = 0, fit_to = 0;
  double sample_time_s = 0.0;
  double explained_percent = 0.0;  // 100 (1 - |u - u_r|^2 / |u - mean u|^2) over the fit's samples
};

// Errors: kTooFewSamples (fewer than 8 samples per regressor), kNumerical (the basis is singular).
Result<ReferenceProjection> project_on_reference(const Eigen::VectorXd& u, const Eigen::VectorXd& r,
                                                 double sample_time_s);

struct ClosedLoopSummary {
  bool used = false;
  ClosedLoopModel model = ClosedLoopModel::kPlant;
  std::string decision;                           // why closed loop is used or not, one line
  std::optional<ReferenceProjection> projection;  // kPlant only
  Eigen::VectorXd u_measured;                     // the measured u (offset removed) that u_r replaced
  Eigen::VectorXd y_measured;                     // kPlant: the whole y (offset removed) before the FIR's edges
  // kPlant: the direct prediction-error refinement of the two-stage fit (closed_loop_pem.hpp), when it ran.
  bool refined = false;    // it was kept: the fit is of the measured u -> y
  std::string refinement;  // what it did or why the two-stage fit stands, one line
  // refined: the innovations predictor's one-step-ahead prediction fit % (closed_loop_pem.hpp), which the low-fit
  // warning and --min-fit judge instead of the simulation fit (a large load keeps G's simulation on u low).
  double prediction_fit_percent = 0.0;
  Excitation reference_excitation;
  int edge_samples_dropped = 0;  // kPlant: samples at the log's ends where u_r is not known
  std::string method;            // prefix of the fit's method name: "two-stage(r)+" or "closed-loop-r->y+"

  // "closed loop: ..." line(s) for the report.
  std::string report() const;
};

// Decides whether the preprocessed log is closed loop (options.mode; a reference that varies for kAuto), checks
// that r excites (the single-frequency refusal of preprocess.hpp applied to r), and replaces est->data.u by u_r
// (kPlant) or by r with its start value removed (kReference, est->u_offset is then r's). A log without r or
// with a constant r is left as it is (summary.used false) unless options.mode is kYes. Errors: kBadData (kYes
// and no reference column, or a constant reference), kNotExcited (r is a single frequency), those of
// project_on_reference().
Result<ClosedLoopSummary> apply_closed_loop(PreprocessResult* est, const std::string& source,
                                            const ClosedLoopOptions& options);

// After stage 2: the direct prediction-error refinement of the plant fit `fit` (closed_loop_pem.hpp) with the
// measured u. When it lowers the criterion, *fit becomes the refined model and est->data.u the measured u on the
// same samples (so the plots, metrics and validation are of u -> y); otherwise both stand and summary->refinement
// says why. *innovations gets the refined model's innovations (for the residual tests; empty when not refined).
// Only for summary->used with kPlant and options.refine (else nothing happens).
void refine_closed_loop(const ClosedLoopOptions& options, ClosedLoopSummary* summary, PreprocessResult* est,
                        FitResult* fit, Eigen::VectorXd* innovations, Eigen::VectorXd* innovations_u);

}  // namespace sea::identify
