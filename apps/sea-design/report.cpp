#include "report.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "sea/base/enum_table.hpp"
#include "sea/base/format.hpp"

namespace sea::design_app {
namespace {

using sea::strf;

std::string complex_text(std::complex<double> c) {
  return c.imag() == 0.0 ? strf("%.6g", c.real()) : strf("%.6g%+.6gi", c.real(), c.imag());
}

std::string vec_text(const Eigen::VectorXd& v, bool precise = false) {
  std::string s = "[";
  for (Eigen::Index i = 0; i < v.size(); ++i)
    s += (i ? ", " : "") + (precise ? strf("%.9g", v(i)) : strf("%.6g", v(i)));
  return s + "]";
}

std::string poly_text(const Eigen::VectorXd& p) {
  std::string s;
  const int n = static_cast<int>(p.size()) - 1;
  for (int i = 0; i <= n; ++i) {
    const double c = p(i);
    if (c == 0.0) continue;
    const int power = n - i;
    std::string term = strf("%.6g", std::fabs(c));
    if (power > 0 && std::fabs(c) == 1.0) term.clear();
    if (power >= 1) term += (term.empty() ? "" : " ") + std::string("s");
    if (power >= 2) term += "^" + std::to_string(power);
    s += s.empty() ? (c < 0 ? "-" + term : term) : (c < 0 ? " - " : " + ") + term;
  }
  return s.empty() ? "0" : s;
}

std::string sections_text(const device::SosFilter& f) {
  std::string s;
  for (int i = 0; i < f.n_sections; ++i) {
    const auto& x = f.sections[static_cast<size_t>(i)];
    s +=
        strf("%s[b %.9g %.9g %.9g | a 1 %.9g %.9g]", i ? " " : "", static_cast<double>(x.b0), static_cast<double>(x.b1),
             static_cast<double>(x.b2), static_cast<double>(x.a1), static_cast<double>(x.a2));
  }
  return s;
}

// What friction the model has and what compensation the design put on the device (friction_comp.hpp).
std::string friction_text(const design::Design& d) {
  const design::DesignOptions& o = d.options;
  const plant::FrictionLaw& f = o.friction;
  const std::string mode = base::name_or(design::kFrictionCompensationNames, o.friction_compensation, "?");
  if (!f.active()) {
    return "Friction:   none in the model; compensation " + mode + (d.friction_compensated ? "" : " (off)") + "\n";
  }
  std::string r = "Friction:   model F_c " + strf("%.4g", f.coulomb_positive) + " (+v) / " +
                  strf("%.4g", f.coulomb_negative) + " (-v) u";
  if (f.stiction > 0.0) r += ", stiction +" + strf("%.4g", f.stiction);
  if (f.stribeck_velocity > 0.0) r += ", Stribeck velocity " + strf("%.4g", f.stribeck_velocity);
  r += "; the prediction plants have it\n";
  if (!d.friction_compensated) {
    return r + "            compensation " + mode + ": off (the ESO / DOB and ISMC take the friction)\n";
  }
  r += "            compensation " + mode + ": u_f = " + strf("%.2g", d.friction_share) +
       " F_c sign(v), v = |c0| x2, zero for |v| <= band " + strf("%.4g", d.friction_band) + " y/s (" +
       strf("%g", design::kFrictionBandSigmas) + " sigma of v's noise at rest, " +
       strf("%.3g", d.friction_velocity_std) + "), full from 2x the band; the Coulomb levels only";
  if (f.stiction > 0.0) r += " (the stiction peak is left to the estimator and ISMC)";
  r += "\n";
  if (!d.friction_trials.empty()) {
    // The share choose_friction_share kept, and what it weighed: the load step's and a reference step's max|e1|.
    const design::FrictionShareTrial* full = &d.friction_trials.back();
    const design::FrictionShareTrial* kept = full;
    for (const auto& t : d.friction_trials) {
      if (t.share == d.friction_share) kept = &t;
    }
    r += "            share " + strf("%.2g", kept->share) + " of F_c (of 0.1..1, least load + tracking max|e1| on " +
         "the model's friction plant): load step " + strf("%.4f", kept->load_max_e1) + ", reference step " +
         strf("%.4f", kept->track_max_e1) + " (full F_c: " + strf("%.4f", full->load_max_e1) + ", " +
         strf("%.4f", full->track_max_e1) + ")\n";
  }
  return r;
}

}  // namespace

std::string design_report(const design::Design& d) {
  const auto& n = d.nominal;
  const auto& o = d.options;
  const int order = n.plant.order();
  std::string r;
  r += "Model:      G(s) = (" + poly_text(n.plant.num) + ") / (" + poly_text(n.plant.den) + ")\n";
  r += "Realization (paper's form, x1 = y / b0, x2 = x1', B = [0 ... 1]'):\n";
  for (int i = 0; i < order; ++i) {
    r += "            A[" + std::to_string(i) + "] = " + vec_text(n.realization.A.row(i).transpose()) + "\n";
  }
  r += "            C = " + vec_text(n.realization.C.row(0).transpose()) + "\n";
  std::string poles;
  for (Eigen::Index i = 0; i < n.poles.size(); ++i) poles += (i ? ", " : "") + complex_text(n.poles(i));
  r += "Nominal:    u0 = K x + N r (plus sign, as the paper's u0 = K x); poles " + poles + " rad/s\n";
  r += "            K = " + vec_text(n.k.transpose()) + ", N = " + strf("%.6g", d.feedforward_d) +
       " (unit DC gain r -> y)\n";
  r += "Discrete:   " + strf("%g", o.sample_rate_hz) + " Hz, exact ZOH: A_d rows";
  for (int i = 0; i < order; ++i) r += " " + vec_text(d.plant_d.A.row(i).transpose(), true);
  r += ", B_d = " + vec_text(d.plant_d.B.col(0), true) + "\n";
  std::string eigs;
  double max_mag = 0.0;
  for (Eigen::Index i = 0; i < d.discrete_loop_eigs.size(); ++i) {
    eigs += (i ? ", " : "") + complex_text(d.discrete_loop_eigs(i));
    max_mag = std::max(max_mag, std::abs(d.discrete_loop_eigs(i)));
  }
  r += "            eig(A_d + B_d K) = " + eigs + " (max |z| = " + strf("%.6f", max_mag) + " < 1: stable)\n";
  if (o.input_delay_s > 0.0) {
    r += strf(
        "Delay:      designed for the model's input delay %g s (%d + %.3g samples): the state-feedback loop through "
        "the delay has max |z| = %.6f < 1; the DOB's |Delta Q| carries e^{-s tau} and every prediction plant has "
        "the delay (the device does not compensate it)\n",
        o.input_delay_s, d.delay_samples, d.delay_fraction, d.delayed_loop_radius);
  } else {
    r += "Delay:      none (the model's input_delay_s is 0)\n";
  }
  if (o.estimator == device::Estimator::kObserver) {
    std::string op;
    for (size_t i = 0; i < d.observer_poles.size(); ++i) op += (i ? ", " : "") + complex_text(d.observer_poles[i]);
    r += "Estimator:  current observer (predicts with u + d_e), poles " + op + " rad/s, L = " + vec_text(d.observer_l) +
         "\n";
  } else if (o.estimator == device::Estimator::kKalmanEso) {
    double eso_mag = 0.0;
    for (Eigen::Index i = 0; i < d.eso.error_eigs.size(); ++i)
      eso_mag = std::max(eso_mag, std::abs(d.eso.error_eigs(i)));
    r += "Estimator:  Kalman ESO (x, d), intensity q = " + strf("%g", d.eso.intensity) +
         " u^2/s, R = " + strf("%.4g", d.eso.measurement_var) + ", L = " + vec_text(d.eso.l) + ", innovation var " +
         strf("%.4g", d.eso.innovation_var) + ", max |eig| " + strf("%.6f", eso_mag) + "\n";
    if (o.glr) {
      // Which of the two terms sets the threshold, and the false-alarm rate it implies (the same union bound).
      const int onsets = o.glr_window - o.glr_min_onset;
      const double h_rate = design::glr_threshold(o.glr_false_alarms_per_hour, onsets, o.sample_rate_hz);
      const double implied = 3600.0 * o.sample_rate_hz * onsets * design::chi2_1_tail(d.glr_threshold);
      r += "            jump detector: onsets " + std::to_string(o.glr_min_onset) + ".." +
           std::to_string(o.glr_window - 1) + " samples old, threshold h = " + strf("%.4g", d.glr_threshold) +
           (d.glr_threshold > h_rate
                ? strf(" (the size-precision floor 1/%g^2; %g false alarms per hour alone gives %.4g; implied rate "
                       "%.2g per hour)",
                       o.glr_size_precision, o.glr_false_alarms_per_hour, h_rate, implied)
                : strf(" (%g false alarms per hour, union bound over onsets and samples)",
                       o.glr_false_alarms_per_hour)) +
           "\n";
      const double min_size = design::glr_min_size(o, o.ismc, o.dmax_policy);
      r += "            jump detector: corrects steps of |size| >= " + strf("%g", min_size) +
           (o.glr_min_size >= 0.0 ? std::string(" (jump_detector.min_size_u)")
                                  : std::string(o.ismc ? " (auto: the D ISMC guarantees; smaller errors are ISMC's)"
                                                       : " (auto: no ISMC)")) +
           "; innovations clipped at " +
           strf("%.3g", std::max(static_cast<double>(device::kGlrClipSigma),
                                 static_cast<double>(device::kGlrClipFraction) * std::sqrt(d.glr_threshold))) +
           " sigma\n";
    } else {
      r += "            jump detector: off\n";
    }
  } else {
    r += "Estimator:  filtered derivative, pole z = " + strf("%.6g", d.derivative_pole) + " (" +
         strf("%g", o.derivative_cutoff_hz) + " Hz)\n";
  }
  if (!d.eso_designed) {
    r += "            no Kalman ESO rows in the table: " + d.eso_error + "\n";
  }
  r += "ISMC:       " + std::string(o.ismc ? "on" : "off") + "; S = X - Z, Z' = A X + B u0, Z(0) = X(0); law " +
       design::to_string(o.switching);
  if (o.switching == device::Switching::kSaturation) r += ", boundary layer " + strf("%.4g", d.boundary_layer);
  r += "\n";
  if (o.dmax_policy == device::DmaxPolicy::kFixed) {
    r += "D_max:      fixed " + strf("%g", o.d_max) + "\n";
  } else {
    r += "D_max:      " + strf("%g", o.dob_ratio) + " |d_e|, floor " + strf("%g", o.d_floor) +
         " (fixed rows of the table: " + strf("%g", o.d_max) + ")\n";
  }
  const bool eso_d_e = !o.dob && o.estimator == device::Estimator::kKalmanEso;
  r += "DOB:        " +
       std::string(o.dob ? "on" : (eso_d_e ? "off (d_e is the Kalman ESO's estimate); the table's DOB rows" : "off")) +
       "; d_e = Q/Pn y - Q u, u = u0 + u_d - d_e; Q(s) = (" + poly_text(d.q.num) + ") / (" + poly_text(d.q.den) + ")\n";
  r += "            order " + std::to_string(d.q_order) + ", cutoff " + strf("%.4g", d.q_margins.cutoff_hz) + " Hz" +
       (o.q_auto ? " (auto)" : "") + "\n";
  r += "            robust: peak |Delta Q| = " + strf("%.4f", d.q_margins.peak_delta_q) + " at " +
       strf("%.3g", d.q_margins.peak_frequency_hz) + " Hz, margin " + strf("%.4f", d.q_margins.robust_margin) +
       " (required " + strf("%g", o.required_margin) + "); Delta: " + std::to_string(d.uncertainty.plants.size()) +
       " perturbed plants, delay " + strf("%.3g", d.uncertainty.delay_s * 1e3) + " ms\n";
  r += "            noise on d_e: max |Q/Pn| " + strf("%.4g", d.q_margins.noise_gain) + " x noise std " +
       strf("%.3g", o.noise_std) + " = " + strf("%.3g", d.q_margins.noise_d_e) + " (budget " +
       strf("%g", o.noise_budget) + ")\n";
  r += "            Q_d/P_d sections " + sections_text(d.params.q_over_pn) + "\n";
  r += "            z Q_d sections   " + sections_text(d.params.q_u) + "\n";
  r += friction_text(d);
  r += "Limits:     u_max " + strf("%g", o.u_max) + ", y_max " + strf("%g", o.y_max) + "\n";
  return r;
}

std::string scenario_title(const design::Scenario& s) {
  std::string d = "no disturbance";
  const auto& dc = s.disturbance;
  if (dc.kind == plant::DisturbanceKind::kStep)
    d = "d = " + strf("%g", dc.amplitude) + " step at " + strf("%g", dc.start_s) + " s";
  if (dc.kind == plant::DisturbanceKind::kSine)
    d = "d = " + strf("%g", dc.amplitude) + " sine " + strf("%g", dc.frequency_hz) + " Hz";
  if (dc.kind == plant::DisturbanceKind::kRandom) d = "random d, std " + strf("%g", dc.amplitude);
  std::string r = s.name + ": " + d + ", " + strf("%g", s.duration_s) + " s, " +
                  (s.full_state ? "full state measured" : "y measured (estimator)");
  if (s.reference_amplitude != 0.0) r += ", r step " + strf("%g", s.reference_amplitude);
  if (s.noise_std > 0.0) r += ", noise " + strf("%g", s.noise_std);
  if (s.adc_bits > 0) r += strf(", %d-bit ADC over %g", s.adc_bits, s.adc_range);
  return r;
}

std::string prediction_table_text(const std::vector<design::PredictionRow>& rows) {
  std::string r = strf("  %-16s %-20s %10s %10s %10s %10s %9s %8s %9s %7s\n", "plant", "controller", "max|e1|",
                       "rms e1", "ss e1", "TV u /s", "HF rms u", "p2p u", "s2 band", "sat s");
  for (const auto& row : rows) {
    const auto& m = row.metrics;
    r += strf("  %-16s %-20s %10.4g %10.4g %10.3g %10.4g %9.4g %8.4g %9.3g %7.3g\n", row.plant.c_str(),
              row.controller.c_str(), m.max_abs_e, m.rms_e, m.steady_state_e, m.tv_u_per_s, m.hf_rms_u, m.p2p_u,
              m.s2_band, m.saturation_time_s);
  }
  return r;
}

namespace {

std::string point_state(const design::FrontPoint& p) {
  if (!p.designed) return "no design: " + p.error;
  if (!p.robust_ok) return p.robust_broken.empty() ? "x not robust" : "x not robust (" + p.robust_broken + ")";
  if (!p.bounded) return "x unbounded";
  if (p.metrics.saturation_time_s > 0.0) return "x saturates";
  if (p.overall_front) return "** front";
  return p.family_front ? "*  family front" : "";
}

std::string point_row(const std::string& family, const std::string& knob, const design::FrontPoint& p) {
  if (!p.designed) return strf("  %-24s %16s  %s\n", family.c_str(), knob.c_str(), point_state(p).c_str());
  const auto& m = p.metrics;
  // The robustness figure: peak |Delta Q| with the DOB, else (the ESO) the worst plant's max|e1| over the nominal's.
  const std::string robust = p.dob ? strf("%.3f", p.peak_delta_q) : p.spread > 0.0 ? strf("%.3gx", p.spread) : "-";
  return strf("  %-24s %16s %9.4g %9.4g %10.4g %9s  %s\n", family.c_str(), knob.c_str(), m.max_abs_e, m.hf_rms_u,
              m.tv_u_per_s, robust.c_str(), point_state(p).c_str());
}

}  // namespace

std::string paper_design_label(const design::FrontPoint& paper) { return strf("paper's design, Q %g Hz", paper.value); }

std::string front_table_text(const design::Front& front, const design::FrontPoint& paper,
                             const design::FrontPoint& selected) {
  std::string r = strf("  %-24s %16s %9s %9s %10s %9s  %s\n", "family", "knob", "max|e1|", "HF rms u", "TV u /s",
                       "robust", "front (** overall, * family; x infeasible)");
  for (const auto& p : front.points) {
    const auto& fam = front.families[p.family];
    r += point_row(fam.name, strf("%.3g", p.value) + " " + fam.knob.substr(fam.knob.rfind(' ') + 1), p);
  }
  r += point_row(paper_design_label(paper), "", paper);
  r += point_row("selected design", "", selected);
  // dominated_by_front with rel = 1e-3: a swept point at most 0.1 % worse on either axis and more than 0.1 % better
  // on at least one.
  std::string verdict =
      "on the front (no swept point is better by > 0.1 % on one axis and no more than 0.1 % worse "
      "on the other)";
  if (!selected.feasible) {
    verdict = "infeasible (see its row): not on the front";
  } else if (design::dominated_by_front(front, selected.metrics, 1e-3)) {
    verdict = "dominated by a front point (better by > 0.1 % on one axis, no more than 0.1 % worse on the other)";
  }
  r += "  selected design: " + verdict + "\n";
  return r;
}

std::string plant_margins_text(const std::vector<design::PlantMargin>& margins) {
  std::string r =
      strf("  %-18s %-8s %9s %9s %9s %10s\n", "plant", "bounded", "max|e1|", "x nominal", "HF rms u", "1-|dQ|pk");
  for (const auto& m : margins) {
    r += strf("  %-18s %-8s %9.4g %9.3g %9.4g %10.3f%s\n", m.plant.c_str(), m.bounded ? "yes" : "NO",
              m.metrics.max_abs_e, m.e_ratio, m.metrics.hf_rms_u, 1.0 - m.peak_delta_q,
              m.nonlinear ? "  (linear part; friction not in Delta)" : "");
  }
  return r;
}

}  // namespace sea::design_app
