#include "sea/design/nominal_design.hpp"

#include <algorithm>
#include <cmath>

#include "sea/base/format.hpp"
#include "sea/lti/polynomial.hpp"
#include "sea/lti/realization.hpp"

namespace sea::design {

Result<lti::TransferFunction> check_model(const lti::TransferFunction& g_in) {
  if (g_in.den.size() < 2) return fail(ErrorCode::kInvalidModel, "model: the denominator must have order >= 1");
  for (Eigen::Index i = 0; i < g_in.num.size(); ++i) {
    if (!std::isfinite(g_in.num(i))) return fail(ErrorCode::kInvalidModel, "model: non-finite numerator");
  }
  for (Eigen::Index i = 0; i < g_in.den.size(); ++i) {
    if (!std::isfinite(g_in.den(i))) return fail(ErrorCode::kInvalidModel, "model: non-finite denominator");
  }
  if (g_in.den(0) == 0.0) return fail(ErrorCode::kInvalidModel, "model: leading denominator coefficient is 0");
  const lti::TransferFunction g = g_in.normalized();
  if (g.num.size() == 0 || g.num.cwiseAbs().maxCoeff() == 0.0) {
    return fail(ErrorCode::kInvalidModel, "model: the numerator is zero (no gain from u to y)");
  }
  if (g.relative_degree() < 1) {
    return fail(ErrorCode::kInvalidModel,
                strf("model: must be strictly proper (relative degree %d), a force sensor behind a "
                     "spring has no direct feedthrough",
                     g.relative_degree()));
  }
  const Eigen::VectorXcd p = lti::poles(g);
  for (Eigen::Index i = 0; i < p.size(); ++i) {
    if (p(i) == 0.0 || g.den(g.den.size() - 1) == 0.0) {  // an exact zero constant term: sea-identify --integrators
      return fail(ErrorCode::kInvalidModel,
                  "model: pole 0 (an integrator at s = 0, as sea-identify --integrators fits for a motor's force "
                  "-> position): the ISMC + DOB design needs a stable plant with a finite DC gain; it cannot "
                  "design for an integrating one");
    }
    if (!(p(i).real() < 0.0)) {
      return fail(ErrorCode::kInvalidModel,
                  strf("model: pole %.6g%+.6gi is not in the open left half plane (an unstable or "
                       "marginal fit of a stable SEA: check the identification)",
                       p(i).real(), p(i).imag()));
    }
  }
  const Eigen::VectorXcd z = lti::zeros(g);
  for (Eigen::Index i = 0; i < z.size(); ++i) {
    for (Eigen::Index j = 0; j < p.size(); ++j) {
      if (std::abs(z(i) - p(j)) <= 1e-8 * (1.0 + std::abs(p(j)))) {
        return fail(ErrorCode::kInvalidModel,
                    strf("model: zero and pole cancel at %.6g%+.6gi (that mode is uncontrollable or "
                         "unobservable)",
                         p(j).real(), p(j).imag()));
      }
    }
  }
  return g;
}

Result<Eigen::VectorXcd> check_poles(const std::vector<std::complex<double>>& poles, int order) {
  if (static_cast<int>(poles.size()) != order) {
    return fail(ErrorCode::kInvalidPoles, strf("poles: %d given, the plant has order %d (give exactly %d)",
                                               static_cast<int>(poles.size()), order, order));
  }
  Eigen::VectorXcd out(order);
  for (int i = 0; i < order; ++i) {
    const std::complex<double> p = poles[static_cast<size_t>(i)];
    if (!std::isfinite(p.real()) || !std::isfinite(p.imag())) {
      return fail(ErrorCode::kInvalidPoles, strf("poles: pole %d is not finite", i + 1));
    }
    if (!(p.real() < 0.0)) {
      return fail(ErrorCode::kInvalidPoles,
                  strf("poles: %g%+gi is not in the open left half plane", p.real(), p.imag()));
    }
    if (p.imag() != 0.0) {
      int conj = 0;
      int same = 0;
      for (const auto& q : poles) {
        if (std::abs(q - std::conj(p)) <= 1e-9 * std::abs(p)) ++conj;
        if (std::abs(q - p) <= 1e-9 * std::abs(p)) ++same;
      }
      if (conj < same) {
        return fail(ErrorCode::kInvalidPoles, strf("poles: complex pole %g%+gi has no conjugate", p.real(), p.imag()));
      }
    }
    out(i) = p;
  }
  return out;
}

Result<NominalDesign> design_nominal(const lti::TransferFunction& g_in,
                                     const std::vector<std::complex<double>>& poles) {
  auto g = check_model(g_in);
  if (!g) return std::unexpected(g.error());
  const int n = g->order();
  auto p = check_poles(poles, n);
  if (!p) return std::unexpected(p.error());

  NominalDesign d;
  d.plant = *g;
  d.realization = lti::controllable_canonical(*g);
  d.poles = *p;
  d.closed_loop_char = lti::poly_from_roots(*p);  // [1, alpha_{n-1}, ..., alpha_0]
  // Companion form: the last row of A is -[a0 ... a_{n-1}]; A + B K has last row -a + K, so K_i = a_i - alpha_i
  // (i = 0 .. n-1 in ascending power order).
  const Eigen::VectorXd& den = d.plant.den;  // [1, a_{n-1}, ..., a0]
  d.k = Eigen::RowVectorXd(n);
  for (int i = 0; i < n; ++i) d.k(i) = den(n - i) - d.closed_loop_char(n - i);
  // Controllability of the realization (always full rank for a companion form; checked anyway).
  const Eigen::MatrixXd& a = d.realization.A;
  const Eigen::MatrixXd& b = d.realization.B;
  Eigen::MatrixXd ctrb(n, n);
  Eigen::MatrixXd col = b;
  for (int i = 0; i < n; ++i) {
    ctrb.col(i) = col;
    col = a * col;
  }
  if (Eigen::FullPivLU<Eigen::MatrixXd>(ctrb).rank() < n) {
    return fail(ErrorCode::kInvalidModel, "model: the realization is not controllable");
  }
  const Eigen::MatrixXd acl = a + b * d.k;
  const double dc = (d.realization.C * acl.fullPivLu().solve(b))(0, 0);
  if (!std::isfinite(dc) || std::fabs(dc) < 1e-300) {
    return fail(ErrorCode::kNumerical, "design: the loop has no DC gain from r to y (zero at the origin)");
  }
  d.feedforward = -1.0 / dc;
  return d;
}

std::vector<std::complex<double>> default_poles(int order) {
  std::vector<std::complex<double>> p;
  p.reserve(static_cast<size_t>(std::max(order, 0)));
  for (int i = 0; i < order; ++i) p.emplace_back(-4.0 - static_cast<double>(i), 0.0);
  return p;
}

}  // namespace sea::design
