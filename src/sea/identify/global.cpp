#include "sea/identify/global.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <nlopt.hpp>
#include <numbers>
#include <vector>

#include "sea/lti/polynomial.hpp"

namespace sea::identify {
namespace {

struct Search {
  const OeSimulator* sim = nullptr;
  const Eigen::VectorXd* y = nullptr;
  double yty = 1.0;
  int evaluations = 0;
  double best_ssr = std::numeric_limits<double>::infinity();
  Eigen::VectorXd best_theta;
  double best_level = 0.0;
  std::vector<double> best_v;
};

Eigen::VectorXd den_from(const std::vector<double>& v, int n) {
  Eigen::VectorXd den = Eigen::VectorXd::Ones(1);
  for (int q = 0; q + 1 < n; q += 2) {
    const double w = std::exp(v[static_cast<size_t>(q)]);
    const double z = std::exp(v[static_cast<size_t>(q + 1)]);
    Eigen::VectorXd f(3);
    f << 1.0, 2.0 * z * w, w * w;
    den = lti::poly_mul(den, f);
  }
  if (n % 2 == 1) {
    Eigen::VectorXd f(2);
    f << 1.0, std::exp(v[static_cast<size_t>(n - 1)]);
    den = lti::poly_mul(den, f);
  }
  return den;
}

// SSR of the best numerator for the poles in v; records the best theta seen.
double objective(const std::vector<double>& v, std::vector<double>& /*grad*/, void* data) {
  auto* s = static_cast<Search*>(data);
  ++s->evaluations;
  const OeStructure& st = s->sim->structure();
  const int n = st.num_a();  // the fitted poles; the integrators' are fixed at the origin
  const int nb = st.num_b();
  const Eigen::VectorXd den = den_from(v, n);
  if (!den.allFinite() || !is_stable(den)) return std::numeric_limits<double>::max();
  Eigen::MatrixXd g;
  Eigen::VectorXd c;
  if (!s->sim->basis_normal_equations(with_integrators(den, st.integrators), *s->y, &g, &c))
    return std::numeric_limits<double>::max();
  Eigen::VectorXd scale = g.diagonal().cwiseMax(1e-300).cwiseSqrt().cwiseInverse();
  const Eigen::MatrixXd gs = scale.asDiagonal() * g * scale.asDiagonal();
  const Eigen::LDLT<Eigen::MatrixXd> ldlt(gs);
  if (ldlt.info() != Eigen::Success) return std::numeric_limits<double>::max();
  // [b_asc, (level), (free response)]: the nuisance columns of the structure (oe_model.hpp).
  const Eigen::VectorXd b_asc = scale.asDiagonal() * ldlt.solve(scale.asDiagonal() * c);
  // |X b - y|^2 = y^T y - 2 b^T X^T y + b^T X^T X b.
  const double ssr = std::max(0.0, s->yty - 2.0 * b_asc.dot(c) + b_asc.dot(g * b_asc));
  if (!std::isfinite(ssr)) return std::numeric_limits<double>::max();
  if (ssr < s->best_ssr) {
    s->best_ssr = ssr;
    s->best_v = v;
    s->best_theta.resize(nb + n);
    for (int j = 0; j < nb; ++j) s->best_theta(j) = b_asc(nb - 1 - j);
    s->best_theta.tail(n) = den.tail(n);
    s->best_level = st.estimate_output_level ? b_asc(nb) : 0.0;
  }
  return ssr / s->yty;  // normalized so NLopt's tolerances mean the same for any signal size
}

}  // namespace

Result<GlobalResult> global_pole_search(const OeSimulator& sim, const Eigen::VectorXd& y,
                                        const GlobalOptions& options) {
  const int n = sim.structure().num_a();
  const double t = sim.sample_time_s();
  const double record_s = static_cast<double>(sim.num_samples()) * t;
  const double w_lo = 0.5 * 2.0 * std::numbers::pi / record_s;
  const double w_hi = std::numbers::pi / t;
  std::vector<double> lb(static_cast<size_t>(n)), ub(static_cast<size_t>(n));
  for (int q = 0; q < n; ++q) {
    const bool is_damping = (q % 2 == 1) && !(n % 2 == 1 && q == n - 1);
    lb[static_cast<size_t>(q)] = is_damping ? std::log(options.min_damping) : std::log(w_lo);
    ub[static_cast<size_t>(q)] = is_damping ? std::log(options.max_damping) : std::log(w_hi);
  }
  Search search;
  search.sim = &sim;
  search.y = &y;
  search.yty = std::max(y.squaredNorm(), 1e-300);
  const int budget = options.max_evaluations > 0 ? options.max_evaluations : std::max(200, 100 * n);
  std::vector<double> v(static_cast<size_t>(n));
  for (size_t q = 0; q < v.size(); ++q) v[q] = 0.5 * (lb[q] + ub[q]);
  double f = 0.0;
  try {
    nlopt::opt direct(nlopt::GN_DIRECT_L, static_cast<unsigned>(n));
    direct.set_lower_bounds(lb);
    direct.set_upper_bounds(ub);
    direct.set_min_objective(objective, &search);
    direct.set_maxeval(budget);
    direct.optimize(v, f);
  } catch (const std::exception&) {
    // DIRECT stops by exception on some budgets/roundoff; the best point seen is still recorded
    // below.
  }
  // Polish the best DIRECT point locally (BOBYQA, derivative-free, inside the same bounds).
  if (search.best_theta.size() > 0 && options.polish_evaluations > 0) {
    v = search.best_v;
    try {
      nlopt::opt local(nlopt::LN_BOBYQA, static_cast<unsigned>(n));
      local.set_lower_bounds(lb);
      local.set_upper_bounds(ub);
      local.set_min_objective(objective, &search);
      local.set_maxeval(options.polish_evaluations);
      local.set_xtol_rel(1e-6);
      local.optimize(v, f);
    } catch (const std::exception&) {
    }
  }
  if (search.best_theta.size() == 0) {
    return fail(ErrorCode::kDidNotConverge, "global search: no pole set gave a finite least-squares fit");
  }
  return GlobalResult{.theta = search.best_theta,
                      .output_level = search.best_level,
                      .ssr = search.best_ssr,
                      .evaluations = search.evaluations};
}

}  // namespace sea::identify
