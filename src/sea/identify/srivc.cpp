#include "sea/identify/srivc.hpp"

#include <algorithm>
#include <array>
#include <cassert>
#include <cmath>
#include <limits>
#include <numbers>
#include <optional>
#include <string>

#include "sea/identify/oe_model.hpp"
#include "sea/lti/discretize.hpp"

namespace sea::identify {
namespace {

// (s + lambda)^n, descending powers.
Eigen::VectorXd binomial_den(int n, double lambda) {
  std::array<double, kMaxOrder + 1> c{};
  c[0] = 1.0;
  for (int k = 0; k < n; ++k) {  // multiply by (s + lambda)
    for (int i = k + 1; i >= 1; --i) {
      c[static_cast<size_t>(i)] += lambda * c[static_cast<size_t>(i - 1)];
    }
  }
  return Eigen::Map<const Eigen::VectorXd>(c.data(), n + 1);
}

// Exact discretization of the state-variable filter 1/A(s) for a held input (phi, g0: ZOH) and for
// a linearly interpolated one (g1 multiplies w_k, g2 the increment w_{k+1} - w_k: FOH).
struct FilterMatrices {
  std::array<double, size_t{kMaxOrder} * kMaxOrder> phi{};  // row-major n x n (stride kMaxOrder)
  std::array<double, kMaxOrder> g0{}, g1{}, g2{};
  std::array<double, kMaxOrder> a{};  // a[i]: coefficient of s^i in A
};

FilterMatrices filter_matrices(const Eigen::VectorXd& den, double t) {
  const int n = static_cast<int>(den.size()) - 1;
  Eigen::MatrixXd m = Eigen::MatrixXd::Zero(n + 2, n + 2);
  for (int i = 0; i + 1 < n; ++i) m(i, i + 1) = 1.0;
  FilterMatrices f;
  for (int i = 0; i < n; ++i) {
    f.a[static_cast<size_t>(i)] = den(n - i);
    m(n - 1, i) = -den(n - i);
  }
  m(n - 1, n) = 1.0;
  m(n, n + 1) = 1.0 / t;
  // exp of the (n+2) FOH block: its top-left (n+1) block is the ZOH exponential, so one expm gives
  // both.
  const Eigen::MatrixXd e = expm_balanced(m * t, n);
  for (int r = 0; r < n; ++r) {
    for (int c = 0; c < n; ++c) f.phi[static_cast<size_t>(r * kMaxOrder + c)] = e(r, c);
    f.g0[static_cast<size_t>(r)] = e(r, n);
    f.g1[static_cast<size_t>(r)] = e(r, n);
    f.g2[static_cast<size_t>(r)] = e(r, n + 1);
  }
  return f;
}

template <int N>
inline void step_filter(const FilterMatrices& f, std::array<double, N>* z, double w, double dw, bool zoh) {
  std::array<double, N> zn;
  for (int r = 0; r < N; ++r) {
    double s = zoh ? f.g0[r] * w : f.g1[r] * w + f.g2[r] * dw;
    for (int c = 0; c < N; ++c) s += f.phi[r * kMaxOrder + c] * (*z)[c];
    zn[r] = s;
  }
  *z = zn;
}

// Normal (or IV) equations of one SRIVC pass, accumulated in one sweep over the data without
// storing the filtered signals: lhs = sum zeta phi^T, rhs = sum zeta t, norm2 = sum phi_j^2. With
// an instrument the model B/A_f (A_f the filter, b given ascending) is simulated in the same sweep
// (x_hat, ZOH, exact) and filtered like y.
struct Normal {
  Eigen::MatrixXd lhs;
  Eigen::VectorXd rhs;
  Eigen::VectorXd norm2;
};

template <int N>
Normal accumulate(const FilterMatrices& f, const Eigen::VectorXd& y, const Eigen::VectorXd& u, int delay, int m,
                  const double* b_asc) {
  const int p = N + m + 1;
  const bool iv = b_asc != nullptr;
  std::array<double, N> zy{}, zu{}, zx{}, xs{};
  std::array<double, size_t{2} * kMaxOrder> phi{}, zeta{};
  Eigen::MatrixXd lhs = Eigen::MatrixXd::Zero(p, p);
  Eigen::VectorXd rhs = Eigen::VectorXd::Zero(p);
  Eigen::VectorXd norm2 = Eigen::VectorXd::Zero(p);
  const Eigen::Index len = y.size();
  double xhat = 0.0;
  for (Eigen::Index k = 0; k < len; ++k) {
    const double yk = y(k);
    double t = yk;
    for (int i = 0; i < N; ++i) t -= f.a[i] * zy[i];
    for (int j = 0; j <= m; ++j) phi[j] = zu[m - j];
    for (int j = 0; j < N; ++j) phi[m + 1 + j] = -zy[N - 1 - j];
    if (iv) {
      for (int j = 0; j <= m; ++j) zeta[j] = phi[j];
      for (int j = 0; j < N; ++j) zeta[m + 1 + j] = -zx[N - 1 - j];
    }
    const std::array<double, size_t{2}* kMaxOrder>& z = iv ? zeta : phi;
    for (int r = 0; r < p; ++r) {
      rhs(r) += z[r] * t;
      norm2(r) += phi[r] * phi[r];
      for (int c = 0; c < p; ++c) lhs(r, c) += z[r] * phi[c];
    }
    const double uk = k >= delay ? u(k - delay) : 0.0;
    const double dy = k + 1 < len ? y(k + 1) - yk : 0.0;
    step_filter<N>(f, &zy, yk, dy, false);
    step_filter<N>(f, &zu, uk, 0.0, true);
    if (iv) {
      step_filter<N>(f, &xs, uk, 0.0, true);  // the model 1/A_f driven by u: x_hat = b . xs
      double xn = 0.0;
      for (int j = 0; j <= m; ++j) xn += b_asc[j] * xs[j];
      step_filter<N>(f, &zx, xhat, xn - xhat, false);
      xhat = xn;
    }
  }
  return Normal{lhs, rhs, norm2};
}

Normal accumulate_n(int n, const FilterMatrices& f, const Eigen::VectorXd& y, const Eigen::VectorXd& u, int delay,
                    int m, const double* b_asc) {
  switch (n) {
    case 1: return accumulate<1>(f, y, u, delay, m, b_asc);
    case 2: return accumulate<2>(f, y, u, delay, m, b_asc);
    case 3: return accumulate<3>(f, y, u, delay, m, b_asc);
    case 4: return accumulate<4>(f, y, u, delay, m, b_asc);
    case 5: return accumulate<5>(f, y, u, delay, m, b_asc);
    case 6: return accumulate<6>(f, y, u, delay, m, b_asc);
    case 7: return accumulate<7>(f, y, u, delay, m, b_asc);
    default: return accumulate<8>(f, y, u, delay, m, b_asc);
  }
}

// theta = [b_m..b_0, a_{n-1}..a_0] from the accumulated equations, columns scaled to unit norm
// first so coefficients of very different size do not spoil the conditioning.
Result<Eigen::VectorXd> solve_normal(const Normal& eq) {
  const Eigen::Index p = eq.rhs.size();
  Eigen::VectorXd scale(p);
  for (Eigen::Index j = 0; j < p; ++j) {
    const double nrm2 = eq.norm2(j);
    if (!(nrm2 > 0.0) || !std::isfinite(nrm2)) {
      return fail(ErrorCode::kNumerical,
                  "initial estimate: a regressor is zero or not finite (the input does not excite the "
                  "model structure)");
    }
    scale(j) = 1.0 / std::sqrt(nrm2);
  }
  const Eigen::MatrixXd lhs = scale.asDiagonal() * eq.lhs * scale.asDiagonal();
  const Eigen::VectorXd rhs = scale.asDiagonal() * eq.rhs;
  Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(lhs);
  qr.setThreshold(1e-12);
  if (qr.rank() < p) {
    return fail(ErrorCode::kNumerical, "initial estimate: the regression is singular (rank " +
                                           std::to_string(qr.rank()) + " < " + std::to_string(p) +
                                           "): the input does not excite this many parameters");
  }
  Eigen::VectorXd theta = scale.asDiagonal() * qr.solve(rhs);
  if (!theta.allFinite()) {
    return fail(ErrorCode::kNumerical, "initial estimate: the regression produced non-finite values");
  }
  return theta;
}

Eigen::VectorXd den_of(const Eigen::VectorXd& theta, int n, int m) {
  Eigen::VectorXd den(n + 1);
  den(0) = 1.0;
  den.tail(n) = theta.segment(m + 1, n);
  return den;
}

std::optional<Error> check_sizes(const Dataset& data, int poles, int zeros, int delay) {
  assert(poles >= 1 && poles <= kMaxOrder && zeros >= 0 && zeros < poles && delay >= 0);
  assert(data.u.size() == data.y.size() && data.sample_time_s > 0.0);
  const Eigen::Index need = 10 * static_cast<Eigen::Index>(poles + zeros + 1);
  if (data.size() - delay < need) {
    return Error{ErrorCode::kTooFewSamples, "initial estimate: " + std::to_string(data.size()) +
                                                " samples with a delay of " + std::to_string(delay) +
                                                " leave fewer than " + std::to_string(need) + " for " +
                                                std::to_string(poles + zeros + 1) + " parameters"};
  }
  if (data.u.cwiseAbs().maxCoeff() == 0.0) {
    return Error{ErrorCode::kNotExcited, "initial estimate: the input is zero"};
  }
  return std::nullopt;
}

}  // namespace

double default_filter_cutoff_rad_s(const Dataset& data) {
  const double t = data.sample_time_s;
  const Eigen::Index len = data.size();
  const double lo = 20.0 * std::numbers::pi / (static_cast<double>(len) * t);
  const double hi = 0.2 * std::numbers::pi / t;
  double num = 0.0;
  for (Eigen::Index k = 1; k < len; ++k) {
    const double du = (data.u(k) - data.u(k - 1)) / t;
    num += du * du;
  }
  const double den = data.u.squaredNorm();
  double w = den > 0.0 ? std::sqrt(num / den) : lo;
  if (!std::isfinite(w)) w = hi;
  return std::clamp(w, std::min(lo, hi), hi);
}

Eigen::MatrixXd state_variable_filter(const Eigen::VectorXd& w, const Eigen::VectorXd& den, double sample_time_s,
                                      bool zoh) {
  const int n = static_cast<int>(den.size()) - 1;
  assert(n >= 1 && n <= kMaxOrder && den(0) == 1.0);
  const int size = zoh ? n + 1 : n + 2;
  Eigen::MatrixXd m = Eigen::MatrixXd::Zero(size, size);
  for (int i = 0; i + 1 < n; ++i) m(i, i + 1) = 1.0;
  std::array<double, kMaxOrder> a{};  // a[i]: coefficient of s^i
  for (int i = 0; i < n; ++i) {
    a[static_cast<size_t>(i)] = den(n - i);
    m(n - 1, i) = -den(n - i);
  }
  m(n - 1, n) = 1.0;
  if (!zoh) m(n, n + 1) = 1.0 / sample_time_s;
  const Eigen::MatrixXd e = expm_balanced(m * sample_time_s, n);
  std::array<double, size_t{kMaxOrder} * kMaxOrder> phi{};
  std::array<double, kMaxOrder> g1{}, g2{};
  for (int r = 0; r < n; ++r) {
    for (int c = 0; c < n; ++c) phi[static_cast<size_t>(r * kMaxOrder + c)] = e(r, c);
    g1[static_cast<size_t>(r)] = e(r, n);
    g2[static_cast<size_t>(r)] = zoh ? 0.0 : e(r, n + 1);
  }
  const Eigen::Index len = w.size();
  Eigen::MatrixXd out(len, n + 1);
  std::array<double, kMaxOrder> x{};
  for (Eigen::Index k = 0; k < len; ++k) {
    const double wk = w(k);
    double top = wk;
    for (int i = 0; i < n; ++i) {
      out(k, i) = x[static_cast<size_t>(i)];
      top -= a[static_cast<size_t>(i)] * x[static_cast<size_t>(i)];
    }
    out(k, n) = top;
    const double dw = k + 1 < len ? w(k + 1) - wk : 0.0;
    std::array<double, kMaxOrder> xn{};
    for (int r = 0; r < n; ++r) {
      double s = g1[static_cast<size_t>(r)] * wk + g2[static_cast<size_t>(r)] * dw;
      for (int c = 0; c < n; ++c) s += phi[static_cast<size_t>(r * kMaxOrder + c)] * x[static_cast<size_t>(c)];
      xn[static_cast<size_t>(r)] = s;
    }
    x = xn;
  }
  return out;
}

Result<SrivcResult> srivc(const Dataset& data, int poles, int zeros, int delay_samples, const SrivcOptions& options) {
  if (auto err = check_sizes(data, poles, zeros, delay_samples)) return std::unexpected(*err);
  const int n = poles;
  const int m = zeros;
  const double t = data.sample_time_s;
  const double lambda =
      options.filter_cutoff_rad_s > 0.0 ? options.filter_cutoff_rad_s : default_filter_cutoff_rad_s(data);
  // The slowest pole the record can show: one cycle over the record. Mirrored poles keep at least
  // this rate.
  const double min_rate = 2.0 * std::numbers::pi / (static_cast<double>(data.size()) * t) * 0.1;

  SrivcResult result;
  result.filter_cutoff_rad_s = lambda;
  auto ls = solve_normal(
      accumulate_n(n, filter_matrices(binomial_den(n, lambda), t), data.y, data.u, delay_samples, m, nullptr));
  if (!ls) return std::unexpected(ls.error());
  Eigen::VectorXd theta = *ls;

  for (int it = 0; it < options.max_iterations; ++it) {
    Eigen::VectorXd den = den_of(theta, n, m);
    if (!is_stable(den)) {
      den = stabilize(den, min_rate);
      theta.segment(m + 1, n) = den.tail(n);
      result.stabilized = true;
    }
    std::array<double, kMaxOrder + 1> b_asc{};
    for (int j = 0; j <= m; ++j) b_asc[static_cast<size_t>(j)] = theta(m - j);
    auto iv = solve_normal(accumulate_n(n, filter_matrices(den, t), data.y, data.u, delay_samples, m, b_asc.data()));
    if (!iv) break;  // keep the last good estimate
    const double change = (*iv - theta).norm() / std::max(theta.norm(), 1e-300);
    theta = *iv;
    result.iterations = it + 1;
    if (change < options.tolerance) {
      result.converged = true;
      break;
    }
  }
  Eigen::VectorXd den = den_of(theta, n, m);
  if (!is_stable(den)) {
    den = stabilize(den, min_rate);
    result.stabilized = true;
  }
  result.tf.num = theta.head(m + 1);
  result.tf.den = den;
  return result;
}

Dataset integrated_input(const Dataset& data, int integrators) {
  Dataset out = data;
  for (int k = 0; k < integrators; ++k) {
    Eigen::VectorXd ui(out.u.size());
    double acc = 0.0;
    for (Eigen::Index i = 0; i < out.u.size(); ++i) {
      ui(i) = acc;
      acc += out.u(i) * out.sample_time_s;
    }
    out.u = std::move(ui);
  }
  return out;
}

Result<SrivcResult> srivc_with_integrators(const Dataset& data, int poles, int zeros, int integrators,
                                           int delay_samples, const SrivcOptions& options) {
  if (integrators <= 0) return srivc(data, poles, zeros, delay_samples, options);
  const int rest = poles - integrators;
  auto r = srivc(integrated_input(data, integrators), rest, std::min(zeros, rest - 1), delay_samples, options);
  if (r) r->tf.den = with_integrators(r->tf.den, integrators);
  return r;
}

Result<int> estimate_delay_svf(const Dataset& data, int poles, int zeros, int max_delay_samples,
                               double filter_cutoff_rad_s) {
  if (auto err = check_sizes(data, poles, zeros, max_delay_samples)) return std::unexpected(*err);
  const int n = poles;
  const int m = zeros;
  const int p = n + m + 1;
  const int big_d = max_delay_samples;
  const double lambda = filter_cutoff_rad_s > 0.0 ? filter_cutoff_rad_s : default_filter_cutoff_rad_s(data);
  const Eigen::VectorXd den_f = binomial_den(n, lambda);
  // Filtered input derivatives for every sample (the lags need them); the filtered output is
  // produced on the fly. The sums use every stride-th row from big_d on: the equation holds row by
  // row, so a subset of rows still ranks the delays (15 000 rows are plenty), at a quarter of the
  // cost for 60 000 samples.
  const Eigen::MatrixXd uf = state_variable_filter(data.u, den_f, data.sample_time_s, true);
  const FilterMatrices f = filter_matrices(den_f, data.sample_time_s);
  const Eigen::Index len = data.size();
  const Eigen::Index stride = std::max<Eigen::Index>(1, (len - big_d) / 15000);
  const int lags = big_d + 1;
  Eigen::MatrixXd yty = Eigen::MatrixXd::Zero(n + 1, n + 1);
  // ytu(i, j * lags + d) = sum yf_i(k) uf_j(k - d); utu(j * (m+1) + l, d) = sum uf_j(k-d)
  // uf_l(k-d).
  Eigen::MatrixXd ytu = Eigen::MatrixXd::Zero(n + 1, static_cast<Eigen::Index>(m + 1) * lags);
  Eigen::MatrixXd utu = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(m + 1) * (m + 1), lags);
  std::array<double, kMaxOrder + 1> yrow{};
  auto run = [&]<int N>() {
    std::array<double, N> zz{};
    for (Eigen::Index k = 0; k < len; ++k) {
      const double yk = data.y(k);
      if (k >= big_d && (k - big_d) % stride == 0) {
        double top = yk;
        for (int i = 0; i < N; ++i) {
          yrow[static_cast<size_t>(i)] = zz[static_cast<size_t>(i)];
          top -= f.a[static_cast<size_t>(i)] * zz[static_cast<size_t>(i)];
        }
        yrow[static_cast<size_t>(N)] = top;
        for (int i = 0; i <= N; ++i) {
          for (int l = 0; l <= N; ++l) yty(i, l) += yrow[static_cast<size_t>(i)] * yrow[static_cast<size_t>(l)];
        }
        for (int j = 0; j <= m; ++j) {
          const double* col = uf.col(j).data() + k;  // col[-d] = uf_j(k - d)
          for (int d = 0; d < lags; ++d) {
            const double ujd = col[-d];
            for (int i = 0; i <= N; ++i) ytu(i, j * lags + d) += yrow[static_cast<size_t>(i)] * ujd;
            for (int l = 0; l <= m; ++l) utu(j * (m + 1) + l, d) += ujd * uf(k - d, l);
          }
        }
      }
      const double dy = k + 1 < len ? data.y(k + 1) - yk : 0.0;
      step_filter<N>(f, &zz, yk, dy, false);
    }
  };
  switch (n) {
    case 1: run.template operator()<1>(); break;
    case 2: run.template operator()<2>(); break;
    case 3: run.template operator()<3>(); break;
    case 4: run.template operator()<4>(); break;
    case 5: run.template operator()<5>(); break;
    case 6: run.template operator()<6>(); break;
    case 7: run.template operator()<7>(); break;
    default: run.template operator()<8>(); break;
  }

  int best = 0;
  double best_ssr = std::numeric_limits<double>::infinity();
  Eigen::MatrixXd g(p, p);
  Eigen::VectorXd c(p);
  for (int d = 0; d <= big_d; ++d) {
    // Regressor column j: b_{m-j} (u power m-j, sign +) for j <= m, else a_{n-1-(j-m-1)} (y power,
    // sign -).
    auto power = [&](int j) { return j <= m ? m - j : n - 1 - (j - m - 1); };
    auto inner = [&](int j, int l) {
      const bool ju = j <= m, lu = l <= m;
      const int pj = power(j), pl = power(l);
      double v;
      if (ju && lu)
        v = utu(pj * (m + 1) + pl, d);
      else if (!ju && !lu)
        v = yty(pj, pl);
      else if (ju)
        v = -ytu(pl, pj * lags + d);
      else
        v = -ytu(pj, pl * lags + d);
      return v;
    };
    for (int j = 0; j < p; ++j) {
      for (int l = 0; l < p; ++l) g(j, l) = inner(j, l);
      c(j) = j <= m ? ytu(n, power(j) * lags + d) : -yty(power(j), n);
    }
    const Eigen::VectorXd s = g.diagonal().cwiseMax(1e-300).cwiseSqrt().cwiseInverse();
    const Eigen::MatrixXd gs = s.asDiagonal() * g * s.asDiagonal();
    const Eigen::VectorXd cs = s.asDiagonal() * c;
    const Eigen::LDLT<Eigen::MatrixXd> ldlt(gs);
    if (ldlt.info() != Eigen::Success) continue;
    const double ssr = yty(n, n) - cs.dot(ldlt.solve(cs));
    if (ssr < best_ssr) {
      best_ssr = ssr;
      best = d;
    }
  }
  if (!std::isfinite(best_ssr)) {
    return fail(ErrorCode::kNumerical, "delay search: every regression was singular");
  }
  return best;
}

}  // namespace sea::identify
