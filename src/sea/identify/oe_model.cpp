#include "sea/identify/oe_model.hpp"

#include <algorithm>
#include <array>
#include <cassert>
#include <cmath>
#include <complex>
#include <numbers>

#include "sea/lti/discretize.hpp"
#include "sea/lti/polynomial.hpp"

namespace sea::identify {
namespace {

// Normal equations from their accumulators: `h` holds the upper triangle of an n x n matrix in rows of `stride`
// (mirrored into *m), `g` the right-hand side (into *v). False when an entry is not finite.
bool unpack_normal_equations(const double* h, int stride, const double* g, int n, Eigen::MatrixXd* m,
                             Eigen::VectorXd* v) {
  m->resize(n, n);
  v->resize(n);
  for (int i = 0; i < n; ++i) {
    (*v)(i) = g[i];
    for (int j = i; j < n; ++j) {
      (*m)(i, j) = h[i * stride + j];
      (*m)(j, i) = h[i * stride + j];
    }
  }
  return m->allFinite() && v->allFinite();
}

// Exact ZOH discretization of the canonical state (and optionally its sensitivities to
// a_0..a_{n-1}). Layout of the continuous system z = [x; S_0; ...; S_{n-1}], S_i = dx/da_i:
//   x'   = A x + B u,   S_i' = A S_i + (dA/da_i) x   with dA/da_i = -e_{n-1} e_i^T (B does not
//   depend on a).
struct Discretization {
  Eigen::MatrixXd ad;              // n x n
  Eigen::VectorXd bd;              // n
  std::vector<Eigen::MatrixXd> f;  // dAd/da_i, n x n each (only with sensitivities)
  std::vector<Eigen::VectorXd> g;  // dBd/da_i
};

Eigen::MatrixXd companion(const double* a_ascending, int n) {
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(n, n);
  for (int i = 0; i + 1 < n; ++i) a(i, i + 1) = 1.0;
  for (int i = 0; i < n; ++i) a(n - 1, i) = -a_ascending[i];
  return a;
}

Discretization discretize(const double* a_ascending, int n, double t_s, bool sensitivities) {
  const int nz = sensitivities ? n + n * n : n;
  Eigen::MatrixXd m = Eigen::MatrixXd::Zero(nz + 1, nz + 1);
  const Eigen::MatrixXd a = companion(a_ascending, n);
  m.block(0, 0, n, n) = a;
  m(n - 1, nz) = 1.0;
  if (sensitivities) {
    for (int i = 0; i < n; ++i) {
      const int r = n + i * n;
      m.block(r, r, n, n) = a;
      m(r + n - 1, i) = -1.0;
    }
  }
  const Eigen::MatrixXd e = expm_balanced(m * t_s, n);
  Discretization d;
  d.ad = e.block(0, 0, n, n);
  d.bd = e.block(0, nz, n, 1);
  if (sensitivities) {
    for (int i = 0; i < n; ++i) {
      const int r = n + i * n;
      d.f.push_back(e.block(r, 0, n, n));
      d.g.push_back(e.block(r, nz, n, 1));
    }
  }
  return d;
}

// x <- Ad x + v u for a compile-time order N (Ad row-major): the one state update of every loop
// here (the state, its step response, the states of 1/A).
template <int N>
inline void advance(const std::array<double, size_t{N} * N>& ad, const std::array<double, N>& v, double u,
                    std::array<double, N>* x) {
  std::array<double, N> xn;
  for (int r = 0; r < N; ++r) {
    double s = v[r] * u;
    for (int c = 0; c < N; ++c) s += ad[r * N + c] * (*x)[c];
    xn[r] = s;
  }
  *x = xn;
}

// The nuisance parameters of one evaluation: initial state and levels (see OeStructure).
struct Nuisance {
  const double* a_asc = nullptr;  // a_0..a_{n-1}: a direct feedthrough (m = n) needs them
  const double* x0 = nullptr;
  bool has_y_level = false;
  double y_level = 0.0;
  bool has_u_level = false;
  double u_level = 0.0;
};

// The simulation loop for a compile-time order N. b holds b_0..b_m (ascending), nb = m + 1. For
// every sample it hands sink(k, y_sim[k], row) the simulated output and, when with_jac, the
// Jacobian row d y_sim[k] / d theta (row is nullptr otherwise). A biproper model (m = N) is split
// as G = b_N + (B - b_N A) / A: y = c^T x + b_N u with c_r = b_r - b_N a_r, so dy/db_N = u - a^T x
// and dy/da_i = c^T dx/da_i - b_N x_i.
template <int N, class Sink>
bool run(const Discretization& disc, const double* b, int nb, const Nuisance& nu, const Eigen::VectorXd& u, int delay,
         bool with_jac, Sink&& sink) {
  using Vec = std::array<double, N>;
  using Mat = std::array<double, size_t{N} * N>;  // row-major
  Mat ad{};
  Vec bd{};
  for (int r = 0; r < N; ++r) {
    bd[r] = disc.bd(r);
    for (int c = 0; c < N; ++c) ad[r * N + c] = disc.ad(r, c);
  }
  Vec x{};
  if (nu.x0 != nullptr) {
    for (int r = 0; r < N; ++r) x[r] = nu.x0[r];
  }
  const Eigen::Index len = u.size();
  const int m = nb - 1;
  const double y_level = nu.has_y_level ? nu.y_level : 0.0;
  const double u_level = nu.has_u_level ? nu.u_level : 0.0;
  const double bn = nb == N + 1 ? b[N] : 0.0;  // direct feedthrough
  Vec cv{};                                    // output row of the strictly proper part
  for (int r = 0; r < N; ++r) cv[r] = (r < nb ? b[r] : 0.0) - (bn != 0.0 ? bn * nu.a_asc[r] : 0.0);
  double check = 0.0;

  if (!with_jac) {
    for (Eigen::Index k = 0; k < len; ++k) {
      const double uk = k >= delay ? u[k - delay] - u_level : 0.0;
      double yk = y_level + bn * uk;
      for (int j = 0; j < N; ++j) yk += cv[j] * x[j];
      sink(k, yk, nullptr);
      advance<N>(ad, bd, uk, &x);
    }
    for (int r = 0; r < N; ++r) check += x[r];
    return std::isfinite(check);
  }

  std::array<Mat, N> f{};
  std::array<Vec, N> g{};
  for (int i = 0; i < N; ++i) {
    for (int r = 0; r < N; ++r) {
      g[i][r] = disc.g[static_cast<size_t>(i)](r);
      for (int c = 0; c < N; ++c) f[i][r * N + c] = disc.f[static_cast<size_t>(i)](r, c);
    }
  }
  std::array<Vec, N> sens{};  // sens[i] = dx/da_i
  const bool with_x0 = nu.x0 != nullptr;
  Mat w{};  // Ad^k, column j = dx/dx0_j
  for (int r = 0; r < N; ++r) w[r * N + r] = 1.0;
  Vec step{};  // the state's response to a unit step at k = delay: dx/du_level = -step
  std::array<double, 3 * N + 3> row{};
  const int col_level = m + 1 + N + (with_x0 ? N : 0);

  for (Eigen::Index k = 0; k < len; ++k) {
    const double uk = k >= delay ? u[k - delay] - u_level : 0.0;
    double yk = y_level + bn * uk;
    for (int j = 0; j < N; ++j) yk += cv[j] * x[j];
    for (int j = 0; j <= m; ++j) {
      const int i = m - j;  // row[j] is d y / d b_i
      if (i < N) {
        row[j] = x[i];
      } else {
        double v = uk;
        for (int r = 0; r < N; ++r) v -= nu.a_asc[r] * x[r];
        row[j] = v;
      }
    }
    for (int j = 0; j < N; ++j) {
      const Vec& s = sens[N - 1 - j];
      double v = -bn * x[N - 1 - j];
      for (int r = 0; r < N; ++r) v += cv[r] * s[r];
      row[m + 1 + j] = v;
    }
    if (with_x0) {
      for (int j = 0; j < N; ++j) {
        double v = 0.0;
        for (int r = 0; r < N; ++r) v += cv[r] * w[r * N + j];
        row[m + 1 + N + j] = v;
      }
    }
    {
      int c = col_level;
      if (nu.has_y_level) row[c++] = 1.0;
      if (nu.has_u_level) {
        double v = k >= delay ? -bn : 0.0;
        for (int r = 0; r < N; ++r) v -= cv[r] * step[r];
        row[c] = v;
      }
    }
    sink(k, yk, row.data());
    // sens_i <- Ad sens_i + g_i u + F_i x (with x before its own update), fused in one pass.
    for (int i = 0; i < N; ++i) {
      Vec sn;
      for (int r = 0; r < N; ++r) {
        double s = g[i][r] * uk;
        for (int c = 0; c < N; ++c) s += ad[r * N + c] * sens[i][c] + f[i][r * N + c] * x[c];
        sn[r] = s;
      }
      sens[i] = sn;
    }
    // d sens_i / d u_level is not needed: the rows above are exact because x, sens and the step
    // state are all driven by the same shifted input, and the Jacobian is first order.
    if (nu.has_u_level) advance<N>(ad, bd, k >= delay ? 1.0 : 0.0, &step);
    advance<N>(ad, bd, uk, &x);
    if (with_x0) {
      Mat wn;
      for (int r = 0; r < N; ++r) {
        for (int c = 0; c < N; ++c) {
          double s = 0.0;
          for (int q = 0; q < N; ++q) s += ad[r * N + q] * w[q * N + c];
          wn[r * N + c] = s;
        }
      }
      w = wn;
    }
  }
  for (int r = 0; r < N; ++r) check += x[r];
  for (int i = 0; i < N; ++i) {
    for (int r = 0; r < N; ++r) check += sens[i][r];
  }
  return std::isfinite(check);
}

// Dispatch on the order with a sink; see run().
template <class Sink>
bool run_any(int n, const Discretization& disc, const double* b, int nb, const Nuisance& x0, const Eigen::VectorXd& u,
             int delay, bool with_jac, Sink&& sink) {
  switch (n) {
    case 1: return run<1>(disc, b, nb, x0, u, delay, with_jac, sink);
    case 2: return run<2>(disc, b, nb, x0, u, delay, with_jac, sink);
    case 3: return run<3>(disc, b, nb, x0, u, delay, with_jac, sink);
    case 4: return run<4>(disc, b, nb, x0, u, delay, with_jac, sink);
    case 5: return run<5>(disc, b, nb, x0, u, delay, with_jac, sink);
    case 6: return run<6>(disc, b, nb, x0, u, delay, with_jac, sink);
    case 7: return run<7>(disc, b, nb, x0, u, delay, with_jac, sink);
    default: return run<8>(disc, b, nb, x0, u, delay, with_jac, sink);
  }
}

// States of 1/A(s) under ZOH for a compile-time order N; sink(k, x) gets the state at every sample.
template <int N, class Sink>
void run_states(const Discretization& disc, const Eigen::VectorXd& u, int delay, Sink&& sink) {
  std::array<double, size_t{N} * N> ad{};
  std::array<double, N> bd{};
  for (int r = 0; r < N; ++r) {
    bd[r] = disc.bd(r);
    for (int c = 0; c < N; ++c) ad[r * N + c] = disc.ad(r, c);
  }
  std::array<double, N> x{};
  const Eigen::Index len = u.size();
  for (Eigen::Index k = 0; k < len; ++k) {
    sink(k, x.data());
    advance<N>(ad, bd, k >= delay ? u[k - delay] : 0.0, &x);
  }
}

template <class Sink>
void run_states_any(int n, const Discretization& disc, const Eigen::VectorXd& u, int delay, Sink&& sink) {
  switch (n) {
    case 1: run_states<1>(disc, u, delay, sink); break;
    case 2: run_states<2>(disc, u, delay, sink); break;
    case 3: run_states<3>(disc, u, delay, sink); break;
    case 4: run_states<4>(disc, u, delay, sink); break;
    case 5: run_states<5>(disc, u, delay, sink); break;
    case 6: run_states<6>(disc, u, delay, sink); break;
    case 7: run_states<7>(disc, u, delay, sink); break;
    default: run_states<8>(disc, u, delay, sink); break;
  }
}

// Stability of a monic den[0..n] = [1 a_{n-1} ... a_0]: Routh-Hurwitz in closed form for n <= 4,
// the roots beyond (every coefficient of a stable polynomial is positive, a cheap first screen).
bool hurwitz(const double* den, int n) {
  for (int i = 1; i <= n; ++i) {
    if (!(den[i] > 0.0)) return false;  // also rejects NaN
  }
  if (n <= 2) return true;
  if (n == 3) return den[1] * den[2] > den[3];
  if (n == 4) {
    const double a3 = den[1], a2 = den[2], a1 = den[3], a0 = den[4];
    return a3 * a2 > a1 && a3 * a2 * a1 > a1 * a1 + a3 * a3 * a0;
  }
  const Eigen::VectorXcd r = lti::poly_roots(Eigen::Map<const Eigen::VectorXd>(den, n + 1));
  for (Eigen::Index i = 0; i < r.size(); ++i) {
    if (!(r(i).real() < 0.0)) return false;
  }
  return true;
}

// Every root of the monic den[0..n] within the Nyquist frequency pi / T. The sampled data cannot
// show a faster pole; an output-error fit left free to place one there was seen to trade a real
// pole for a fast one that mimics a fraction of a sample of delay (a DC motor log: a pole at 5e7
// rad/s with the Nyquist frequency at 157, 0.6 points below the true structure's fit).
bool within_nyquist(const double* den, int n, double t_s) {
  Eigen::VectorXd d(n + 1);
  for (int i = 0; i <= n; ++i) d(i) = den[i];
  const Eigen::VectorXcd r = lti::poly_roots(d);
  return r.size() == 0 || r.cwiseAbs().maxCoeff() <= std::numbers::pi / t_s;
}

}  // namespace

Eigen::MatrixXd expm_balanced(const Eigen::MatrixXd& m, int order) {
  return order <= kBalanceAboveOrder ? lti::expm(m) : lti::expm_balanced(m);
}

Eigen::VectorXd limit_poles(const Eigen::VectorXd& den_monic, double max_rad_s) {
  Eigen::VectorXcd r = lti::poly_roots(den_monic);
  bool changed = false;
  for (Eigen::Index i = 0; i < r.size(); ++i) {
    if (std::abs(r(i)) > max_rad_s) {
      r(i) *= max_rad_s / std::abs(r(i));
      changed = true;
    }
  }
  return changed ? Eigen::VectorXd(lti::poly_from_roots(r)) : den_monic;
}

std::vector<std::string> parameter_names(const OeStructure& s) {
  std::vector<std::string> names;
  for (int j = s.zeros; j >= 0; --j) names.push_back("b" + std::to_string(j));
  for (int j = s.poles - 1; j >= s.integrators; --j) names.push_back("a" + std::to_string(j));
  for (int j = 1; j <= s.num_x0(); ++j) names.push_back("x0_" + std::to_string(j));
  if (s.estimate_output_level) names.push_back("y_level");
  if (s.estimate_input_level) names.push_back("u_level");
  return names;
}

lti::TransferFunction theta_to_tf(const OeStructure& s, const Eigen::VectorXd& theta) {
  assert(theta.size() >= s.num_b() + s.num_a());
  lti::TransferFunction g;
  g.num = theta.head(s.num_b());
  g.den = with_integrators(rest_den(s, theta), s.integrators);
  return g;
}

OeStructure normalized(OeStructure s) {
  if (s.integrators > 0 && s.estimate_initial_state) s.estimate_output_level = false;
  return s;
}

Eigen::VectorXd rest_den(const OeStructure& s, const Eigen::VectorXd& theta) {
  assert(theta.size() >= s.num_b() + s.num_a());
  Eigen::VectorXd d(s.num_a() + 1);
  d(0) = 1.0;
  d.tail(s.num_a()) = theta.segment(s.num_b(), s.num_a());
  return d;
}

Eigen::VectorXd with_integrators(const Eigen::VectorXd& rest, int integrators) {
  Eigen::VectorXd d = Eigen::VectorXd::Zero(rest.size() + integrators);
  d.head(rest.size()) = rest;
  return d;
}

Eigen::VectorXd tf_to_theta(const OeStructure& s, const lti::TransferFunction& g, const Eigen::VectorXd& x0) {
  assert(g.den.size() == s.poles + 1 && g.den(0) != 0.0);
  Eigen::VectorXd theta = Eigen::VectorXd::Zero(s.num_parameters());
  const double lead = g.den(0);
  // Align num at its constant term: theta's b block holds b_m..b_0.
  const Eigen::Index nb = s.num_b();
  for (Eigen::Index j = 0; j < nb && j < g.num.size(); ++j) {
    theta(nb - 1 - j) = g.num(g.num.size() - 1 - j) / lead;
  }
  theta.segment(nb, s.num_a()) = g.den.segment(1, s.num_a()) / lead;
  if (s.estimate_initial_state && x0.size() == s.poles) theta.segment(s.num_model(), s.poles) = x0;
  return theta;
}

bool is_stable(const Eigen::VectorXd& den) {
  const Eigen::Index n = den.size() - 1;
  if (n >= 1 && den(0) == 1.0) return hurwitz(den.data(), static_cast<int>(n));
  const Eigen::VectorXcd r = lti::poly_roots(den);
  for (Eigen::Index i = 0; i < r.size(); ++i) {
    if (!(r(i).real() < 0.0)) return false;
  }
  return true;
}

Eigen::VectorXd stabilize(const Eigen::VectorXd& den, double min_rate_rad_s) {
  Eigen::VectorXcd r = lti::poly_roots(den);
  for (Eigen::Index i = 0; i < r.size(); ++i) {
    double re = -std::abs(r(i).real());
    if (re > -min_rate_rad_s) re = -min_rate_rad_s;
    r(i) = std::complex<double>(re, r(i).imag());
  }
  return lti::poly_from_roots(r);
}

OeSimulator::OeSimulator(const OeStructure& structure, const Eigen::VectorXd& u, double sample_time_s)
    : structure_(structure), u_(&u), sample_time_s_(sample_time_s) {
  assert(structure_.poles >= 1 && structure_.poles <= kMaxOrder);
  assert(structure_.zeros >= 0 && structure_.zeros <= structure_.poles);
  assert(structure_.integrators >= 0 && structure_.integrators < structure_.poles);
  assert(sample_time_s_ > 0.0);
}

// Everything one evaluation needs from theta: stability, b ascending, x0, the discretization.
struct OeSimulator::Prepared {
  std::array<double, kMaxOrder + 1> b_asc{};
  std::array<double, kMaxOrder> a_asc{};
  Nuisance nuisance;
  Discretization disc;
};

bool OeSimulator::prepare(const double* theta, bool with_jac, Prepared* prep) const {
  // The checks on A_rest (degree n - K); the poles at the origin are the structure's own.
  const int n = structure_.num_a();
  const int nb = structure_.num_b();
  std::array<double, kMaxOrder + 1> den{};
  den[0] = 1.0;
  for (int j = 0; j < n; ++j) den[static_cast<size_t>(1 + j)] = theta[nb + j];
  if (n <= 4) {
    if (!hurwitz(den.data(), n) || !within_nyquist(den.data(), n, sample_time_s_)) return false;
  } else {  // one root computation for both checks
    for (int i = 1; i <= n; ++i) {
      if (!(den[static_cast<size_t>(i)] > 0.0)) return false;
    }
    const Eigen::VectorXcd r = lti::poly_roots(Eigen::Map<const Eigen::VectorXd>(den.data(), n + 1));
    for (Eigen::Index i = 0; i < r.size(); ++i) {
      if (!(r(i).real() < 0.0) || !(std::abs(r(i)) <= std::numbers::pi / sample_time_s_)) return false;
    }
  }
  std::array<double, kMaxOrder>& a_asc = prep->a_asc;  // a_0 .. a_{K-1} stay 0
  for (int i = 0; i < n; ++i) a_asc[static_cast<size_t>(i + structure_.integrators)] = den[static_cast<size_t>(n - i)];
  for (int j = 0; j < nb; ++j) prep->b_asc[static_cast<size_t>(j)] = theta[nb - 1 - j];
  Nuisance& nu = prep->nuisance;
  nu.a_asc = prep->a_asc.data();
  nu.x0 = structure_.estimate_initial_state ? theta + nb + n : nullptr;
  const int n_all = structure_.poles;
  if (structure_.estimate_output_level) {
    nu.has_y_level = true;
    nu.y_level = theta[structure_.output_level_index()];
  }
  if (structure_.estimate_input_level) {
    nu.has_u_level = true;
    nu.u_level = theta[structure_.input_level_index()];
  }
  prep->disc = discretize(a_asc.data(), n_all, sample_time_s_, with_jac);
  return prep->disc.ad.allFinite() && prep->disc.bd.allFinite();
}

bool OeSimulator::simulate(const double* theta, double* y_sim, double* jacobian) const {
  Prepared prep;
  if (!prepare(theta, jacobian != nullptr, &prep)) return false;
  const int p = structure_.num_parameters();
  const int gap = structure_.num_model();  // run()'s row holds dy/da_{K-1..0} here (fixed: dropped)
  const int skip = structure_.integrators;
  auto sink = [&](Eigen::Index k, double yk, const double* row) {
    y_sim[k] = yk;
    if (row != nullptr) {
      double* dst = jacobian + k * p;
      for (int j = 0; j < p; ++j) dst[j] = row[j < gap ? j : j + skip];
    }
  };
  return run_any(structure_.poles, prep.disc, prep.b_asc.data(), structure_.num_b(), prep.nuisance, *u_,
                 structure_.delay_samples, jacobian != nullptr, sink);
}

bool OeSimulator::accumulate(const double* theta, const Eigen::VectorXd& y, double* ssr, Eigen::MatrixXd* jtj,
                             Eigen::VectorXd* jtr) const {
  assert(y.size() == u_->size());
  Prepared prep;
  const bool with_jac = jtj != nullptr && jtr != nullptr;
  if (!prepare(theta, with_jac, &prep)) return false;
  const int p = structure_.num_parameters();
  double sum = 0.0;
  // Upper triangle of J^T J accumulated in a fixed array (p <= kMaxP) with stride p (only the p x p
  // corner is cleared and touched: at 3 kMaxOrder + 3 = 27 a full clear cost ~5 % of a fit),
  // mirrored at the end.
  constexpr int kMaxP = 3 * kMaxOrder + 3;
  std::array<double, size_t{kMaxP} * kMaxP> h;
  std::array<double, kMaxP> gr;
  std::fill_n(h.begin(), p * p, 0.0);
  std::fill_n(gr.begin(), p, 0.0);
  const double* yy = y.data();
  const int gap = structure_.num_model();  // see simulate()
  const int skip = structure_.integrators;
  std::array<double, kMaxP> compact{};
  auto sink = [&](Eigen::Index k, double yk, const double* full_row) {
    const double r = yk - yy[k];
    sum += r * r;
    const double* row = full_row;
    if (row != nullptr && skip > 0) {
      for (int j = 0; j < p; ++j) compact[static_cast<size_t>(j)] = full_row[j < gap ? j : j + skip];
      row = compact.data();
    }
    if (row != nullptr) {
      for (int i = 0; i < p; ++i) {
        const double ri = row[i];
        gr[static_cast<size_t>(i)] += ri * r;
        for (int j = i; j < p; ++j) h[static_cast<size_t>(i * p + j)] += ri * row[j];
      }
    }
  };
  if (!run_any(structure_.poles, prep.disc, prep.b_asc.data(), structure_.num_b(), prep.nuisance, *u_,
               structure_.delay_samples, with_jac, sink)) {
    return false;
  }
  if (!std::isfinite(sum)) return false;
  *ssr = sum;
  return !with_jac || unpack_normal_equations(h.data(), p, gr.data(), p, jtj, jtr);
}

Eigen::VectorXd OeSimulator::simulate(const Eigen::VectorXd& theta) const {
  assert(theta.size() == structure_.num_parameters());
  Eigen::VectorXd y(u_->size());
  if (!simulate(theta.data(), y.data(), nullptr)) return {};
  return y;
}

namespace {
Discretization discretize_den(const Eigen::VectorXd& den, double t_s) {
  const int n = static_cast<int>(den.size()) - 1;
  std::array<double, kMaxOrder> a_asc{};
  for (int i = 0; i < n; ++i) a_asc[static_cast<size_t>(i)] = den(n - i) / den(0);
  return discretize(a_asc.data(), n, t_s, false);
}
}  // namespace

Eigen::MatrixXd OeSimulator::basis(const Eigen::VectorXd& den) const {
  const int n = structure_.poles;
  assert(den.size() == n + 1);
  const Discretization disc = discretize_den(den, sample_time_s_);
  Eigen::MatrixXd out(u_->size(), n);
  run_states_any(n, disc, *u_, structure_.delay_samples, [&](Eigen::Index k, const double* x) {
    for (int r = 0; r < n; ++r) out(k, r) = x[r];
  });
  return out;
}

bool OeSimulator::basis_normal_equations(const Eigen::VectorXd& den, const Eigen::VectorXd& y, Eigen::MatrixXd* xtx,
                                         Eigen::VectorXd* xty) const {
  const int n = structure_.poles;
  const int nb = structure_.num_b();
  assert(den.size() == n + 1 && y.size() == u_->size() && nb <= n + 1);
  const Discretization disc = discretize_den(den, sample_time_s_);
  if (!disc.ad.allFinite() || !disc.bd.allFinite()) return false;
  // A feedthrough's column (b_n) is d y / d b_n = u - a^T x (see run()). With the structure's
  // nuisance parameters: a constant column (y_level) and n columns spanning the free response
  // (the first row of Ad^k: every mode of the poles), so the least squares also absorbs the
  // output level and a start away from rest.
  std::array<double, kMaxOrder> a_asc{};
  for (int i = 0; i < n; ++i) a_asc[static_cast<size_t>(i)] = den(n - i) / den(0);
  constexpr int kW = 2 * kMaxOrder + 2;
  const int nl = structure_.estimate_output_level ? 1 : 0;
  const int nx = structure_.estimate_initial_state ? n : 0;
  const int nc = nb + nl + nx;
  std::array<double, size_t{kW} * kW> h{};
  std::array<double, kW> g{};
  std::array<double, kMaxOrder> free_row{};  // first row of Ad^k
  free_row[0] = 1.0;
  const double* yy = y.data();
  const Eigen::VectorXd& u = *u_;
  const int delay = structure_.delay_samples;
  run_states_any(n, disc, u, delay, [&](Eigen::Index k, const double* x) {
    std::array<double, kW> col;  // only the nc used entries are cleared (once per sample)
    std::fill_n(col.begin(), nc, 0.0);
    for (int i = 0; i < n && i < nb; ++i) col[static_cast<size_t>(i)] = x[i];
    if (nb == n + 1) {
      double v = k >= delay ? u[k - delay] : 0.0;
      for (int i = 0; i < n; ++i) v -= a_asc[static_cast<size_t>(i)] * x[i];
      col[static_cast<size_t>(n)] = v;
    }
    if (nl) col[static_cast<size_t>(nb)] = 1.0;
    for (int j = 0; j < nx; ++j) col[static_cast<size_t>(nb + nl + j)] = free_row[static_cast<size_t>(j)];
    for (int i = 0; i < nc; ++i) {
      g[static_cast<size_t>(i)] += col[static_cast<size_t>(i)] * yy[k];
      for (int j = i; j < nc; ++j) {
        h[static_cast<size_t>(i * kW + j)] += col[static_cast<size_t>(i)] * col[static_cast<size_t>(j)];
      }
    }
    if (nx) {
      std::array<double, kMaxOrder> next;
      std::fill_n(next.begin(), n, 0.0);
      for (int c = 0; c < n; ++c) {
        for (int q = 0; q < n; ++q) next[static_cast<size_t>(c)] += free_row[static_cast<size_t>(q)] * disc.ad(q, c);
      }
      free_row = next;
    }
  });
  return unpack_normal_equations(h.data(), kW, g.data(), nc, xtx, xty);
}

}  // namespace sea::identify
