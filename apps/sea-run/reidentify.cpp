#include "reidentify.hpp"

#include <cmath>
#include <utility>

#include "common/tool.hpp"
#include "sea-identify/flags.hpp"
#include "sea-identify/identify_request.hpp"
#include "sea-identify/model_output.hpp"
#include "sea/base/format.hpp"
#include "sea/design/design.hpp"
#include "sea/design/prediction.hpp"
#include "sea/identify/identify.hpp"
#include "sea/io/csv_reader.hpp"
#include "sea/lti/transfer_function.hpp"

namespace sea::run {
namespace {

using sea::strf;

// The design model's coefficient named as the fit names its parameters: "bK" the numerator's and "aK" the monic
// denominator's coefficient of s^K.
std::optional<double> coefficient(const lti::TransferFunction& g, const std::string& name) {
  if (name.size() < 2 || (name[0] != 'a' && name[0] != 'b')) return std::nullopt;
  const Eigen::Index k = std::stoi(name.substr(1));
  const Eigen::VectorXd& p = name[0] == 'b' ? g.num : g.den;
  if (k < 0 || k >= p.size()) return std::nullopt;
  return p(p.size() - 1 - k);
}

std::string tf_text(const lti::TransferFunction& g) {
  return "(" + identify::polynomial_text(g.num) + ") / (" + identify::polynomial_text(g.den) + ")";
}

// The command that gives the re-identified model.json and a controller designed for it: the same design (the
// arguments sea-design recorded in controller.json) for the new model.
std::string redesign_command(const ReidentifyRequest& req, int poles, int zeros, double trim_s) {
  std::string identify = "sea-identify " + apps::shell_word(req.log_path) + " --closed-loop yes";
  if (poles != 2) identify += " --poles " + std::to_string(poles);
  if (zeros != 0) identify += " --zeros " + std::to_string(zeros);
  if (trim_s > 0.0) identify += strf(" --trim-s %g", trim_s);
  if (req.interrupted) identify += " --accept-incomplete";
  std::string design;
  for (const std::string& a : req.ctrl->design_args.value_or(std::vector<std::string>{})) {
    design += " " + apps::shell_word(a);
  }
  design += " -o controller.json";
  if (!req.ctrl->design_args) {
    design += " (with the design config or flags this controller was made with: its controller.json does not say)";
  }
  if (!req.model_output.empty()) return "sea-design " + apps::shell_word(req.model_output) + design;
  return identify + " -o model.json && sea-design model.json" + design;
}

// The prediction's scenario as controller.json keeps it (else the paper's), y measured at `noise_std`.
design::Scenario judging_scenario(const LoadedController& ctrl, double noise_std) {
  design::Scenario sc = design::paper_scenario();
  if (ctrl.prediction) {
    sc.name = "the prediction's scenario";
    sc.duration_s = ctrl.scenario.duration_s;
    sc.disturbance = ctrl.scenario.disturbance;
    if (ctrl.scenario.reference.kind == device::ReferenceKind::kStep) {
      sc.reference_amplitude = static_cast<double>(ctrl.scenario.reference.amplitude);
      sc.reference_start_s = static_cast<double>(ctrl.scenario.reference.start_s);
    }
  } else {
    sc.name = "the paper's scenario";
  }
  sc.full_state = false;
  sc.noise_std = std::isfinite(noise_std) ? noise_std : 0.0;
  return sc;
}

struct Judgement {
  bool tested = false;
  bool advised = false;
  std::optional<double> peak;
  std::vector<std::string> lines;
  std::string verdict;
};

Judgement judge_dob(const DesignedFor& des, const lti::TransferFunction& designed, const lti::TransferFunction& found,
                    double found_delay_s) {
  Judgement j;
  const double t = 1.0 / des.sample_rate_hz;
  // The delay the design's own test used, but with the re-identified input delay for the model's.
  const double tau = 0.5 * t + des.computation_delay_s + des.extra_delay_s + found_delay_s;
  std::string delay_text = "delay T/2";
  if (!des.delays_recorded) {
    delay_text += " (controller.json keeps no computation or extra delay: 0 taken)";
  } else {
    if (des.computation_delay_s > 0.0) delay_text += strf(" + computation %g s", des.computation_delay_s);
    if (des.extra_delay_s > 0.0) delay_text += strf(" + extra %g s", des.extra_delay_s);
  }
  if (found_delay_s > 0.0) delay_text += strf(" + input delay %g s", found_delay_s);
  const design::DeltaQPeak p = design::peak_delta_q_between(designed, found, des.q_order, des.q_cutoff_hz, tau, t);
  j.tested = true;
  j.peak = p.peak;
  const double margin = 1.0 - p.peak;
  j.lines.push_back(
      strf("robustness (the DOB's test, Q of order %d at %g Hz): peak |Delta Q| = %.3f at %.3g Hz with "
           "Delta the re-identified plant over the design model, margin %.3f (the design's own: %.3f "
           "over its sigma plants; %s)",
           des.q_order, des.q_cutoff_hz, p.peak, p.frequency_hz, margin, des.peak_delta_q, delay_text.c_str()));
  j.advised = !(p.peak < 1.0);
  if (j.advised) {
    j.verdict = strf(
        "redesign advised: peak |Delta Q| = %.3f >= 1 at %.3g Hz on the re-identified plant: the DOB loop is no "
        "longer robustly stable by the small-gain test the design was made with",
        p.peak, p.frequency_hz);
  } else {
    const double required = design::DesignOptions{}.required_margin;
    j.verdict =
        strf("no redesign needed: peak |Delta Q| = %.3f < 1 on the re-identified plant (margin %.3f%s)", p.peak, margin,
             margin < required ? strf(", below sea-design's default required %g", required).c_str() : "");
  }
  return j;
}

Judgement judge_by_simulation(const LoadedController& ctrl, const DesignedFor& des,
                              const lti::TransferFunction& designed, const lti::TransferFunction& found,
                              double found_delay_s, double noise_std) {
  Judgement j;
  auto nominal = design::plant_from_model(designed);
  auto reid = design::plant_from_model(found);
  const std::string rule =
      strf("the ESO's rule: bounded, never saturated, max|e1| within %gx the design model's", design::kEsoSpread);
  if (!nominal || !reid) {
    j.lines.push_back("robustness (" + rule + "): not judged, the simulated SEA is 2nd order without zeros only");
    j.verdict = "redesign not judged: the design's test simulates 2nd-order plants without zeros only";
    return j;
  }
  nominal->input_delay_s = des.input_delay_s;
  reid->input_delay_s = found_delay_s;
  const design::Scenario sc = judging_scenario(ctrl, noise_std);
  const design::RobustnessCheck c =
      design::robustness_on_plants(ctrl.params, static_cast<double>(ctrl.params.y_max),
                                   {{"design model", *nominal}, {"re-identified plant", *reid}}, sc);
  const design::PlantCheck& n = c.plants[0];
  const design::PlantCheck& r = c.plants[1];
  const double ratio = n.metrics.max_abs_e > 0.0 ? r.metrics.max_abs_e / n.metrics.max_abs_e : 1.0;
  j.lines.push_back(
      strf("robustness (%s), through %s (y measured, noise %.3g): max|e1| %.4g on the re-identified "
           "plant, %.4g on the design model (%.2fx)%s",
           rule.c_str(), sc.name.c_str(), sc.noise_std, r.metrics.max_abs_e, n.metrics.max_abs_e, ratio,
           r.ok ? "" : ("; " + r.broken).c_str()));
  if (!n.ok) {
    j.verdict = "redesign not judged: the design model itself breaks the rule in this scenario (" + n.broken + ")";
    return j;
  }
  j.tested = true;
  j.advised = !r.ok;
  if (!j.advised) {
    j.verdict = strf(
        "no redesign needed: the re-identified plant stays bounded and unsaturated, max|e1| %.2fx the design model's "
        "(the rule allows %gx)",
        ratio, design::kEsoSpread);
  } else if (!r.bounded || !std::isfinite(r.metrics.max_abs_e)) {
    j.verdict = "redesign advised: on the re-identified plant the controller's loop is unbounded";
  } else if (r.metrics.saturation_time_s > 0.0) {
    j.verdict = strf("redesign advised: on the re-identified plant the controller saturates (%.3g s of %g s)",
                     r.metrics.saturation_time_s, sc.duration_s);
  } else {
    j.verdict =
        strf("redesign advised: on the re-identified plant max|e1| is %.2fx the design model's (the rule allows %gx)",
             ratio, design::kEsoSpread);
  }
  return j;
}

}  // namespace

bool reference_varies(const device::ReferenceParams& reference) {
  switch (reference.kind) {
    case device::ReferenceKind::kZero: return false;
    case device::ReferenceKind::kTable: return true;
    default: return reference.amplitude != 0.0f;
  }
}

bool wants_reidentify(Reidentify mode, const device::ReferenceParams& reference) {
  switch (mode) {
    case Reidentify::kNo: return false;
    case Reidentify::kYes: return reference_varies(reference);
    case Reidentify::kAuto: return reference.kind == device::ReferenceKind::kChirp && reference_varies(reference);
  }
  return false;
}

std::string check_reidentify(Reidentify mode, const device::ReferenceParams& reference,
                             const std::string& reference_text, const std::string& model_path) {
  if (mode == Reidentify::kYes && !reference_varies(reference)) {
    return "--reidentify yes: the reference '" + reference_text +
           "' is constant, and a closed-loop log identifies the plant only through a reference that varies (e.g. "
           "--reference chirp:0.5,0.1,10,20)";
  }
  if (!model_path.empty() && !wants_reidentify(mode, reference)) {
    return "--reidentify-model: no re-identification runs (" +
           std::string(mode == Reidentify::kNo ? "--reidentify no"
                                               : "the reference is not a chirp: add --reidentify yes") +
           ")";
  }
  return "";
}

ReidentifyOutcome reidentify_run(const ReidentifyRequest& req) {
  ReidentifyOutcome out;
  const LoadedController& ctrl = *req.ctrl;
  std::optional<lti::TransferFunction> designed;
  if (ctrl.designed_for) {
    if (auto g = lti::make_transfer_function(ctrl.designed_for->num, ctrl.designed_for->den))
      designed = g->normalized();
  }
  const int poles = designed ? static_cast<int>(designed->den.size()) - 1 : 2;
  const int zeros = designed ? static_cast<int>(designed->num.size()) - 1 : 0;

  auto log = io::read_log(req.log_path);
  if (!log) {
    out.failure = "cannot read the run's log back: " + log.error().message;
    return out;
  }
  double trim_s = 0.0;
  if (log->t.size() > 1) {
    const double span_s = log->t.back() - log->t.front();
    if (span_s > kMaxFitSeconds) trim_s = std::ceil((span_s - kMaxFitSeconds) * 1000.0) / 1000.0;
  }
  identify_app::IdentifyFlags f;  // sea-identify's defaults, as the advised command runs it
  f.log_path = req.log_path;
  f.closed_loop = "yes";
  f.poles = poles;
  f.zeros = zeros;
  f.trim_s = trim_s;
  f.accept_incomplete = req.interrupted;
  auto options = identify_app::options_from(f);
  if (!options) {
    out.failure = options.error().message;
    return out;
  }
  const identify::Signals signals = identify_app::to_signals(std::move(*log));
  auto result = identify_app::identify_signals(signals, nullptr, *options);
  if (!result) {
    out.failure = result.error().message;
    return out;
  }
  const identify::FitResult& fit = result->fit;
  const lti::TransferFunction found = fit.tf.normalized();
  out.ok = true;
  out.model = apps::to_model_document(*result, req.log_path, f.offset, trim_s);

  const std::size_t samples = static_cast<std::size_t>(result->estimation.data.y.size());
  // The fit figure the identification itself judges (the one-step-ahead prediction fit when the two-stage fit was
  // refined under feedback: G simulated on u alone leaves the loop's load out), with the simulation fit beside it.
  const bool refined = result->closed_loop.refined;
  const identify::JudgedFit judged = identify::judged_fit(*result);
  const std::string fit_text =
      judged.label + strf(" %.1f %%", judged.percent) +
      (refined ? strf(" (G simulated on the measured u: %.1f %%)", result->metrics.fit_percent) : std::string());
  out.lines.push_back(strf(
      "re-identified (%s): the plant from %zu samples of %s%s, closed loop by %s, %d poles %d "
      "zeros as designed for, %s",
      req.why.c_str(), samples, req.log_path.c_str(),
      trim_s > 0.0 ? strf(" (its last %g s)", kMaxFitSeconds).c_str() : "",
      refined ? "two stages refined by the prediction-error method" : "two stages", poles, zeros, fit_text.c_str()));
  out.lines.push_back("  G(s) = " + tf_text(found) +
                      (fit.input_delay_s > 0.0 ? strf(", input delay %g s", fit.input_delay_s) : std::string()));
  if (designed) {
    out.lines.push_back("  design model (controller.json" +
                        (ctrl.designed_for->model_file.empty() ? "" : ", from " + ctrl.designed_for->model_file) +
                        "): G(s) = " + tf_text(*designed) +
                        (ctrl.designed_for->input_delay_s > 0.0
                             ? strf(", input delay %g s", ctrl.designed_for->input_delay_s)
                             : std::string()));
    out.lines.push_back(strf("  %-6s %12s %14s %12s %10s %10s", "param", "design", "re-identified", "+- 1 sigma",
                             "change", "in sigma"));
  } else {
    out.lines.push_back(strf("  %-6s %14s %12s", "param", "re-identified", "+- 1 sigma"));
  }
  const Eigen::Index nm = fit.structure.poles > 0 ? fit.structure.num_model() : fit.theta.size();
  for (Eigen::Index i = 0; i < nm && i < fit.theta.size(); ++i) {
    const std::string name = static_cast<std::size_t>(i) < fit.names.size() ? fit.names[static_cast<std::size_t>(i)]
                                                                            : "p" + std::to_string(i);
    const double value = fit.theta(i);
    const double sigma = i < fit.std.size() ? fit.std(i) : std::nan("");
    const std::optional<double> d = designed ? coefficient(*designed, name) : std::nullopt;
    if (!designed) {
      out.lines.push_back(strf("  %-6s %14.6g %12.3g", name.c_str(), value, sigma));
    } else if (!d) {
      out.lines.push_back(strf("  %-6s %12s %14.6g %12.3g", name.c_str(), "-", value, sigma));
    } else {
      const std::string pct = *d != 0.0 ? strf("%+.1f %%", 100.0 * (value - *d) / std::fabs(*d)) : std::string("-");
      const std::string in_sigma =
          std::isfinite(sigma) && sigma > 0.0 ? strf("%+.1f", (value - *d) / sigma) : std::string("n/a");
      out.lines.push_back(
          strf("  %-6s %12.6g %14.6g %12.3g %10s %10s", name.c_str(), *d, value, sigma, pct.c_str(), in_sigma.c_str()));
    }
  }
  out.lines.push_back(refined ? "  (the sigma are the prediction-error fit's, valid under feedback: in the closed-loop "
                                "benchmark 67-90 % of 60 s runs land within 1 sigma)"
                              : "  (the sigma are the two-stage fit's: under feedback they are optimistic, about a "
                                "third of 60 s runs land within 1 sigma)");

  // A parameter the log does not determine (identify's own threshold, IdentifyOptions::max_relative_std): the
  // figures are shown, the test is not applied to them (0.3 s of a step gives a1 7e-9 +- 6.5, peak |Delta Q| 48).
  std::string poorly;
  for (Eigen::Index i = 0; i < nm && i < fit.theta.size() && i < fit.std.size(); ++i) {
    const double rel = fit.std(i) / std::fabs(fit.theta(i));
    if (!(rel <= options->max_relative_std) && poorly.empty()) {
      poorly = strf("%s = %.4g +- %.3g", fit.names[static_cast<std::size_t>(i)].c_str(), fit.theta(i), fit.std(i));
    }
  }
  Judgement j;
  if (!poorly.empty()) {
    j.lines.push_back(
        strf("robustness: not judged, the log does not determine the plant (%s, more than %g %% of its "
             "value)",
             poorly.c_str(), 100.0 * options->max_relative_std));
    j.verdict = "redesign not judged: the re-identified plant is poorly determined (" + poorly +
                "): run a longer or larger chirp reference";
  } else if (!designed) {
    j.lines.push_back("robustness: not judged, controller.json has no design model (\"model\": num, den)");
    j.verdict = "redesign not judged: controller.json does not say which plant it was designed for";
  } else if (ctrl.designed_for->dob) {
    j = judge_dob(*ctrl.designed_for, *designed, found, fit.input_delay_s);
  } else {
    j = judge_by_simulation(ctrl, *ctrl.designed_for, *designed, found, fit.input_delay_s, fit.noise_std);
  }
  for (auto& l : j.lines) out.lines.push_back(std::move(l));
  out.tested = j.tested;
  out.redesign_advised = j.advised;
  out.peak_delta_q = j.peak;
  out.verdict = j.verdict;
  out.lines.push_back(j.verdict);
  if (j.advised) out.lines.push_back("  to redesign: " + redesign_command(req, poles, zeros, trim_s));
  return out;
}

}  // namespace sea::run
