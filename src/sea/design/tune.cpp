#include "sea/design/tune.hpp"

#include <algorithm>
#include <cmath>
#include <nlopt.hpp>

#include "sea/lti/strf.hpp"

namespace sea::design {
namespace {

constexpr double kPenalty = 1e6;

}  // namespace

double tune_cost(const Design& d, const std::vector<PlantCase>& plants, const Scenario& scenario,
                 double chatter_weight) {
  double cost = 0.0;
  if (!d.q_margins.robust_ok || !d.q_margins.noise_ok) cost += kPenalty;
  for (const auto& pc : plants) {
    const Metrics m = trace_metrics(simulate_loop(d.params, pc.config, scenario));
    cost += m.max_abs_e + chatter_weight * m.hf_rms_u;
    if (m.saturation_time_s > 0.0) cost += kPenalty;
    if (!std::isfinite(m.max_abs_e)) cost += kPenalty;
  }
  return cost;
}

Result<TuneResult> tune_design(const lti::TransferFunction& g, const DesignOptions& base,
                               const std::vector<PlantCase>& plants, const Scenario& scenario, const TuneOptions& t) {
  if (plants.empty()) return fail(ErrorCode::kInvalidOption, "tune: no plants to predict on");
  const double q_cap = base.force ? 0.45 * base.sample_rate_hz : 0.0999 * base.sample_rate_hz;
  const double q_hi = std::min(t.q_max_hz, q_cap);
  if (!(t.q_min_hz > 0.0) || !(q_hi > t.q_min_hz) || t.floor_max < 0.0) {
    return fail(ErrorCode::kInvalidOption,
                strf("tune: bad bounds (Q %g..%g Hz, floor 0..%g)", t.q_min_hz, q_hi, t.floor_max));
  }
  auto start = design_controller(g, base);
  if (!start) return std::unexpected(start.error());

  TuneResult res;
  res.before_q_hz = start->q_margins.cutoff_hz;
  res.before_floor = base.d_floor;
  res.before_cost = tune_cost(*start, plants, scenario, t.chatter_weight);
  res.design = *start;
  res.q_hz = res.before_q_hz;
  res.floor = res.before_floor;
  res.cost = res.before_cost;

  struct Ctx {
    const lti::TransferFunction* g;
    const DesignOptions* base;
    const std::vector<PlantCase>* plants;
    const Scenario* scenario;
    const TuneOptions* t;
    TuneResult* best;
    double lq0, lq1;
  } ctx{&g, &base, &plants, &scenario, &t, &res, std::log(t.q_min_hz), std::log(q_hi)};

  auto objective = [](const std::vector<double>& x, std::vector<double>&, void* data) -> double {
    Ctx* c = static_cast<Ctx*>(data);
    DesignOptions o = *c->base;
    o.q_auto = false;
    o.q_cutoff_hz = std::exp(c->lq0 + std::clamp(x[0], 0.0, 1.0) * (c->lq1 - c->lq0));
    o.d_floor = std::clamp(x[1], 0.0, 1.0) * c->t->floor_max;
    auto d = design_controller(*c->g, o);
    ++c->best->evaluations;
    if (!d) return 2.0 * kPenalty;
    const double cost = tune_cost(*d, *c->plants, *c->scenario, c->t->chatter_weight);
    if (cost < c->best->cost) {
      c->best->cost = cost;
      c->best->q_hz = o.q_cutoff_hz;
      c->best->floor = o.d_floor;
      c->best->design = *d;
    }
    return cost;
  };
  nlopt::opt opt(nlopt::LN_BOBYQA, 2);
  opt.set_lower_bounds(std::vector<double>{0.0, 0.0});
  opt.set_upper_bounds(std::vector<double>{1.0, 1.0});
  opt.set_min_objective(objective, &ctx);
  opt.set_maxeval(t.max_evaluations);
  opt.set_xtol_abs(1e-3);
  const double q0 = std::clamp(res.before_q_hz, t.q_min_hz, q_hi);
  std::vector<double> x{(std::log(q0) - ctx.lq0) / (ctx.lq1 - ctx.lq0),
                        t.floor_max > 0.0 ? std::clamp(base.d_floor / t.floor_max, 0.0, 1.0) : 0.0};
  double f = 0.0;
  try {
    opt.optimize(x, f);
  } catch (const std::exception&) {
    // NLopt stops on roundoff or the evaluation limit; the best point seen is kept in res either way.
  }
  return res;
}

}  // namespace sea::design
