#include "sea/design/design.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <utility>

#include "sea/base/format.hpp"
#include "sea/design/names.hpp"
#include "sea/design/observer.hpp"
#include "sea/lti/discretize.hpp"
#include "sea/plant/plant_config.hpp"

namespace sea::design {
namespace {

double auto_boundary_layer(const DesignOptions& o, device::DmaxPolicy policy, double t) {
  const double d_ref = policy == device::DmaxPolicy::kFixed ? o.d_max : std::max(o.d_floor, o.dob_ratio * o.d_max);
  // s2 moves by T D per sample under full switching: a layer of two such steps keeps the discrete
  // saturation law from overshooting (gain T D / layer = 0.5 < 1).
  return 2.0 * t * std::max(d_ref, 1e-6);
}

// Spectral radius of u_k = K x_k through the plant with its input delay (Design::delayed_loop_radius).
double delayed_loop_radius(const lti::StateSpace& realization, const Eigen::RowVectorXd& k, double t, int d,
                           double phi) {
  const auto n = static_cast<Eigen::Index>(realization.A.rows());
  const lti::DiscreteStateSpace full = lti::c2d_zoh(realization, t);
  Eigen::MatrixXd b_late = full.B;
  Eigen::MatrixXd b_early = Eigen::MatrixXd::Zero(n, 1);
  Eigen::MatrixXd a = full.A;
  if (phi > 0.0) {
    const lti::DiscreteStateSpace late = lti::c2d_zoh(realization, t * (1.0 - phi));
    const lti::DiscreteStateSpace early = lti::c2d_zoh(realization, t * phi);
    b_late = late.B;
    b_early = late.A * early.B;
  }
  // z = [x; b_1 .. b_{D+1}], b_i = u_{k-i}.
  const Eigen::Index m = n + d + 1;
  Eigen::MatrixXd z = Eigen::MatrixXd::Zero(m, m);
  z.topLeftCorner(n, n) = a;
  if (d == 0) {
    z.topLeftCorner(n, n) += b_late * k;
  } else {
    z.block(0, n + d - 1, n, 1) += b_late;
  }
  z.block(0, n + d, n, 1) += b_early;
  z.block(n, 0, 1, n) = k;
  for (Eigen::Index i = 1; i <= d; ++i) z(n + i, n + i - 1) = 1.0;
  return z.eigenvalues().cwiseAbs().maxCoeff();
}

}  // namespace

double glr_min_size(const DesignOptions& o, bool ismc, device::DmaxPolicy policy) {
  if (o.glr_min_size >= 0.0) return o.glr_min_size;
  if (!ismc) return 0.0;
  return policy == device::DmaxPolicy::kFixed ? o.d_max : o.d_floor;
}

const char* to_string(device::Switching s) { return base::name_or(kSwitchingNames, s, "?"); }
const char* to_string(device::DmaxPolicy p) { return base::name_or(kDmaxPolicyNames, p, "?"); }
const char* to_string(device::Estimator e) { return base::name_or(kEstimatorNames, e, "?"); }
const char* to_string(plant::DisturbanceKind k) { return base::name_or(plant::kDisturbanceKindNames, k, "?"); }

// Each option on its own and against the others, before any computation (the model's checks are
// design_controller's).
Result<void> DesignOptions::validate() const {
  const DesignOptions& o = *this;
  if (!(o.sample_rate_hz >= static_cast<double>(device::kMinSampleRateHz)) ||
      !(o.sample_rate_hz <= static_cast<double>(device::kMaxSampleRateHz)) ||
      o.sample_rate_hz != std::round(o.sample_rate_hz)) {
    return fail(ErrorCode::kInvalidOption, strf("rate_hz: %g Hz is not a whole number in [%u, %u] Hz", o.sample_rate_hz,
                                                device::kMinSampleRateHz, device::kMaxSampleRateHz));
  }
  if (o.d_max < 0.0 || !std::isfinite(o.d_max)) {
    return fail(ErrorCode::kInvalidOption, strf("d_max: %g must be >= 0", o.d_max));
  }
  if (o.dob_ratio < 0.0 || !std::isfinite(o.dob_ratio)) {
    return fail(ErrorCode::kInvalidOption, strf("dob_ratio: %g must be >= 0", o.dob_ratio));
  }
  if (o.d_floor < 0.0 || !std::isfinite(o.d_floor)) {
    return fail(ErrorCode::kInvalidOption, strf("d_floor: %g must be >= 0", o.d_floor));
  }
  if (o.boundary_layer < 0.0 || !std::isfinite(o.boundary_layer)) {
    return fail(ErrorCode::kInvalidOption, strf("boundary_layer: %g must be >= 0", o.boundary_layer));
  }
  if (!(o.friction_share > 0.0 && o.friction_share <= 1.0)) {
    return fail(ErrorCode::kInvalidOption, strf("friction_share: %g must be in (0, 1]", o.friction_share));
  }
  if (!(o.u_max > 0.0) || !(o.y_max > 0.0)) {
    return fail(ErrorCode::kInvalidOption, "limits: u_max and y_max must be > 0");
  }
  const double t = 1.0 / o.sample_rate_hz;
  if (!std::isfinite(o.input_delay_s) || o.input_delay_s < 0.0) {
    return fail(ErrorCode::kInvalidOption,
                strf("model: input_delay_s: %g s must be a finite delay >= 0", o.input_delay_s));
  }
  const double max_delay_s = std::min(kMaxDesignDelaySamples * t, plant::kMaxInputDelayS);
  if (o.input_delay_s > max_delay_s) {
    return fail(ErrorCode::kDelayNotTolerated,
                strf("model: input_delay_s: %g s is beyond the %g s (%d samples at %g Hz) sea-design designs for",
                     o.input_delay_s, max_delay_s, static_cast<int>(std::lround(max_delay_s / t)), o.sample_rate_hz));
  }
  if (!(o.glr_window >= kMinGlrWindow && o.glr_window <= kMaxGlrWindow)) {
    return fail(ErrorCode::kInvalidOption, strf("estimator.jump_detector.window: %d is outside %d..%d", o.glr_window,
                                                kMinGlrWindow, kMaxGlrWindow));
  }
  if (!(o.glr_min_onset >= 1 && o.glr_min_onset < o.glr_window)) {
    return fail(ErrorCode::kInvalidOption,
                strf("estimator.jump_detector.min_onset: %d is outside 1..%d", o.glr_min_onset, o.glr_window - 1));
  }
  if (!(o.glr_false_alarms_per_hour > 0.0) || !std::isfinite(o.glr_false_alarms_per_hour)) {
    return fail(ErrorCode::kInvalidOption,
                strf("estimator.jump_detector.false_alarms_per_hour: %g must be > 0", o.glr_false_alarms_per_hour));
  }
  if (!(o.glr_size_precision > 0.0) || !std::isfinite(o.glr_size_precision)) {
    return fail(ErrorCode::kInvalidOption,
                strf("estimator.jump_detector.size_precision: %g must be > 0", o.glr_size_precision));
  }
  if (!(o.adc_step >= 0.0) || !std::isfinite(o.adc_step)) {
    return fail(ErrorCode::kInvalidOption, strf("estimator.adc_step_y: %g must be >= 0", o.adc_step));
  }
  const plant::FrictionLaw& fr = o.friction;
  for (const auto& [name, v] :
       {std::pair{"coulomb_positive", fr.coulomb_positive}, std::pair{"coulomb_negative", fr.coulomb_negative},
        std::pair{"stiction", fr.stiction}, std::pair{"stribeck_velocity", fr.stribeck_velocity}}) {
    if (!(v >= 0.0) || !std::isfinite(v)) {
      return fail(ErrorCode::kInvalidOption, strf("model: friction.%s: %g must be a finite value >= 0", name, v));
    }
  }
  if (o.friction_compensation == FrictionCompensation::kOn &&
      !(fr.coulomb_positive > 0.0 || fr.coulomb_negative > 0.0)) {
    return fail(ErrorCode::kInvalidOption,
                "friction_compensation: on, but the model has no Coulomb friction (model.json's friction)");
  }
  const bool eso_selected = o.estimator == device::Estimator::kKalmanEso;
  if (eso_selected && o.dob) {
    return fail(ErrorCode::kInvalidOption,
                "estimator.kind: kalman-eso estimates the disturbance itself; set dob.enabled to false");
  }
  if (eso_selected && !(o.noise_std * o.noise_std + o.adc_step * o.adc_step / 12.0 > 0.0)) {
    return fail(ErrorCode::kInvalidOption,
                "estimator.kind: kalman-eso needs the sensor noise (model.json's noise_std, "
                "robust.noise_std_y or estimator.adc_step_y)");
  }
  if (!o.q_auto) {
    if (!(o.q_cutoff_hz > 0.0)) {
      return fail(ErrorCode::kInvalidOption, strf("q_cutoff_hz: %g must be > 0", o.q_cutoff_hz));
    }
    if (o.q_cutoff_hz >= 0.1 * o.sample_rate_hz && !o.accept_high_cutoff) {
      return fail(ErrorCode::kInvalidOption,
                  strf("q_cutoff_hz: %g Hz is at or above a tenth of the sample rate (%g Hz); use "
                       "--accept-high-cutoff to accept it",
                       o.q_cutoff_hz, 0.1 * o.sample_rate_hz));
    }
  }
  if (o.ismc && o.dmax_policy == device::DmaxPolicy::kDobRatio && !o.dob && !eso_selected) {
    return fail(ErrorCode::kInvalidOption,
                "d_max: the DOB-scaled D_max needs a disturbance estimate (dob.enabled or estimator.kind kalman-eso)");
  }
  return {};
}

Result<Design> design_controller(const lti::TransferFunction& g, const DesignOptions& o) {
  if (auto valid = o.validate(); !valid) return std::unexpected(valid.error());
  const double t = 1.0 / o.sample_rate_hz;
  const int n_guess = g.normalized().order();
  if (n_guess > device::kMaxOrder) {
    return fail(ErrorCode::kInvalidModel,
                strf("model: order %d exceeds the device's maximum %d", n_guess, device::kMaxOrder));
  }
  auto nominal = design_nominal(g, o.poles.empty() ? default_poles(n_guess) : o.poles);
  if (!nominal) return std::unexpected(nominal.error());

  Design d;
  d.options = o;
  d.nominal = *nominal;
  const int n = d.nominal.plant.order();
  d.plant_d = lti::c2d_zoh(d.nominal.realization, t);
  const Eigen::MatrixXd acl = d.plant_d.A + d.plant_d.B * d.nominal.k;
  d.discrete_loop_eigs = acl.eigenvalues();
  for (Eigen::Index i = 0; i < d.discrete_loop_eigs.size(); ++i) {
    if (!(std::abs(d.discrete_loop_eigs(i)) < 1.0)) {
      return fail(ErrorCode::kUnstableDesign,
                  strf("design: discrete loop eigenvalue %.6g%+.6gi is outside the unit circle at "
                       "%g Hz (poles too fast for the rate)",
                       d.discrete_loop_eigs(i).real(), d.discrete_loop_eigs(i).imag(), o.sample_rate_hz));
    }
  }
  if (o.input_delay_s > 0.0) {
    // On the 1 ns grid the plant uses, so that a delay of whole samples is whole.
    const double samples = std::round(o.input_delay_s / t * 1e6) / 1e6;
    d.delay_samples = static_cast<int>(std::floor(samples));
    d.delay_fraction = samples - d.delay_samples;
    d.delayed_loop_radius =
        delayed_loop_radius(d.nominal.realization, d.nominal.k, t, d.delay_samples, d.delay_fraction);
    if (!(d.delayed_loop_radius < 1.0)) {
      return fail(ErrorCode::kDelayNotTolerated,
                  strf("model: input_delay_s: %g s is more than the loop tolerates: the state-feedback loop with "
                       "the delay has a discrete eigenvalue of magnitude %.6g >= 1 (slower poles tolerate more)",
                       o.input_delay_s, d.delayed_loop_radius));
    }
  }
  const Eigen::MatrixXd eye = Eigen::MatrixXd::Identity(n, n);
  const double dc = (d.plant_d.C * (eye - acl).fullPivLu().solve(d.plant_d.B))(0, 0);
  d.feedforward_d = 1.0 / dc;  // y_ss = C (I - Acl)^-1 B_d N r = r

  // State estimate.
  d.observer_poles =
      o.observer_poles.empty() ? default_observer_poles(d.nominal.poles, o.observer_pole_factor) : o.observer_poles;
  auto l = observer_gain(d.plant_d, d.observer_poles);
  if (!l) return std::unexpected(l.error());
  d.observer_l = *l;
  if (o.estimator == device::Estimator::kFilteredDerivative && n != 2) {
    return fail(ErrorCode::kInvalidOption, "observer: the filtered derivative needs a 2nd-order model");
  }
  d.derivative_pole = derivative_pole(o.derivative_cutoff_hz, t);
  const bool eso_selected = o.estimator == device::Estimator::kKalmanEso;
  {
    double r = o.noise_std * o.noise_std + o.adc_step * o.adc_step / 12.0;
    if (!(r > 0.0)) {  // not with the ESO selected (validate)
      d.eso_assumed_noise = true;
      r = 1e-8;
    }
    auto eso = kalman_eso(d.plant_d, r, o.eso_intensity);
    if (eso) {
      d.eso = *eso;
      d.eso_designed = true;
    } else if (eso_selected) {
      return fail(eso.error().code,
                  "estimator.kind: kalman-eso does not design for this plant: " + eso.error().message);
    } else {
      // Only the comparison table's ESO rows need it (e.g. a zero next to s = 0: the input disturbance is all but
      // invisible in y, and kalman_eso refuses it): leave them out.
      d.eso_error = eso.error().message;
    }
    d.glr_threshold =
        std::max(glr_threshold(o.glr_false_alarms_per_hour, o.glr_window - o.glr_min_onset, o.sample_rate_hz),
                 1.0 / (o.glr_size_precision * o.glr_size_precision));
  }

  // DOB.
  const int rel = d.nominal.plant.relative_degree();
  d.q_order = o.q_order > 0 ? o.q_order : std::max(1, rel);
  if (d.q_order < rel) {
    return fail(
        ErrorCode::kInvalidOption,
        strf("dob: Q order %d is below the plant's relative degree %d (Q/Pn would be improper)", d.q_order, rel));
  }
  d.uncertainty.plants = perturbed_plants(d.nominal.plant, o.sigmas, o.k_sigma);
  d.uncertainty.delay_s = 0.5 * t + o.computation_delay_s + o.extra_delay_s + o.input_delay_s;
  d.uncertainty.extra_dynamics = o.extra_dynamics;
  QRequirements req;
  req.required_margin = o.required_margin;
  req.noise_std = o.noise_std;
  req.noise_budget = o.noise_budget;
  req.sample_time_s = t;
  const double max_cutoff_hz = o.accept_high_cutoff ? 0.45 * o.sample_rate_hz : 0.1 * o.sample_rate_hz;
  if (o.q_auto) {
    auto m = auto_q_cutoff(d.nominal.plant, d.q_order, d.uncertainty, req, o.auto_q_min_hz, 0.999 * max_cutoff_hz);
    if (!m) return std::unexpected(m.error());
    d.q_margins = *m;
  } else {
    d.q_margins = evaluate_q(d.nominal.plant, d.q_order, o.q_cutoff_hz, d.uncertainty, req);
    if (!d.q_margins.robust_ok) {
      d.warnings.push_back(strf("Q at %g Hz: peak |Delta Q| = %.3f exceeds 1 - margin = %.3f", o.q_cutoff_hz,
                                d.q_margins.peak_delta_q, 1.0 - o.required_margin));
    }
    if (!d.q_margins.noise_ok) {
      d.warnings.push_back(strf("Q at %g Hz: noise on d_e %.3g exceeds the budget %.3g", o.q_cutoff_hz,
                                d.q_margins.noise_d_e, o.noise_budget));
    }
  }
  d.q = butterworth_q(d.q_order, d.q_margins.cutoff_hz);
  auto dob = discretize_dob(d.nominal.plant, d.q_order, d.q_margins.cutoff_hz, t);
  if (!dob) return std::unexpected(dob.error());
  d.dob = *dob;

  d.boundary_layer = o.boundary_layer > 0.0 ? o.boundary_layer : auto_boundary_layer(o, o.dmax_policy, t);
  d.friction_compensated = compensates(o.friction_compensation, o.friction);
  d.friction_share = o.friction_share;
  if (d.friction_compensated && n < 2) {
    if (o.friction_compensation == FrictionCompensation::kOn) {
      return fail(ErrorCode::kInvalidOption,
                  "friction_compensation: on, but a first-order model has no velocity state to compensate with");
    }
    d.friction_compensated = false;
    d.warnings.push_back("the model's friction is not compensated: a first-order model has no velocity state");
  }
  d.friction_measurement_var = std::max(o.noise_std * o.noise_std + o.adc_step * o.adc_step / 12.0, 1e-8);

  VariantSpec selected{"selected", o.ismc, o.dob, o.switching, o.dmax_policy, eso_selected, eso_selected && o.glr};
  d.params = variant_params(d, selected);
  if (d.friction_compensated) {
    d.friction_velocity_std = velocity_noise_std(d.params, d.friction_measurement_var);
    d.friction_band = static_cast<double>(d.params.friction_band);
    if (o.noise_std == 0.0 && o.adc_step == 0.0) {
      d.warnings.push_back("no sensor noise given: the friction compensation's band assumes noise_std = 1e-4");
    }
  }
  const device::ParamError pe = device::validate(d.params);
  if (pe != device::ParamError::kOk) {
    return fail(ErrorCode::kUnstableDesign,
                strf("design: the device refuses the parameters: %s", device::to_string(pe)));
  }
  if (d.eso_assumed_noise && d.eso_designed) {
    d.warnings.push_back("no sensor noise given: the Kalman ESO rows assume noise_std = 1e-4");
  }
  if (o.ismc && o.dmax_policy == device::DmaxPolicy::kDobRatio && o.d_floor == 0.0) {
    d.warnings.push_back(
        "D_max = ratio * |d_e| without a floor: sliding is lost while the DOB estimate is still rising");
  }
  return d;
}

std::vector<VariantSpec> comparison_variants() {
  using device::DmaxPolicy;
  using device::Switching;
  return {
      {"state feedback", false, false, Switching::kSign, DmaxPolicy::kFixed},
      {"ISMC sign", true, false, Switching::kSign, DmaxPolicy::kFixed},
      {"ISMC saturation", true, false, Switching::kSaturation, DmaxPolicy::kFixed},
      {"ISMC implicit", true, false, Switching::kImplicit, DmaxPolicy::kFixed},
      {"DOB", false, true, Switching::kSign, DmaxPolicy::kFixed},
      {"ISMC+DOB sign", true, true, Switching::kSign, DmaxPolicy::kDobRatio},
      {"ISMC+DOB saturation", true, true, Switching::kSaturation, DmaxPolicy::kDobRatio},
      {"ISMC+DOB implicit", true, true, Switching::kImplicit, DmaxPolicy::kDobRatio},
      {"ESO", false, false, Switching::kSign, DmaxPolicy::kFixed, true, false},
      {"ESO+GLR", false, false, Switching::kSign, DmaxPolicy::kFixed, true, true},
      {"ESO+GLR+ISMC implicit", true, false, Switching::kImplicit, DmaxPolicy::kDobRatio, true, true},
  };
}

std::vector<VariantSpec> comparison_variants(const Design& d) {
  std::vector<VariantSpec> all = comparison_variants();
  if (!d.eso_designed) std::erase_if(all, [](const VariantSpec& v) { return v.eso; });
  return all;
}

device::ControllerParams variant_params(const Design& d, const VariantSpec& v) {
  assert(!v.eso || d.eso_designed);  // comparison_variants(d) leaves the ESO rows out otherwise
  // Without the assert (a release build) such a row gets the observer: it never reads the missing ESO gains.
  const bool eso = v.eso && d.eso_designed;
  const DesignOptions& o = d.options;
  const int n = d.nominal.plant.order();
  device::ControllerParams p;
  p.order = static_cast<uint8_t>(n);
  p.sample_rate_hz = static_cast<uint32_t>(std::lround(o.sample_rate_hz));
  for (int i = 0; i < n; ++i) {
    const size_t ii = static_cast<size_t>(i);
    for (int j = 0; j < n; ++j) p.a_d[ii][static_cast<size_t>(j)] = static_cast<float>(d.plant_d.A(i, j));
    p.b_d[ii] = static_cast<float>(d.plant_d.B(i, 0));
    p.c[ii] = static_cast<float>(d.plant_d.C(0, i));
    p.k[ii] = static_cast<float>(d.nominal.k(i));
    p.observer_l[ii] = static_cast<float>(d.observer_l(i));
  }
  p.s_weight[static_cast<size_t>(n - 1)] = 1.0f;  // s2 = the last component (B = [0 ... 1]')
  p.feedforward = static_cast<float>(d.feedforward_d);
  // The paper's rows keep the observer when the selected design is the ESO (they carry their own DOB).
  p.estimator = eso ? device::Estimator::kKalmanEso
                    : (o.estimator == device::Estimator::kKalmanEso ? device::Estimator::kObserver : o.estimator);
  if (eso) {
    for (int i = 0; i < n; ++i) p.observer_l[static_cast<size_t>(i)] = static_cast<float>(d.eso.l(i));
    p.eso_l_d = static_cast<float>(d.eso.l(n));
    p.glr_enabled = v.glr;
    p.glr_window = static_cast<uint8_t>(o.glr_window);
    p.glr_min_onset = static_cast<uint8_t>(o.glr_min_onset);
    p.glr_threshold = static_cast<float>(d.glr_threshold);
    p.glr_innovation_var = static_cast<float>(d.eso.innovation_var);
    p.glr_min_size = static_cast<float>(glr_min_size(o, v.ismc, v.dmax_policy));
  }
  p.deriv_pole = static_cast<float>(d.derivative_pole);
  p.ismc_enabled = v.ismc;
  p.switching = v.switching;
  p.dmax_policy = v.dmax_policy;
  p.d_max = static_cast<float>(o.d_max);
  p.dob_ratio = static_cast<float>(o.dob_ratio);
  p.d_floor = static_cast<float>(o.d_floor);
  const double layer =
      v.switching == device::Switching::kSaturation && v.name != "selected"
          ? (o.boundary_layer > 0.0 ? o.boundary_layer : auto_boundary_layer(o, v.dmax_policy, 1.0 / o.sample_rate_hz))
          : d.boundary_layer;
  p.boundary_layer = static_cast<float>(layer);
  p.dob_enabled = v.dob && !eso;
  p.q_u = d.dob.q_u;
  p.q_over_pn = d.dob.q_over_pn;
  p.u_max = static_cast<float>(o.u_max);
  p.y_max = static_cast<float>(o.y_max);
  if (d.friction_compensated) {
    p = with_friction_compensation(p, o.friction, d.friction_measurement_var, d.friction_share);
  }
  return p;
}

}  // namespace sea::design
