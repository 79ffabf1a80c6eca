#include "sea/design/front.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>

namespace sea::design {
namespace {

// a dominates b: no worse on both axes and strictly better on one (rel: by more than this fraction).
bool dominates(const Metrics& a, const Metrics& b, double rel) {
  const bool no_worse = a.max_abs_e <= b.max_abs_e * (1.0 + rel) && a.hf_rms_u <= b.hf_rms_u * (1.0 + rel);
  const bool better = a.max_abs_e < b.max_abs_e * (1.0 - rel) || a.hf_rms_u < b.hf_rms_u * (1.0 - rel);
  return no_worse && better;
}

DesignOptions with_q(DesignOptions o, double hz) {
  // The Butterworth DOB families estimate the state with the observer: the Kalman ESO is its own family.
  if (o.estimator == device::Estimator::kKalmanEso) o.estimator = device::Estimator::kObserver;
  o.dob = true;
  o.q_auto = false;
  o.q_cutoff_hz = hz;
  return o;
}

}  // namespace

FrontFamily paper_family(const DesignOptions& base, std::vector<double> q_cutoffs_hz) {
  DesignOptions b = base;
  b.ismc = true;
  b.switching = device::Switching::kSign;
  b.boundary_layer = 0.0;
  b.dmax_policy = device::DmaxPolicy::kDobRatio;
  b.dob_ratio = 0.15;
  b.d_floor = 0.0;
  b.q_order = 0;
  return {"paper ISMC+DOB", "Q cutoff Hz", b, with_q, std::move(q_cutoffs_hz)};
}

FrontFamily implicit_family(const DesignOptions& base, double d_floor, std::vector<double> q_cutoffs_hz) {
  DesignOptions b = base;
  b.ismc = true;
  b.switching = device::Switching::kImplicit;
  b.dmax_policy = device::DmaxPolicy::kDobRatio;
  b.d_floor = d_floor;
  return {"implicit, D floor " + std::to_string(static_cast<int>(std::lround(d_floor))), "Q cutoff Hz", b, with_q,
          std::move(q_cutoffs_hz)};
}

FrontFamily eso_family(const DesignOptions& base, bool jump_detector, std::vector<double> intensities) {
  constexpr double kDefaultEsoD = 60.0;
  const bool base_is_eso = base.estimator == device::Estimator::kKalmanEso && !base.dob && base.ismc &&
                           base.dmax_policy == device::DmaxPolicy::kFixed;
  DesignOptions b = base;
  b.estimator = device::Estimator::kKalmanEso;
  b.dob = false;
  b.glr = jump_detector;
  b.ismc = true;
  b.switching = device::Switching::kSaturation;
  b.boundary_layer = 0.0;
  b.dmax_policy = device::DmaxPolicy::kFixed;
  b.d_max = base_is_eso ? base.d_max : kDefaultEsoD;
  auto with_intensity = [](DesignOptions o, double q) {
    o.eso_intensity = q;
    return o;
  };
  const std::string d_text = std::to_string(static_cast<int>(std::lround(b.d_max)));
  return {jump_detector ? "ESO+jump detector, D " + d_text : "ESO (linear), D " + d_text, "intensity u^2/s", b,
          with_intensity, std::move(intensities)};
}

FrontPoint evaluate_design(const Design& d, const std::vector<PlantCase>& plants, const Scenario& scenario,
                           double spread) {
  assert(!plants.empty());
  FrontPoint p;
  p.designed = true;
  p.dob = d.options.dob;
  if (d.options.estimator == device::Estimator::kKalmanEso) {
    // The nominal plant's row gives the axes and the bounded / saturation verdicts; the others the robustness.
    const RobustnessCheck c = robustness_on_plants(d, plants, scenario, spread);
    p.metrics = c.plants.front().metrics;
    p.bounded = c.plants.front().bounded;
    p.robust_ok = true;
    p.spread = 1.0;
    for (size_t i = 1; i < c.plants.size(); ++i) {
      if (p.metrics.max_abs_e > 0.0) {
        p.spread = std::max(p.spread, c.plants[i].metrics.max_abs_e / p.metrics.max_abs_e);
      }
      if (c.plants[i].ok || !p.robust_ok) continue;
      p.robust_ok = false;
      p.robust_broken = plants[i].name + ": " + c.plants[i].broken;
    }
  } else {
    // Robust stability of the DOB loop is a constraint only where a DOB is in the loop.
    p.robust_ok = !d.options.dob || d.q_margins.robust_ok;
    p.peak_delta_q = d.options.dob ? d.q_margins.peak_delta_q : 0.0;
    const Trace tr = simulate_loop(d.params, plants.front().config, scenario);
    p.metrics = trace_metrics(tr);
    p.bounded = trace_bounded(tr, d.options.y_max);
  }
  p.feasible = p.robust_ok && p.bounded && p.metrics.saturation_time_s == 0.0;
  return p;
}

void mark_non_dominated(Front& front) {
  auto& pts = front.points;
  for (auto& p : pts) {
    p.family_front = p.feasible;
    p.overall_front = p.feasible;
    if (!p.feasible) continue;
    for (const auto& q : pts) {
      if (&q == &p || !q.feasible || !dominates(q.metrics, p.metrics, 0.0)) continue;
      p.overall_front = false;
      if (q.family == p.family) p.family_front = false;
    }
  }
}

Front compute_front(const lti::TransferFunction& g, std::vector<FrontFamily> families,
                    const std::vector<PlantCase>& plants, const Scenario& scenario, double spread) {
  Front front;
  front.families = std::move(families);
  for (size_t f = 0; f < front.families.size(); ++f) {
    const FrontFamily& fam = front.families[f];
    for (double v : fam.values) {
      auto d = design_controller(g, fam.apply(fam.base, v));
      FrontPoint p;
      if (d) {
        p = evaluate_design(*d, plants, scenario, spread);
      } else {
        p.error = d.error().message;
      }
      p.family = f;
      p.value = v;
      front.points.push_back(std::move(p));
    }
  }
  mark_non_dominated(front);
  return front;
}

bool dominated_by_front(const Front& front, const Metrics& m, double rel) {
  return std::any_of(front.points.begin(), front.points.end(),
                     [&](const FrontPoint& p) { return p.feasible && dominates(p.metrics, m, rel); });
}

}  // namespace sea::design
