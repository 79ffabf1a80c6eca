#include "sea/identify/closed_loop_pem.hpp"

#include <algorithm>
#include <cmath>
#include <complex>
#include <limits>
#include <numbers>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "sea/identify/covariance.hpp"
#include "sea/identify/metrics.hpp"
#include "sea/identify/oe_model.hpp"
#include "sea/lti/discretize.hpp"
#include "sea/lti/transfer_function.hpp"

namespace sea::identify {
namespace {

using RowJacobian = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

// G moved by less than this (the largest relative change of b and a): the alternation has converged.
constexpr double kPemTolerance = 1e-5;
// At least this many samples per parameter of the joint model (theta and the AR noise model).
constexpr Eigen::Index kSamplesPerPemParameter = 20;
// The predictor's innovations count from this far into the log (it starts at rest, the log's start).
constexpr double kBurnInS = 0.5;
constexpr double kStartAlpha = 0.9;  // the load's pole per sample, at the start

bool simulate(const OeSimulator& sim, const Eigen::VectorXd& theta, Eigen::VectorXd* y_sim, RowJacobian* jac) {
  y_sim->resize(sim.num_samples());
  jac->resize(sim.num_samples(), theta.size());
  return sim.simulate(theta.data(), y_sim->data(), jac->data());
}

// theta's nuisance entries (initial state and levels, after the model's b and a) by linear least squares: y_sim is
// affine in them, so one step is exact. y_sim and jac are those of the result.
bool fit_nuisance(const OeSimulator& sim, const Eigen::VectorXd& y, Eigen::VectorXd* theta, Eigen::VectorXd* y_sim,
                  RowJacobian* jac) {
  const Eigen::Index nm = sim.structure().num_model(), np = theta->size();
  if (!simulate(sim, *theta, y_sim, jac)) return false;
  if (np == nm) return true;
  const Eigen::MatrixXd jn = jac->rightCols(np - nm);
  const Eigen::VectorXd step = jn.colPivHouseholderQr().solve(y - *y_sim);
  if (!step.allFinite()) return false;
  theta->tail(np - nm) += step;
  return simulate(sim, *theta, y_sim, jac);
}

// The innovations predictor of y = G (u + d) + level + v, d[k+1] = alpha d[k] + eta[k]: the steady-state Kalman
// predictor of the ZOH model of G with d as a held input state. phi = [G's b and a (as theta), logit alpha,
// ln(var eta / var v), level].
// The 99 % point of chi^2(k) (Wilson-Hilferty; within 1 % from k = 2).
double chi2_quantile_99(int k) {
  const double a = 2.0 / (9.0 * k);
  const double c = 1.0 - a + 2.326 * std::sqrt(a);
  return k * c * c * c;
}

// The load's model: AR(1), d[k+1] = alpha d[k] + eta[k] (phi: logit alpha), or (hold > 0) a load held over `hold`
// samples, a new independent value at the samples k with (k + phase) % hold == 0 (no parameter: a periodic,
// time-varying predictor that knows when the load may jump).
struct LoadModel {
  int hold = 0, phase = 0;
  int num_parameters() const { return hold > 0 ? 0 : 1; }
};

struct KalmanModel {
  int ns = 0;                      // states: G's and the load's
  int period = 1;                  // the gains' period (1: steady state)
  std::vector<double> a, b, c, k;  // A (row-major ns x ns, one per phase), B, C, K (one per phase)
  std::vector<double> scale;       // per phase: exp((mean ln S - ln S_p) / 2), the innovations' factor (1 stationary)
  double feed = 0.0;               // G's direct feedthrough (of u + d)
};

std::optional<KalmanModel> kalman_model(const OeStructure& st, const LoadModel& lm, const Eigen::VectorXd& phi,
                                        double t) {
  const int nm = st.num_model();
  const int nl = lm.num_parameters();
  Eigen::VectorXd theta = phi.head(nm);
  const lti::TransferFunction g = theta_to_tf(st, theta);
  if (!g.den.allFinite() || !g.num.allFinite()) return std::nullopt;
  // Stable but for the K integrators (the K poles nearest the origin), none beyond the Nyquist frequency.
  const Eigen::VectorXcd poles = lti::poles(g);
  std::vector<std::complex<double>> sorted(poles.data(), poles.data() + poles.size());
  std::sort(sorted.begin(), sorted.end(), [](auto x, auto y) { return std::abs(x) < std::abs(y); });
  for (std::size_t i = 0; i < sorted.size(); ++i) {
    if (i >= static_cast<std::size_t>(st.integrators) && !(sorted[i].real() < 0.0)) return std::nullopt;
    if (!(std::abs(sorted[i]) * t <= std::numbers::pi)) return std::nullopt;
  }
  const lti::DiscreteStateSpace dss = lti::c2d_zoh(g, t);
  const int n = dss.order();
  const double q = std::exp(phi(nm + nl));
  if (!std::isfinite(q)) return std::nullopt;
  const int ns = n + 1;
  const int period = lm.hold > 0 ? lm.hold : 1;
  const double alpha = lm.hold > 0 ? 1.0 : 1.0 / (1.0 + std::exp(-phi(nm)));
  Eigen::MatrixXd aa = Eigen::MatrixXd::Zero(ns, ns);
  aa.topLeftCorner(n, n) = dss.A;
  aa.topRightCorner(n, 1) = dss.B;
  aa(n, n) = alpha;
  Eigen::RowVectorXd ca(ns);
  ca.head(n) = dss.C;
  ca(n) = dss.D(0, 0);
  // Per phase p (the step from sample k with (k + phase) % period == p to k + 1): A_p and the load's Q_p.
  std::vector<Eigen::MatrixXd> ap(static_cast<std::size_t>(period), aa);
  std::vector<double> qp(static_cast<std::size_t>(period), q);
  if (lm.hold > 0) {
    for (int p = 0; p < period; ++p) {
      const bool jump = (p + 1) % period == 0;  // the next sample starts a new hold
      ap[static_cast<std::size_t>(p)](n, n) = jump ? 0.0 : 1.0;
      qp[static_cast<std::size_t>(p)] = jump ? q : 0.0;
    }
  }
  // The Riccati recursion (the prediction form), from P = Q, to its (periodic) steady state.
  Eigen::MatrixXd p = Eigen::MatrixXd::Zero(ns, ns);
  p(n, n) = q;
  std::vector<Eigen::VectorXd> gain(static_cast<std::size_t>(period), Eigen::VectorXd::Zero(ns));
  std::vector<double> s_of(static_cast<std::size_t>(period), 1.0);
  const int max_cycles = std::max(50, 20000 / period);
  for (int it = 0; it < max_cycles; ++it) {
    const Eigen::MatrixXd p_cycle = p;
    for (int ph = 0; ph < period; ++ph) {
      const auto i = static_cast<std::size_t>(ph);
      const Eigen::VectorXd pc = p * ca.transpose();
      const double s = ca.dot(pc) + 1.0;
      const Eigen::VectorXd kk = ap[i] * pc / s;
      Eigen::MatrixXd next = ap[i] * p * ap[i].transpose() - kk * kk.transpose() * s;
      next(n, n) += qp[i];
      p = 0.5 * (next + next.transpose());
      gain[i] = kk;
      s_of[i] = s;
    }
    if (!p.allFinite()) return std::nullopt;
    const double change = (p - p_cycle).cwiseAbs().maxCoeff();
    if (change <= 1e-13 * std::max(1.0, p.cwiseAbs().maxCoeff()) && it > 10) break;
  }
  KalmanModel km;
  km.ns = ns;
  km.period = period;
  double mean_ln_s = 0.0;
  for (double s : s_of) mean_ln_s += std::log(s) / period;
  for (int ph = 0; ph < period; ++ph) {
    const auto i = static_cast<std::size_t>(ph);
    for (int r = 0; r < ns; ++r) {
      for (int col = 0; col < ns; ++col) km.a.push_back(ap[i](r, col));
    }
    km.k.insert(km.k.end(), gain[i].data(), gain[i].data() + ns);
    km.scale.push_back(std::exp(0.5 * (mean_ln_s - std::log(s_of[i]))));
  }
  km.b.assign(static_cast<std::size_t>(ns), 0.0);
  for (int i = 0; i < n; ++i) km.b[static_cast<std::size_t>(i)] = dss.B(i, 0);
  km.c.assign(ca.data(), ca.data() + ns);
  km.feed = dss.D(0, 0);
  return km;
}

// The innovations on samples [burn, N) of the whole log (the predictor starts at rest at sample 0), each scaled
// by its phase's exp((mean ln S - ln S_p) / 2) (none for a stationary model): their sum of squares is then the
// concentrated likelihood's criterion.
bool kalman_innovations(const KalmanModel& km, const Eigen::VectorXd& u, const Eigen::VectorXd& y, int delay,
                        double level, int phase, Eigen::Index burn, bool scaled, Eigen::VectorXd* e) {
  const int ns = km.ns;
  const Eigen::Index n = y.size();
  std::vector<double> z(static_cast<std::size_t>(ns), 0.0), zn(static_cast<std::size_t>(ns), 0.0);
  e->resize(n - burn);
  const auto nss = static_cast<std::size_t>(ns);
  for (Eigen::Index k = 0; k < n; ++k) {
    const auto ph = km.period == 1 ? std::size_t{0} : static_cast<std::size_t>((k + phase) % km.period);
    const double uk = k >= delay ? u(k - delay) : 0.0;
    double yhat = level + km.feed * uk;
    for (std::size_t i = 0; i < nss; ++i) yhat += km.c[i] * z[i];
    const double ek = y(k) - yhat;
    if (k >= burn) (*e)(k - burn) = scaled ? ek * km.scale[ph] : ek;
    const double* kk = &km.k[ph * nss];
    const double* aa = &km.a[ph * nss * nss];
    for (std::size_t i = 0; i < nss; ++i) {
      double acc = km.b[i] * uk + kk[i] * ek;
      const double* row = aa + i * nss;
      for (std::size_t j = 0; j < nss; ++j) acc += row[j] * z[j];
      zn[i] = acc;
    }
    std::swap(z, zn);
  }
  return e->allFinite();
}

}  // namespace

Result<PemRefinement> refine_under_feedback(const Eigen::VectorXd& u, const Eigen::VectorXd& y, Eigen::Index from,
                                            Eigen::Index to, double sample_time_s, const FitResult& start,
                                            int load_hold_samples) {
  const double t = sample_time_s;
  const Eigen::Index m = to - from, n_all = y.size();
  // The structure of the start with the initial state free (the samples start in motion under the loop) for the
  // simulated output on [from, to); the predictor itself runs over the whole log from rest.
  OeStructure st = start.structure;
  st.estimate_initial_state = true;
  st.estimate_input_level = false;  // the initial state holds the rest input (fit.cpp drops it with x0 too)
  st = normalized(st);
  const int nm = st.num_model();
  // The load model: AR(1), or held over load_hold_samples (its phase chosen by the criterion).
  LoadModel lm;
  if (load_hold_samples > 1) {
    lm.hold = load_hold_samples;
  }
  const int nl = lm.num_parameters();
  const int nphi = nm + nl + 2, iq = nm + nl, ilevel = nm + nl + 1;
  const Eigen::Index burn = std::min<Eigen::Index>(from, static_cast<Eigen::Index>(std::lround(kBurnInS / t)));
  if (n_all - burn < kSamplesPerPemParameter * nphi || m < kSamplesPerPemParameter * st.num_parameters()) {
    return fail(ErrorCode::kTooFewSamples,
                "closed loop: " + std::to_string(n_all) + " samples are too few for the prediction-error refinement");
  }
  Eigen::VectorXd phi0 = Eigen::VectorXd::Zero(nphi);
  phi0.head(nm) = start.theta.head(nm);
  if (lm.hold == 0) phi0(nm) = std::log(kStartAlpha / (1.0 - kStartAlpha));
  const auto ne = static_cast<double>(n_all - burn);
  struct Run {
    bool ok = false;
    int delay = 0, phase = 0;
    Eigen::VectorXd phi, e;
    double v_start = 0.0, v = 0.0;
    bool converged = false;
    int iterations = 0;
  };
  auto criterion = [&](const Eigen::VectorXd& x, int delay, Eigen::VectorXd* e, bool scaled = true) {
    auto km = kalman_model(st, lm, x, t);
    return km && kalman_innovations(*km, u, y, delay, x(ilevel), lm.phase, burn, scaled, e);
  };
  auto jacobian = [&](const Eigen::VectorXd& x, int delay, const Eigen::VectorXd& ex, Eigen::MatrixXd* j) {
    Eigen::VectorXd ep;
    for (int i = 0; i < nphi; ++i) {
      Eigen::VectorXd xp = x;
      const double h = 1e-6 * std::max(std::abs(x(i)), 1e-2);
      xp(i) += h;
      if (criterion(xp, delay, &ep)) {
        j->col(i) = (ep - ex) / h;
      } else {
        xp(i) = x(i) - h;
        if (!criterion(xp, delay, &ep)) return false;
        j->col(i) = (ex - ep) / h;
      }
    }
    return true;
  };
  // The joint fit at one delay: the load's share by a coarse scan (the criterion is flat far from it), then
  // Levenberg-Marquardt on phi with the Jacobian by forward differences.
  auto run = [&](int delay, Eigen::VectorXd phi) {
    Run r;
    r.delay = delay;
    Eigen::VectorXd e;
    double v = std::numeric_limits<double>::infinity(), best_lq = 0.0;
    int best_phase = 0;
    for (int ph = 0; ph < std::max(1, lm.hold); ++ph) {
      lm.phase = ph;
      for (double lq = -4.0; lq <= 20.0; lq += 2.0) {
        phi(iq) = lq;
        if (criterion(phi, delay, &e) && e.squaredNorm() < v) {
          v = e.squaredNorm();
          best_lq = lq;
          best_phase = ph;
        }
      }
    }
    lm.phase = best_phase;
    r.phase = best_phase;
    phi(iq) = best_lq;
    if (!std::isfinite(v) || !criterion(phi, delay, &e)) return r;
    r.v_start = v;
    double lambda = 1e-3;
    Eigen::MatrixXd jac(e.size(), nphi);
    for (int it = 0; it < kMaxPemIterations && !r.converged; ++it) {
      if (!jacobian(phi, delay, e, &jac)) break;
      const Eigen::MatrixXd jtj = jac.transpose() * jac;
      const Eigen::VectorXd jte = jac.transpose() * e;
      const Eigen::VectorXd diag = jtj.diagonal().cwiseMax(1e-300);
      bool stepped = false;
      for (int tries = 0; tries < 12 && !stepped; ++tries) {
        Eigen::MatrixXd a = jtj;
        a.diagonal() += lambda * diag;
        const Eigen::VectorXd step = -a.ldlt().solve(jte);
        Eigen::VectorXd et;
        const Eigen::VectorXd trial = phi + step;
        if (step.allFinite() && criterion(trial, delay, &et) && et.squaredNorm() < v) {
          const double moved = (step.head(nm).array() / phi.head(nm).array().abs().max(1e-12)).abs().maxCoeff();
          const double gain = (v - et.squaredNorm()) / v;
          phi = trial;
          e = std::move(et);
          v = e.squaredNorm();
          lambda = std::max(1e-9, lambda / 3.0);
          stepped = true;
          ++r.iterations;
          if (gain < 1e-12 || moved < kPemTolerance) r.converged = true;
        } else {
          lambda *= 10.0;
        }
      }
      if (!stepped) r.converged = true;  // no step lowers the criterion: a minimum to the trust region's resolution
    }
    r.ok = true;
    r.phi = std::move(phi);
    r.e = std::move(e);
    r.v = v;
    return r;
  };
  // The delay: the start's (found on u_r -> y, which the loop's noise can fool: 11 samples on one of the bench's
  // logs) or none, the lower criterion. Not searched further: the criterion is flat in the delay under the load
  // (a search that walked to the neighbours picked 1-4 samples on a plant without delay, b0 bias +2.3 %).
  const int d0 = st.delay_samples;
  Run best = run(d0, phi0);
  if (!best.ok) {
    return fail(ErrorCode::kNumerical, "closed loop: the two-stage model gives no Kalman predictor on the log");
  }
  const double v_start = best.v_start;  // the two-stage G, with the load model fitted to it
  if (d0 != 0) {
    Run zero = run(0, phi0);
    if (zero.ok && zero.v < best.v) best = std::move(zero);
  }
  lm.phase = best.phase;
  st.delay_samples = best.delay;
  Eigen::VectorXd phi = best.phi, e = best.e;
  const double v = best.v;
  const bool converged = best.converged;
  const int iterations = best.iterations;
  PemRefinement out;
  out.start_rms = std::sqrt(v_start / ne);
  out.iterations = iterations;
  out.refined_rms = std::sqrt(v / ne);
  out.alpha = lm.hold > 0 ? 1.0 : 1.0 / (1.0 + std::exp(-phi(nm)));
  out.disturbance_ratio = std::sqrt(std::exp(phi(iq)));
  out.delay_samples = best.delay;
  out.used = v < v_start;
  if (!out.used) {
    out.note = "the refinement did not lower the prediction-error criterion";
    return out;
  }
  Eigen::MatrixXd jac(e.size(), nphi);
  // sigma: the PEM covariance sigma^2 (J^T J)^-1 of phi (valid under feedback), G's block.
  if (!jacobian(phi, best.delay, e, &jac)) jac.setConstant(std::nan(""));
  auto cov = parameter_covariance(jac.transpose() * jac, v, e.size());
  // G on the measured u over [from, to), its initial state and levels by least squares, for the simulated output.
  const Eigen::VectorXd u_seg = u.segment(from, m), y_seg = y.segment(from, m);
  const OeSimulator sim_u(st, u_seg, t);
  Eigen::VectorXd theta = Eigen::VectorXd::Zero(st.num_parameters()), y_sim;
  theta.head(nm) = phi.head(nm);
  RowJacobian js;
  if (!fit_nuisance(sim_u, y_seg, &theta, &y_sim, &js)) {
    out.used = false;
    out.note = "the refined model cannot be simulated on the measured u";
    return out;
  }
  const Eigen::Index np = theta.size();
  const Eigen::VectorXd w = y_seg - y_sim;
  FitResult& f = out.fit;
  f = start;
  f.structure = st;
  f.delay_samples = st.delay_samples;
  f.input_delay_s = st.delay_samples * t;
  f.theta = theta;
  f.tf = theta_to_tf(st, theta);
  f.names = parameter_names(st);
  f.y_sim = y_sim;
  f.cost = 0.5 * w.squaredNorm();
  f.fit_percent = fit_percent(y_seg, y_sim);
  f.iterations = iterations;
  f.converged = converged;
  f.initial_state_estimated = true;
  f.noise_std = std::sqrt(v / std::max(1.0, ne - nphi));
  f.method = start.method + "+pem(kalman, input load" +
             (lm.hold > 0 ? " held " + std::to_string(lm.hold) : std::string()) + ")";
  out.hold_samples = lm.hold;
  out.hold_phase = lm.phase;
  f.covariance = Eigen::MatrixXd::Zero(np, np);
  if (cov) {
    f.covariance.topLeftCorner(nm, nm) = cov->covariance.topLeftCorner(nm, nm);
  } else {
    f.covariance.topLeftCorner(nm, nm).setConstant(std::nan(""));
    f.warnings.push_back("closed loop: the prediction-error covariance: " + cov.error().message);
  }
  // The nuisance parameters given G, on the unfiltered data (their residuals w are coloured: the sandwich form).
  const Eigen::MatrixXd jn = js.rightCols(np - nm);
  const int lags = sandwich_lags(w, 2.0 / std::sqrt(static_cast<double>(m)), 20);
  if (auto nc = sandwich_covariance(jn, w, lags)) {
    f.covariance.bottomRightCorner(np - nm, np - nm) = nc->covariance;
  } else {
    f.covariance.bottomRightCorner(np - nm, np - nm).setConstant(std::nan(""));
  }
  f.std = f.covariance.diagonal().cwiseMax(0.0).cwiseSqrt();
  // The specification check: both fits are consistent when the load model holds, so they differ by no more than
  // their sigmas allow (their covariances summed, the two share the log). A larger gap may say that the noise
  // model misdescribes this log's disturbance (then the direct method is the biased one), but the two-stage sigma is
  // optimistic (3-30 % of the bench's runs within it), so it is a warning, not a fallback: as a fallback it dropped 2
  // of 30 good chirp refinements (RMSE 2.9 -> 4.3 %) and caught no bad one.
  // At another delay the two G are of different structures (the start's delay, found on u_r -> y, is what the
  // loop's noise fools: 11 samples and b0 +32 % on one bench log): no check then, the criterion chose.
  if (cov && best.delay == start.delay_samples && start.covariance.rows() >= nm &&
      start.covariance.topLeftCorner(nm, nm).allFinite()) {
    const Eigen::VectorXd gap = theta.head(nm) - start.theta.head(nm);
    const Eigen::MatrixXd both = f.covariance.topLeftCorner(nm, nm) + start.covariance.topLeftCorner(nm, nm);
    const Eigen::LDLT<Eigen::MatrixXd> ldlt(both);
    if (ldlt.info() == Eigen::Success) {
      out.gap_chi2 = gap.dot(ldlt.solve(gap));
      out.gap_limit = chi2_quantile_99(nm);
      if (!(out.gap_chi2 <= out.gap_limit)) {
        f.warnings.push_back("closed loop: the refined G differs from the two-stage start beyond their sigmas (chi^2 " +
                             std::to_string(static_cast<int>(std::lround(out.gap_chi2))) + " on " + std::to_string(nm) +
                             " dof, 99 % point " + std::to_string(static_cast<int>(std::lround(out.gap_limit))) +
                             "): the two-stage sigma is optimistic, but the load may not be one at the plant input "
                             "(compare with --closed-loop-refine no)");
      }
    }
  }
  out.innovations = e.tail(std::min<Eigen::Index>(e.size(), m));
  out.innovations_u = u.tail(out.innovations.size());
  // The one-step prediction fit of the innovations themselves (a held load's are scaled per phase in e).
  Eigen::VectorXd raw = e;
  if (lm.hold > 0 && !criterion(phi, best.delay, &raw, false)) raw = e;
  const Eigen::VectorXd e_tail = raw.tail(out.innovations.size());
  const Eigen::VectorXd y_tail = y.tail(out.innovations.size());
  out.prediction_fit_percent = fit_percent(y_tail, y_tail - e_tail);
  return out;
}

}  // namespace sea::identify
