#include "sea/identify/identify.hpp"

#include <algorithm>
#include <cmath>
#include <complex>
#include <cstdio>
#include <limits>
#include <numbers>
#include <vector>

#include "sea/base/format.hpp"
#include "sea/identify/covariance.hpp"
#include "sea/identify/sections.hpp"
#include "sea/lti/transfer_function.hpp"

namespace sea::identify {
namespace {

// Coherence below this over a pole's octave-wide neighbourhood means the data says little there: an
// H1 coherence of 0.5 is an output SNR of 1 in that band.
constexpr double kMinCoherence = 0.5;
// A fit below this share is reported: the model explains less than half of the output's spread.
constexpr double kMinFitPercent = 50.0;

// v with `digits` significant digits (%g) or `decimals` after the point (%f).
std::string sig(int digits, double v) { return strf("%.*g", digits, v); }
std::string fixed(int decimals, double v) { return strf("%.*f", decimals, v); }

std::string g(double v) { return sig(6, v); }

// A standard deviation as the report shows it. One that could not be computed (a singular covariance) is
// "n/a", not "nan": model.json records it as 0 with no covariance (sea-design's "no sigma given"), and the
// report's warning says so, so the two never disagree about what is known.
std::string sigma_text(int digits, double v) { return std::isfinite(v) ? sig(digits, v) : std::string("n/a"); }

std::string pole_text(std::complex<double> p) {
  if (std::abs(p.imag()) < 1e-9 * std::max(1.0, std::abs(p))) return g(p.real());
  return g(p.real()) + (p.imag() >= 0 ? " + " : " - ") + g(std::abs(p.imag())) + "j";
}

std::optional<PhysicalForm> physical_form(const FitResult& f) {
  if (f.structure.integrators > 0) return std::nullopt;  // theta holds no a0
  if (f.tf.order() != 2 || f.tf.num.size() != 1 || f.theta.size() < 3) return std::nullopt;
  const double b0 = f.theta(0), a1 = f.theta(1), a0 = f.theta(2);
  if (b0 == 0.0) return std::nullopt;
  PhysicalForm p;
  p.m = 1.0 / b0;
  p.b = a1 / b0;
  p.k = a0 / b0;
  if (f.covariance.rows() >= 3) {
    const Eigen::Matrix3d c = f.covariance.topLeftCorner(3, 3);
    Eigen::Matrix3d j;  // d(m, b, k) / d(b0, a1, a0)
    j << -1.0 / (b0 * b0), 0.0, 0.0, -a1 / (b0 * b0), 1.0 / b0, 0.0, -a0 / (b0 * b0), 0.0, 1.0 / b0;
    const Eigen::Matrix3d cp = j * c * j.transpose();
    p.m_std = std::sqrt(std::max(0.0, cp(0, 0)));
    p.b_std = std::sqrt(std::max(0.0, cp(1, 1)));
    p.k_std = std::sqrt(std::max(0.0, cp(2, 2)));
  }
  return p;
}

}  // namespace

JudgedFit judged_fit(const IdentifyResult& r) {
  if (r.closed_loop.refined) return {r.closed_loop.prediction_fit_percent, "one-step-ahead prediction fit"};
  return {r.noise_model == NoiseModel::kDrift ? r.level_fit_percent : r.metrics.fit_percent, "fit"};
}

namespace {

void judge(IdentifyResult* r, const IdentifyOptions& o) {
  auto& w = r->warnings;
  if (!r->fit.std.allFinite()) {
    w.push_back(
        "the parameters' uncertainty could not be computed (the covariance is not finite): the report shows "
        "n/a, model.json gives std 0 (unknown) and no covariance");
  }
  for (std::size_t i = 0; i < r->fit.names.size() && i < static_cast<std::size_t>(r->fit.std.size()); ++i) {
    const double v = r->fit.theta(static_cast<Eigen::Index>(i));
    const double s = r->fit.std(static_cast<Eigen::Index>(i));
    // Initial states and levels are nuisance parameters (a level near zero is no flaw).
    if (static_cast<int>(i) >= r->fit.structure.num_model() && r->fit.structure.poles > 0) continue;
    if (r->fit.names[i].rfind("x0", 0) == 0) continue;
    if (std::abs(s) > o.max_relative_std * std::abs(v)) {
      w.push_back("parameter " + r->fit.names[i] + " is poorly determined: " + g(v) + " +- " + g(s) + " (" +
                  fixed(0, 100.0 * s / std::max(std::abs(v), 1e-300)) + " %); more excitation or fewer parameters");
    }
  }
  const double fit_shown = r->noise_model == NoiseModel::kDrift ? r->level_fit_percent : r->metrics.fit_percent;
  const JudgedFit judged = judged_fit(*r);
  if (judged.percent < kMinFitPercent) {
    w.push_back(judged.label + " is only " + fixed(1, judged.percent) +
                " %: the structure may be wrong, or the output is mostly noise or nonlinear");
  }
  if (r->validation_metrics && r->validation_metrics->fit_percent < fit_shown - 10.0) {
    w.push_back("fit on the validation data (" + fixed(1, r->validation_metrics->fit_percent) +
                " %) is much worse than on the estimation data: overfitting or a changed plant");
  }
  if (!r->residuals.autocorrelation_pass) {
    w.push_back("residuals are not white: coloured noise, or dynamics the model misses");
  }
  if (!r->residuals.cross_correlation_pass) w.push_back(input_correlation_warning(r->friction));
  for (auto& fw : friction_warnings(r->friction, o.max_relative_std)) w.push_back(std::move(fw));
  {
    const Eigen::VectorXcd p = lti::poles(r->fit.tf);
    const double nyquist = std::numbers::pi / r->estimation.data.sample_time_s;
    for (Eigen::Index i = 0; i < p.size(); ++i) {
      if (p(i).imag() < -1e-12) continue;
      if (r->fit.structure.integrators > 0 && p(i) == 0.0) continue;  // the structure's own integrators
      if (!(p(i).real() < 0.0)) {
        w.push_back("UNSTABLE MODEL: pole " + pole_text(p(i)) + " rad/s has a non-negative real part");
      } else if (std::abs(p(i)) > nyquist) {
        w.push_back("POLE BEYOND NYQUIST: pole " + pole_text(p(i)) + " rad/s (" +
                    sig(3, std::abs(p(i)) / (2.0 * std::numbers::pi)) + " Hz) is faster than the " +
                    sig(3, nyquist / (2.0 * std::numbers::pi)) +
                    " Hz Nyquist frequency: the data cannot show it; it stands for something the "
                    "structure lacks (a zero, feedthrough or delay); do not trust it");
      }
    }
  }
  if (r->frf) {
    const auto& f = *r->frf;
    const Eigen::VectorXcd p = lti::poles(r->fit.tf);
    const Dataset& d = r->estimation.data;
    const double record_hz = 1.0 / (static_cast<double>(d.size()) * d.sample_time_s);
    for (Eigen::Index i = 0; i < p.size(); ++i) {
      if (p(i).imag() < -1e-12) continue;  // one line per conjugate pair
      if (p(i) == 0.0) continue;           // an integrator: no band to excite
      const double fc = std::abs(p(i)) / (2.0 * std::numbers::pi);
      double sum = 0.0;
      int count = 0;
      for (Eigen::Index k = 0; k < f.f_hz.size(); ++k) {
        if (f.f_hz(k) >= fc / 2.0 && f.f_hz(k) <= fc * 2.0) {
          sum += f.coherence(k);
          ++count;
        }
      }
      if (count == 0) {
        // The record resolves 1 / (N T); the H1 estimate's grid starts at its segment's
        // resolution, coarser than that. Name the one that applies.
        if (fc < record_hz) {
          w.push_back("poorly excited band: pole " + pole_text(p(i)) + " rad/s (" + sig(3, fc) +
                      " Hz) is slower than the record can resolve (1 / record length = " + sig(3, record_hz) + " Hz)");
        } else {
          w.push_back("pole " + pole_text(p(i)) + " rad/s (" + sig(3, fc) +
                      " Hz) lies outside the band of the H1 coherence estimate (" + sig(3, f.f_hz(0)) + "-" +
                      sig(3, f.f_hz(f.f_hz.size() - 1)) +
                      " Hz, Welch segments); its excitation is not checked (record resolution " + sig(3, record_hz) +
                      " Hz)");
        }
      } else if (sum / count < kMinCoherence) {
        w.push_back("poorly excited band: coherence " + fixed(2, sum / count) + " around " + sig(3, fc) + " Hz (pole " +
                    pole_text(p(i)) + " rad/s); that pole is uncertain");
      }
    }
  }
}

// The cost-vs-delay table of the delay search, with the fit % each cost means. Up to 21 delays
// every row; beyond that the refitted rows, the five cheapest and every tenth (the whole curve is
// in --plot-dir's delay.dat).
std::string delay_table(const FitResult& fit, const Dataset& d) {
  const double spread = (d.y.array() - d.y.mean()).matrix().norm();
  std::string s =
      "\ndelay search (output-error cost of the refitted model per delay; '~' = the chosen "
      "model moved to that delay, not refitted: an upper bound):\n";
  std::vector<double> costs;
  costs.reserve(fit.delay_costs.size());
  for (const auto& row : fit.delay_costs) costs.push_back(row.cost);
  std::sort(costs.begin(), costs.end());
  const double fifth = costs.empty() ? 0.0 : costs[std::min<std::size_t>(4, costs.size() - 1)];
  const bool all = fit.delay_costs.size() <= 21;
  char line[120];
  std::snprintf(line, sizeof line, "  %-6s %14s %9s\n", "delay", "cost", "fit %");
  s += line;
  // The cheapest delay when another was kept (by the test against none, or a gain below the price of a
  // parameter, fit.hpp): marked so the table reads as the note under it.
  int cheapest = -1;
  double cheapest_cost = std::numeric_limits<double>::infinity();
  for (const auto& row : fit.delay_costs) {
    if (row.cost < cheapest_cost) cheapest = row.delay_samples, cheapest_cost = row.cost;
  }
  int skipped = 0;
  for (const auto& row : fit.delay_costs) {
    if (!all && !row.refitted && row.cost > fifth && row.delay_samples % 10 != 0) {
      ++skipped;
      continue;
    }
    const double fp =
        spread > 0.0 && std::isfinite(row.cost) ? 100.0 * (1.0 - std::sqrt(2.0 * row.cost) / spread) : 0.0;
    const char* mark = row.delay_samples == fit.delay_samples ? "  <- chosen"
                       : row.delay_samples == cheapest        ? "  <- lowest cost, not significantly better"
                                                              : "";
    std::snprintf(line, sizeof line, "  %-6d %13.6g%s %9.2f%s\n", row.delay_samples, row.cost, row.refitted ? " " : "~",
                  fp, mark);
    s += line;
  }
  if (skipped > 0) s += "  (" + std::to_string(skipped) + " more rows in --plot-dir's delay.dat)\n";
  if (!fit.delay_note.empty()) s += "  " + fit.delay_note + "\n";
  return s;
}

}  // namespace

std::optional<std::string> IdentifyOptions::validate() const {
  if (auto e = preprocess.validate()) return e;
  if (auto e = fit.validate()) return e;
  if (orders && fit.integrators > 0) return "integrators: not supported with an order range (give --poles)";
  if (orders && noise_model == NoiseModel::kDrift) {  // auto with an order range: white (only white is ranked)
    return "noise model: only white with an order range (give --poles for --noise-model drift)";
  }
  if (orders && (orders->min_poles < 1 || orders->max_poles > kMaxPoles || orders->min_poles > orders->max_poles)) {
    return "orders: expected a range within 1:" + std::to_string(kMaxPoles);
  }
  if (residuals.max_lag < 1) return "residual lags: must be >= 1";
  if (min_fit_percent && !(*min_fit_percent <= 100.0)) {
    return "min fit: must be a percentage <= 100";
  }
  if (friction == FrictionChoice::kNone && friction_symmetry != FrictionSymmetry::kAuto) {
    return std::string("--friction-symmetry ") + name_or(kFrictionSymmetryNames, friction_symmetry, "?") +
           ": there is no friction to shape with --friction none";
  }
  if (friction == FrictionChoice::kCoulomb || friction == FrictionChoice::kStribeck) {
    const std::string f = std::string("--friction ") + name_or(kFrictionChoiceNames, friction, "?");
    if (orders) return f + ": the friction model is fitted for 2 poles and 0 zeros only, not with --orders";
    // With a spring or, with --integrators 1, without one (b0 / (s (s + a1))); --integrators 2 needs 3 poles.
    if (fit.poles != 2 || fit.zeros != 0) {
      return f +
             ": the friction model is fitted for 2 poles and 0 zeros only (with or without --integrators 1), got "
             "--poles " +
             std::to_string(fit.poles) + " --zeros " + std::to_string(fit.zeros) + " (use --friction none or auto)";
    }
    if (noise_model == NoiseModel::kDrift) return f + ": not fitted with --noise-model drift (use white or auto)";
    if (closed_loop.mode == ClosedLoop::kYes) return f + ": not fitted on a closed-loop log (use --closed-loop no)";
  }
  return std::nullopt;
}

double low_frequency_gain(const lti::TransferFunction& g, int integrators) {
  const Eigen::Index nd = g.den.size() - integrators;
  if (nd < 1 || g.num.size() < 1) return 0.0;
  return g.num(g.num.size() - 1) / g.den(nd - 1);
}

std::string polynomial_text(const Eigen::VectorXd& p, const char* var) {
  std::string s;
  const Eigen::Index n = p.size();
  for (Eigen::Index i = 0; i < n; ++i) {
    const double c = p(i);
    const Eigen::Index power = n - 1 - i;
    if (c == 0.0 && n > 1) continue;
    const double a = std::abs(c);
    if (s.empty()) {
      if (c < 0) s += "-";
    } else {
      s += c < 0 ? " - " : " + ";
    }
    const bool unit = a == 1.0 && power > 0;
    if (!unit) s += g(a);
    if (power > 0) {
      s += (unit ? "" : " ") + std::string(var);
      if (power > 1) s += "^" + std::to_string(power);
    }
  }
  return s.empty() ? "0" : s;
}

Result<IdentifyResult> identify(const Signals& estimation, const Signals* validation, const IdentifyOptions& options) {
  if (auto bad = options.validate()) return fail(ErrorCode::kInvalidOptions, *bad);
  IdentifyResult r;
  r.source = estimation.source;
  auto est = preprocess(estimation, options.preprocess);
  if (!est) return std::unexpected(est.error());
  r.estimation = std::move(*est);
  for (const auto& w : r.estimation.warnings) r.warnings.push_back(w);
  auto loop = apply_closed_loop(&r.estimation, estimation.source, options.closed_loop);
  if (!loop) return std::unexpected(loop.error());
  r.closed_loop = std::move(*loop);
  if (validation) {
    auto val = preprocess(*validation, options.preprocess);
    if (!val) return std::unexpected(val.error());
    r.validation = std::move(*val);
    r.validation_source = validation->source;
    if (r.closed_loop.used && r.closed_loop.model == ClosedLoopModel::kReference) {  // r -> y on both logs
      ClosedLoopOptions v = options.closed_loop;
      v.mode = ClosedLoop::kYes;
      v.check_excitation = false;
      if (auto vl = apply_closed_loop(&*r.validation, validation->source, v); !vl) return std::unexpected(vl.error());
    }
  }
  const Dataset& data = r.estimation.data;
  const Dataset* val_data = r.validation ? &r.validation->data : nullptr;
  FitOptions fo = options.fit;
  if (options.preprocess.offset == OffsetRemoval::kEstimate) {
    fo.estimate_output_level = true;
    fo.estimate_input_level = r.estimation.rest_samples <= 1;
  }
  fo.auto_initial_state = options.auto_initial_state && !fo.estimate_initial_state;
  if (options.orders) {
    auto sel = select_order(data, val_data, fo, *options.orders);
    if (!sel) return std::unexpected(sel.error());
    r.fit = sel->best().fit;
    r.order_selection = std::move(*sel);
  } else {
    auto fit = fit_transfer_function(data, fo);
    if (!fit) return std::unexpected(fit.error());
    r.fit = std::move(*fit);
  }
  // Under feedback: the direct prediction-error refinement of the two-stage plant fit (closed_loop_pem.hpp).
  Eigen::VectorXd innovations, innovations_u;
  if (!options.orders)
    refine_closed_loop(options.closed_loop, &r.closed_loop, &r.estimation, &r.fit, &innovations, &innovations_u);
  for (const auto& w : r.fit.warnings) r.warnings.push_back(w);
  // The noise model (drift.hpp): the drift model fitted beside the white one (auto: when the white model's residuals
  // show a level step) and kept when it lowers BIC by its margin and its own residual confirms the drift.
  Eigen::VectorXd drift_y_sim, drift_level_y_sim;
  Dataset increments_data;
  // auto first screens the white model's residuals: without a level step in them the drift model cannot win
  // (on white-noise logs it loses by ~N ln 2 in -2 ln L) and is not fitted (an 8-pole fit on increments costs 10 s).
  // The slow excursions a misfit leaves in the residual of a real log (data/real/dc_motor_prbs: a 0.6 s dip of the
  // speed, the start-up transient) are steps to a W-sample scan, and the increments model, which follows any slow
  // residual as a level, then wins BIC there by 680 and validates at -58 % against the white model's 80 %: so the
  // drift model is kept only when its own residual shows a step that persists or a walk (detect_drift's tests).
  bool screened_without_steps = false;
  if (options.noise_model == NoiseModel::kAuto && !options.orders) {
    DriftFinding screen = detect_drift(data.y - r.fit.y_sim, data.sample_time_s, options.drift);
    // The scan's steps, persistent or not, call for the comparison (a white fit that the drift biased badly leaves a
    // misfit so large that its steps do not persist in its residual; the drift model's own residual then shows
    // them); compare_noise_models() keeps the drift model only when its residual confirms a persistent step or walk.
    if (screen.steps.empty() && screen.transient_steps == 0) {  // a walk alone: coloured residuals of a real log
      r.noise_model_note = "white: no level steps in the white model's residuals (the drift model not fitted)";
      r.drift = std::move(screen);
      screened_without_steps = true;
    } else if (options.friction == FrictionChoice::kCoulomb || options.friction == FrictionChoice::kStribeck) {
      // An explicit friction model is fitted on the levels, which the drift model does not have: auto yields to it
      // (with the old white default `--friction coulomb` always fitted; --noise-model drift is refused with it).
      r.noise_model_note = std::string("white: --friction ") + name_or(kFrictionChoiceNames, options.friction, "?") +
                           " asks for a friction model, which is not fitted with the drift noise model (the drift "
                           "model not fitted)";
      r.drift = std::move(screen);
      screened_without_steps = true;
    } else if (r.closed_loop.refined) {
      // Under feedback the refined fit is a prediction-error fit with its own noise model (closed_loop_pem.hpp), and
      // its innovations judge it; the drift model, an output-error fit of the increments, would replace it with a
      // fit that those innovations do not describe. auto keeps it and reports what the scan found.
      r.noise_model_note =
          "white: a closed-loop fit refined with its own noise model is not compared with the drift model "
          "(--noise-model drift fits it)";
      r.drift = std::move(screen);
      screened_without_steps = true;
    }
  }
  if (options.noise_model != NoiseModel::kWhite && !options.orders && !screened_without_steps) {
    auto cmp = compare_noise_models(data, r.fit, fo, options.noise_model, options.drift);
    if (!cmp && options.noise_model == NoiseModel::kDrift) return std::unexpected(cmp.error());
    if (cmp) {
      const double g_white = low_frequency_gain(r.fit.tf, r.fit.structure.integrators);
      const double g_drift = low_frequency_gain(cmp->drift_fit.tf, cmp->drift_fit.structure.integrators);
      r.dc_gain_sign_differs = g_white * g_drift < 0.0;
      // auto: "by BIC" unless BIC alone would have taken the drift model that its residual does not confirm.
      const bool unconfirmed = options.noise_model == NoiseModel::kAuto && !cmp->confirmed &&
                               cmp->bic_drift < cmp->bic_white - options.drift.bic_margin;
      r.noise_model_note =
          std::string(noise_model_name(cmp->chosen)) +
          (options.noise_model != NoiseModel::kAuto ? " (--noise-model drift)"
           : unconfirmed ? " (drift not confirmed: its own residual shows no persistent level step or drift)"
                         : " by BIC") +
          ": BIC white " + fixed(1, cmp->bic_white) + ", drift " + fixed(1, cmp->bic_drift) + " (" +
          (options.noise_model == NoiseModel::kAuto
               ? "drift kept when lower by more than " + g(options.drift.bic_margin) + " and confirmed; "
               : std::string()) +
          "increments filtered by 1/(1 - " + fixed(3, cmp->c) + " q^-1)); " +
          (cmp->chosen == NoiseModel::kDrift ? "white" : "drift") + " model's " +
          (r.fit.structure.integrators > 0 ? "velocity" : "DC") + " gain " +
          g(cmp->chosen == NoiseModel::kDrift ? g_white : g_drift);
      r.drift = cmp->finding;
      r.noise_model = cmp->chosen;
      if (cmp->chosen == NoiseModel::kDrift) {
        r.other_fit = std::move(r.fit);
        r.fit = std::move(cmp->drift_fit);
        for (const auto& w : r.fit.warnings) r.warnings.push_back("drift model: " + w);
        drift_y_sim = std::move(cmp->drift_y_sim);
        drift_level_y_sim = std::move(cmp->drift_level_y_sim);
        increments_data = std::move(cmp->increments);
      } else {
        r.other_fit = std::move(cmp->drift_fit);
      }
      if (r.dc_gain_sign_differs) {
        r.warnings.insert(r.warnings.begin(),
                          "DC GAIN SIGN DEPENDS ON THE NOISE MODEL: white " + g(g_white) + ", drift " + g(g_drift) +
                              "; the drift of the sensor decides the sign: do not use this model without checking");
      }
    }
  }
  const bool drift_chosen = r.noise_model == NoiseModel::kDrift;
  const Dataset& fdata = drift_chosen ? increments_data : data;  // what the fit's residuals are of
  // Friction (friction_fit.hpp): decided, and when kept its fit replaces the linear one. Not with the drift noise
  // model (the friction fit is an output-error fit of the levels).
  // Nor in closed loop: the two-stage input is u's part explained by r, not the force that moved the screw.
  const FrictionFitOptions friction_options{
      .choice = options.friction, .symmetry = options.friction_symmetry, .residuals = options.residuals};
  const bool friction_possible = !drift_chosen && !r.closed_loop.used;
  if (!friction_possible && options.friction != FrictionChoice::kAuto && options.friction != FrictionChoice::kNone) {
    return fail(ErrorCode::kInvalidOptions,
                std::string("--friction ") + base::name_of(kFrictionChoiceNames, options.friction) + ": not fitted " +
                    (drift_chosen ? "with the drift noise model" : "on a closed-loop log") +
                    " (use --closed-loop no or --noise-model white)");
  }
  if (!friction_possible) {
    r.friction.asked = options.friction;
    r.friction.decision = std::string("not fitted: ") +
                          (drift_chosen ? "the drift noise model was chosen (the friction fit is of the levels)"
                                        : "a closed-loop log (the two-stage input is not the force on the screw)");
  } else {
    auto friction = decide_friction(data, r.fit, friction_options);
    if (!friction) return std::unexpected(friction.error());
    r.friction = std::move(*friction);
    if (r.friction.fit) adopt_friction_fit(*r.friction.fit, &r.fit);
  }
  r.fit.method = r.closed_loop.method + r.fit.method;  // "two-stage(u on r)+srivc+oe(ceres)" under feedback
  const int p = static_cast<int>(r.friction.fit ? r.friction.fit->theta.size() : r.fit.theta.size());
  r.metrics = compute_metrics(fdata.y, r.fit.y_sim, p);
  // A model refined under feedback is judged by its innovations (the output error whitened by its noise model).
  // Under feedback u responds to past innovations, so their independence is tested on past u only (one-sided),
  // from lag 1 when G is strictly proper (its predictor cannot use u(t); a loop acting in the sample correlates it).
  ResidualTestOptions feedback_residuals = options.residuals;
  feedback_residuals.one_sided = true;
  feedback_residuals.first_lag = r.fit.structure.zeros < r.fit.structure.poles ? 1 : 0;
  r.residuals = r.closed_loop.refined ? test_residuals(innovations, innovations_u, feedback_residuals)
                                      : test_residuals(fdata.y - r.fit.y_sim, fdata.u, options.residuals);
  if (friction_possible && !r.residuals.cross_correlation_pass && options.friction == FrictionChoice::kNone) {
    // Would friction explain it? Fitted to say so, not kept (--friction none).
    if (auto probe = decide_friction(data, r.fit, friction_options, true)) {
      r.friction.bic_gain = probe->bic_gain;
      r.friction.decision = probe->decision;
    }
  }
  r.covariance_method = "white-noise formula sigma^2 (J^T J)^-1 (the residuals are white)";
  if (r.friction.fit) r.covariance_method = r.friction.fit->covariance_method;
  if (r.closed_loop.refined) {
    r.covariance_method =
        "prediction-error form under feedback: the joint information of G and its AR noise model, G's block of its "
        "inverse";
  }
  if (!r.residuals.autocorrelation_pass && r.fit.structure.poles > 0 && !r.friction.fit && !r.closed_loop.refined) {
    // Coloured residuals: sigma^2 (J^T J)^-1 is optimistic; use the sandwich form.
    const OeSimulator sim(r.fit.structure, fdata.u, fdata.sample_time_s);
    Eigen::VectorXd ys(fdata.size());
    Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> jr(fdata.size(), p);
    if (sim.simulate(r.fit.theta.data(), ys.data(), jr.data())) {
      const Eigen::VectorXd e = fdata.y - ys;
      const int lags = sandwich_lags(e, r.residuals.bound, options.residuals.max_lag);
      // In the search coordinates (sections.hpp), mapped back by the delta method.
      const Eigen::MatrixXd t = search_jacobian(r.fit.structure, r.fit.theta);
      auto sw = sandwich_covariance(Eigen::MatrixXd(jr) * t, e, lags);
      if (sw) sw = map_covariance(std::move(*sw), t);
      if (!sw) {  // a singular map from sections (a repeated pole): the coefficients' own form
        if (auto direct = sandwich_covariance(Eigen::MatrixXd(jr), e, lags)) sw = std::move(direct);
      }
      if (sw) {
        r.fit.covariance = sw->covariance;
        r.fit.std = sw->std;
        r.covariance_method = "sandwich form for coloured residuals (Bartlett window, " + std::to_string(lags) +
                              " lags); the white-noise formula would understate them";
      } else {
        r.covariance_method = "white-noise formula; the residuals are NOT white, so the sigmas are optimistic (" +
                              sw.error().message + ")";
      }
    }
  }
  if (drift_chosen) {  // from here on the model on the log's levels (plots, validation, model.json)
    r.fit.y_sim = drift_y_sim;
    r.fit.fit_percent = fit_percent(data.y, drift_y_sim);
    r.level_fit_percent = fit_percent(data.y, drift_level_y_sim);
  }
  r.y_level = r.estimation.y_offset;
  r.u_level = r.estimation.u_offset;
  if (const int i = r.fit.structure.output_level_index(); i >= 0) {
    r.y_level += r.fit.theta(i);
    r.y_level_std = r.fit.std(i);
    r.y_level_estimated = true;
  }
  if (const int i = r.fit.structure.input_level_index(); i >= 0) {
    r.u_level += r.fit.theta(i);
    r.u_level_std = r.fit.std(i);
    r.u_level_estimated = true;
  }
  if (val_data && r.friction.fit) {
    r.validation_y_sim = replay_friction(*r.friction.fit, *val_data);
    if (r.validation_y_sim.size() != val_data->size()) r.validation_y_sim = Eigen::VectorXd::Zero(val_data->size());
    r.validation_note = "the friction model from rest, with its own output level";
    r.validation_metrics = compute_metrics(val_data->y, r.validation_y_sim, p);
  } else if (val_data) {
    Replay rep = replay_fit(r.fit, *val_data, fo.auto_initial_state);
    r.validation_y_sim = std::move(rep.y_sim);
    r.validation_note = rep.note;
    r.validation_nuisance = std::move(rep.nuisance);
    r.validation_nuisance_names = std::move(rep.names);
    r.validation_metrics = compute_metrics(val_data->y, r.validation_y_sim, p);
  }
  if (!r.fit.converged) {
    return fail(ErrorCode::kNoAcceptableModel,
                r.source + ": no acceptable model: the output-error fit did not converge in " +
                    std::to_string(options.fit.max_iterations) + " iterations (fit " + fixed(1, r.metrics.fit_percent) +
                    " %); raise --max-iterations or change the structure");
  }
  const JudgedFit fit_judged = judged_fit(r);
  if (options.min_fit_percent && fit_judged.percent < *options.min_fit_percent) {
    return fail(ErrorCode::kNoAcceptableModel, r.source + ": no acceptable model: " + fit_judged.label + " " +
                                                   fixed(1, fit_judged.percent) + " % is below --min-fit " +
                                                   fixed(1, *options.min_fit_percent) + " %");
  }
  auto frf = estimate_frf(data.u, data.y, data.sample_time_s, options.frf);
  if (frf) r.frf = std::move(*frf);
  r.physical = physical_form(r.fit);
  judge(&r, options);
  return r;
}

std::string IdentifyResult::report() const {
  const Dataset& d = estimation.data;
  std::string s;
  s += "data:        " + (source.empty() ? std::string("(signals)") : source) + ", " + std::to_string(d.size()) +
       " samples at " + g(1.0 / d.sample_time_s) + " Hz (" + fixed(3, static_cast<double>(d.size()) * d.sample_time_s) +
       " s)";
  if (estimation.trimmed_samples > 0) s += ", first " + std::to_string(estimation.trimmed_samples) + " trimmed";
  if (y_level_estimated) {
    s += "\nlevels:      estimated in the fit: y " + g(y_level) + " +- " + sigma_text(2, y_level_std);
    if (u_level_estimated) {
      s += ", u (rest input before the log; the input moves at once) " + g(u_level) + " +- " +
           sigma_text(2, u_level_std);
    } else {
      s += ", u " + g(u_level) + " (subtracted: u[0]" +
           (fit.initial_state_estimated ? "; the initial state holds the rest)" : ", the input's rest value)");
    }
    s += "\n";
  } else {
    s += "; offsets removed: u " + g(estimation.u_offset) + ", y " + g(estimation.y_offset) + "\n";
  }
  if (estimation.r.size() > 0 || closed_loop.used) s += closed_loop.report();
  if (fit.initial_state_estimated || !fit.initial_state_note.empty()) {
    s += "initial state: " +
         (fit.initial_state_note.empty() ? std::string("estimated (--estimate-initial-state)")
                                         : fit.initial_state_note) +
         "\n";
  }
  s += "model:       " + std::to_string(fit.tf.order()) + " poles, " + std::to_string(fit.tf.num.size() - 1) +
       " zeros, input delay " + std::to_string(fit.delay_samples) + " samples (" + g(fit.input_delay_s * 1e3) +
       " ms); " + fit.method + ", " + std::to_string(fit.iterations) + " iterations, " +
       (fit.converged ? "converged" : "NOT converged") + "\n\n";
  s += "  G(s) = (" + polynomial_text(fit.tf.num) + ") / (" + polynomial_text(fit.tf.den) + ")";
  if (fit.delay_samples > 0) s += " * exp(-" + g(fit.input_delay_s) + " s)";
  s += "\n\n";
  char line[160];
  std::snprintf(line, sizeof line, "  %-8s %14s %14s %9s\n", "param", "value", "+- 1 sigma", "rel");
  s += line;
  for (std::size_t i = 0; i < fit.names.size(); ++i) {
    const auto k = static_cast<Eigen::Index>(i);
    const double v = fit.theta(k);
    const double sd = k < fit.std.size() ? fit.std(k) : 0.0;
    if (std::isfinite(sd)) {
      std::snprintf(line, sizeof line, "  %-8s %14.6g %14.3g %8.2f%%\n", fit.names[i].c_str(), v, sd,
                    v != 0.0 ? 100.0 * sd / std::abs(v) : 0.0);
    } else {
      std::snprintf(line, sizeof line, "  %-8s %14.6g %14s %9s\n", fit.names[i].c_str(), v, "n/a", "n/a");
    }
    s += line;
  }
  s += "\n";
  const Eigen::VectorXcd p = lti::poles(fit.tf);
  s += "poles:       ";
  for (Eigen::Index i = 0; i < p.size(); ++i) {
    s += (i ? ", " : "") + (p(i) == 0.0 ? std::string("0 (integrator)") : pole_text(p(i)));
  }
  s += " rad/s\n";
  if (fit.tf.order() == 2 && fit.structure.integrators == 0) {
    const double a1 = fit.tf.den(1) / fit.tf.den(0), a0 = fit.tf.den(2) / fit.tf.den(0);
    const double wn = std::sqrt(std::max(a0, 0.0));
    s += "natural frequency: " + g(wn) + " rad/s (" + g(wn / (2.0 * std::numbers::pi)) +
         " Hz), damping ratio: " + g(a1 / (2.0 * wn)) + (a1 / (2.0 * wn) > 1.0 ? " (overdamped)" : "") + "\n";
  } else {
    for (Eigen::Index i = 0; i < p.size(); ++i) {
      if (p(i).imag() < -1e-12 || p(i) == 0.0) continue;  // an integrator has neither
      const double wn = std::abs(p(i));
      s += "  pole " + pole_text(p(i)) + ": natural frequency " + g(wn) + " rad/s (" +
           g(wn / (2.0 * std::numbers::pi)) + " Hz), damping ratio " + g(wn > 0 ? -p(i).real() / wn : 1.0) + "\n";
    }
  }
  if (const int k = fit.structure.integrators; k > 0) {
    s += "integrators: " + std::to_string(k) + (k == 1 ? " pole" : " poles") +
         " fixed at s = 0 (--integrators), the other " + std::to_string(fit.tf.order() - k) + " fitted\n";
    s += "DC gain:     infinite; " + std::string(k == 1 ? "velocity gain lim s->0 s G(s)" : "lim s->0 s^2 G(s)") +
         " = " + g(low_frequency_gain(fit.tf, k)) + "\n";
  } else {
    s += "DC gain:     " + g(fit.tf.dc_gain()) + "\n";
  }
  if (!noise_model_note.empty()) s += "noise model: " + noise_model_note + "\n";
  if (drift) s += "drift:       " + drift->text(d.t0_s) + "\n";
  if (physical) {
    s += "physical:    G(s) = 1 / (m s^2 + b s + k), m = " + g(physical->m) + " +- " + sig(2, physical->m_std) +
         ", b = " + g(physical->b) + " +- " + sig(2, physical->b_std) + ", k = " + g(physical->k) + " +- " +
         sig(2, physical->k_std) + "\n             (input and sensor gains folded in: m, b, k per unit u)\n";
  }
  if (noise_model == NoiseModel::kDrift) {
    s += "fit:         " + fixed(2, level_fit_percent) + " % (estimation, the model plus the level found), " +
         fixed(2, fit.fit_percent) + " % (the model alone on the drifting levels), " + fixed(2, metrics.fit_percent) +
         " % (the filtered increments the drift model fits; metrics and residual tests below are of them)\n";
  }
  s += "fit:         " + fixed(2, metrics.fit_percent) + " % (estimation)";
  if (validation_metrics) {
    s += ", " + fixed(2, validation_metrics->fit_percent) + " % (validation: " + validation_source + "; " +
         validation_note + ")";
  }
  s += "\n";
  if (closed_loop.refined) {
    s += "             " + fixed(2, closed_loop.prediction_fit_percent) +
         " % (one-step-ahead prediction by the innovations predictor, what the refinement minimises: judged by the "
         "low-fit warning\n             and --min-fit; the fit above is G alone simulated on the measured u, which "
         "leaves the load out)\n";
  }
  s += "metrics:     MSE " + sig(4, metrics.mse) + ", FPE " + sig(4, metrics.fpe) + ", AIC " + fixed(1, metrics.aic) +
       ", AICc " + fixed(1, metrics.aicc) + ", BIC " + fixed(1, metrics.bic) + " (N " +
       std::to_string(metrics.samples) + ", p " + std::to_string(metrics.parameters) + ")\n";
  s += "noise std:   " + g(fit.noise_std) + "\n";
  s += "sigma:       " + covariance_method + "\n";
  s += friction_report(friction);
  s += residuals.verdict() + "\n";
  if (!fit.delay_costs.empty()) s += delay_table(fit, d);
  if (order_selection) {
    s += "\norders (converged, stable models ranked by " +
         std::string(order_selection->on_validation
                         ? "BIC of the validation residuals: the validation fit with a p ln N price"
                         : "BIC on the estimation data") +
         "):\n" + order_selection->table();
  }
  if (warnings.empty()) {
    s += "warnings:    none\n";
  } else {
    s += "warnings:\n";
    for (const auto& w : warnings) s += "  - " + w + "\n";
  }
  return s;
}

std::string IdentifyResult::brief_report() const {
  std::string s = "Identified G(s) = (" + polynomial_text(fit.tf.num) + ") / (" + polynomial_text(fit.tf.den) + ")";
  if (fit.delay_samples > 0) s += " with an input delay of " + g(fit.input_delay_s * 1e3) + " ms";
  s += " from " + std::to_string(estimation.data.size()) + " samples" +
       (source.empty() ? std::string() : " of " + source) + " by " + fit.method + " (" +
       std::to_string(fit.iterations) + " iterations, " + (fit.converged ? "converged" : "not converged") + "); fit " +
       fixed(1, metrics.fit_percent) + " %";
  if (closed_loop.refined) s += " (" + fixed(1, closed_loop.prediction_fit_percent) + " % one-step-ahead prediction)";
  if (validation_metrics) s += " (" + fixed(1, validation_metrics->fit_percent) + " % on validation)";
  if (fit.structure.integrators > 0) {
    s += ", " + std::to_string(fit.structure.integrators) + " integrator(s) at s = 0 (infinite DC gain)";
  }
  if (!noise_model_note.empty()) s += ", noise model " + std::string(noise_model_name(noise_model));
  if (drift && drift->found()) s += "; " + drift->text(estimation.data.t0_s);
  if (dc_gain_sign_differs) s += "; WARNING: THE DC GAIN CHANGES SIGN BETWEEN THE WHITE AND THE DRIFT NOISE MODELS";
  if (friction.fit) {
    const plant::FrictionLaw l = friction.fit->law(), e = friction.fit->law_std();
    s += ", with " + std::string(friction.model()) + " friction F_c " + g(l.coulomb_positive) + " +- " +
         sig(2, e.coulomb_positive);
    if (!l.symmetric()) s += " / " + g(l.coulomb_negative) + " +- " + sig(2, e.coulomb_negative);
    if (friction.fit->structure.stribeck) {
      s += ", F_st " + g(l.stiction) + " +- " + sig(2, e.stiction) + ", v_s " + g(l.stribeck_velocity) + " +- " +
           sig(2, e.stribeck_velocity);
    }
  }
  s += ", residual tests " + std::string(residuals.pass() ? "passed" : "failed") + ", " +
       std::to_string(warnings.size()) + (warnings.size() == 1 ? " warning." : " warnings.");
  return s;
}

}  // namespace sea::identify
