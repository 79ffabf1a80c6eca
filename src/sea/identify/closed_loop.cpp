#include "sea/identify/closed_loop.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <unsupported/Eigen/FFT>
#include <utility>
#include <vector>

#include "sea/base/format.hpp"
#include "sea/identify/closed_loop_pem.hpp"
#include "sea/identify/covariance.hpp"
#include "sea/identify/oe_model.hpp"
#include "sea/identify/sections.hpp"

namespace sea::identify {
namespace {

// At least this many samples per regressor: fewer and u_r starts to fit u's noise (the projection would hand
// the feedback's noise back to stage 2).
constexpr int kSamplesPerRegressor = 8;
// The FIR covers a 100th of the record: each tap takes a share of u's noise into u_r, and that share comes back
// correlated with the output's noise. Measured on the 60 s square-wave logs, 15 seeds
// (tests/bench/closed_loop_identify_bench.cpp): a 30th (2 s of taps) gave b0 bias +1.7 %, RMSE 7.8 %; a 100th
// (0.6 s) bias +0.1 %, RMSE 4.2 %; a 250th (0.24 s, shorter than the loop's response) bias -3.0 %, RMSE 4.6 %. A
// ridge of 1e-3 instead of 1e-8 did not help (RMSE 7.8 % at a 30th).
constexpr Eigen::Index kRecordPerFirTap = 100;
constexpr double kRidge = 1e-8;  // on the unit-diagonal normal equations
constexpr int kMaxCgIterations = 150;

std::string g(double v) { return strf("%.4g", v); }

}  // namespace

namespace {

// The long FIR part of the basis, u_fir[n] = sum_{k=-lead..lag} h_k r[n - k] (r = 0 outside the log), applied
// and transposed through FFTs (O(N log N) per product instead of O(N L)).
class FirOperator {
 public:
  FirOperator(const Eigen::VectorXd& r, int lead, int lag) : n_(r.size()), lead_(lead), taps_(lead + lag + 1) {
    m_ = 1;
    while (m_ < n_ + taps_) m_ <<= 1;
    Eigen::VectorXd pad = Eigen::VectorXd::Zero(m_);
    pad.head(n_) = r;
    fft_.fwd(r_hat_, pad);
  }
  Eigen::Index taps() const { return taps_; }
  // basis * v: the convolution of r with the taps, samples 0..N-1.
  Eigen::VectorXd apply(const Eigen::VectorXd& v) {
    Eigen::VectorXd pad = Eigen::VectorXd::Zero(m_);
    pad.head(taps_) = v;
    Eigen::VectorXcd spec;
    fft_.fwd(spec, pad);
    spec = spec.cwiseProduct(r_hat_);
    Eigen::VectorXd c;
    fft_.inv(c, spec);
    return c.segment(lead_, n_);
  }
  // basis^T w: tap j (lag j - lead) gets sum_n w[n] r[n - j + lead].
  Eigen::VectorXd transpose(const Eigen::VectorXd& w) {
    Eigen::VectorXd pad = Eigen::VectorXd::Zero(m_);
    pad.head(n_) = w;
    Eigen::VectorXcd spec;
    fft_.fwd(spec, pad);
    spec = spec.cwiseProduct(r_hat_.conjugate());
    Eigen::VectorXd x;  // x[s] = sum_m w[m + s] r[m], s taken modulo M
    fft_.inv(x, spec);
    Eigen::VectorXd out(taps_);
    for (Eigen::Index j = 0; j < taps_; ++j) {
      const Eigen::Index shift = j - lead_;
      out(j) = x(shift >= 0 ? shift : m_ + shift);
    }
    return out;
  }

 private:
  Eigen::Index n_, lead_, taps_, m_ = 1;
  Eigen::FFT<double> fft_;
  Eigen::VectorXcd r_hat_;
};

}  // namespace

Result<ReferenceProjection> project_on_reference(const Eigen::VectorXd& u, const Eigen::VectorXd& r,
                                                 double sample_time_s) {
  const Eigen::Index n = u.size();
  const double t = sample_time_s;
  // The long FIR: lag taps over a 100th of the record but at least 1 s (the loop's response to r must fit in
  // it: a saturating PI loop on a 20 s log was off by 1400 % with 0.2 s of taps, tests/identify), at most a 10th of
  // a short record; lead taps an eighth of that (the projection may look ahead: the loop's response to r is not
  // all linear).
  const auto one_second = static_cast<Eigen::Index>(std::lround(1.0 / t));
  const Eigen::Index lag = std::max(n / kRecordPerFirTap, std::min(n / 10, one_second));
  const Eigen::Index lead = lag / 8;
  const Eigen::Index needed =
      std::max<Eigen::Index>(Eigen::Index{16} * kSamplesPerRegressor, (lag + lead + 2) * kSamplesPerRegressor);
  if (n < needed) {
    return fail(ErrorCode::kTooFewSamples, "closed loop: " + std::to_string(n) +
                                               " samples are too few to fit u's part explained by r (need " +
                                               std::to_string(needed) + ")");
  }
  FirOperator fir(r, static_cast<int>(lead), static_cast<int>(lag));
  // The constant: u's level (the FIR of r alone would put it at zero where r is).
  const Eigen::Index p = 1;
  Eigen::MatrixXd basis = Eigen::MatrixXd::Ones(n, 1);
  // Least squares over [FIR taps, constant], every column scaled to unit norm, with a small ridge: the
  // basis is redundant where r has no power (a square wave holds only its odd harmonics), and there any
  // weights give the same u_r. Conjugate gradients on the normal equations, the FIR products by FFT.
  const double r_norm = r.norm();
  if (!(r_norm > 0.0)) return fail(ErrorCode::kNumerical, "closed loop: the reference is zero");
  Eigen::VectorXd scale(p);
  for (Eigen::Index j = 0; j < p; ++j) {
    const double norm = basis.col(j).norm();
    scale(j) = norm > 0.0 ? 1.0 / norm : 0.0;
  }
  basis = basis * scale.asDiagonal();
  const Eigen::Index q = fir.taps();
  const double fir_scale = 1.0 / r_norm;
  auto forward = [&](const Eigen::VectorXd& x) -> Eigen::VectorXd {
    return fir_scale * fir.apply(x.head(q)) + basis * x.tail(p);
  };
  // The fit runs over the samples where every tap sees the log (lag .. N - lead): in the first `lag` samples the
  // FIR's columns are not yet those of a stationary r, and its free taps would fit u itself there, noise and
  // all, handing the open-loop bias back to stage 2 (on a 60 s square-wave log: b0 -20 % with them in). Nor is
  // u_r known there (a periodic r leaves the taps beyond its period free): fit_from / fit_to tell the caller
  // which samples stage 2 may use.
  const Eigen::Index fit_from = lag, fit_to = n - lead;
  auto masked = [&](Eigen::VectorXd w) {
    w.head(fit_from).setZero();
    w.tail(n - fit_to).setZero();
    return w;
  };
  auto normal = [&](const Eigen::VectorXd& x) -> Eigen::VectorXd {
    const Eigen::VectorXd w = masked(forward(x));
    Eigen::VectorXd out(q + p);
    out.head(q) = fir_scale * fir.transpose(w);
    out.tail(p) = basis.transpose() * w;
    return out + kRidge * x;
  };
  const Eigen::VectorXd um = masked(u);
  Eigen::VectorXd b(q + p);
  b.head(q) = fir_scale * fir.transpose(um);
  b.tail(p) = basis.transpose() * um;
  Eigen::VectorXd x = Eigen::VectorXd::Zero(q + p);
  Eigen::VectorXd res = b;
  Eigen::VectorXd dir = res;
  double rr = res.squaredNorm();
  const double stop = 1e-14 * b.squaredNorm();
  for (int it = 0; it < kMaxCgIterations && rr > stop; ++it) {
    const Eigen::VectorXd ad = normal(dir);
    const double alpha = rr / dir.dot(ad);
    x += alpha * dir;
    res -= alpha * ad;
    const double next = res.squaredNorm();
    dir = res + (next / rr) * dir;
    rr = next;
  }
  if (!x.allFinite()) return fail(ErrorCode::kNumerical, "closed loop: the least-squares fit of u on r failed");
  ReferenceProjection out;
  out.u_r = forward(x);
  out.regressors = static_cast<int>(q + p);
  out.fir_taps = static_cast<int>(q);
  out.sample_time_s = t;
  out.fir_lead = static_cast<int>(lead);
  out.fit_from = fit_from;
  out.fit_to = fit_to;
  const Eigen::VectorXd part = u.segment(fit_from, fit_to - fit_from);
  const double spread = (part.array() - part.mean()).matrix().squaredNorm();
  const double rest = (part - out.u_r.segment(fit_from, fit_to - fit_from)).squaredNorm();
  out.explained_percent = spread > 0.0 ? 100.0 * (1.0 - rest / spread) : 0.0;
  return out;
}

Result<ClosedLoopSummary> apply_closed_loop(PreprocessResult* est, const std::string& source,
                                            const ClosedLoopOptions& options) {
  ClosedLoopSummary s;
  s.model = options.model;
  const std::string src = source.empty() ? std::string("data") : source;
  const std::string& name = options.reference_name;
  Dataset& d = est->data;
  const bool have = est->r.size() == d.size() && d.size() > 0;
  const bool varies =
      have && est->r.maxCoeff() - est->r.minCoeff() > 1e-12 * std::max(1.0, est->r.cwiseAbs().maxCoeff());
  if (options.mode == ClosedLoop::kNo) {
    s.decision = "no (--closed-loop no)";
    return s;
  }
  if (!varies) {
    if (options.mode == ClosedLoop::kYes) {
      return fail(ErrorCode::kBadData, src + ": --closed-loop yes needs a reference column that varies; " +
                                           (have ? "the reference '" + name + "' is constant"
                                                 : "the log has no column '" + name + "' (--reference-col)"));
    }
    s.decision = have ? "no (auto: the reference '" + name +
                            "' is constant, so it cannot separate the loop's noise from the plant; if the loop was "
                            "closed, the fit of u -> y is biased)"
                      : "no (auto: the log has no reference column '" + name + "')";
    return s;
  }
  const std::string where = src + " sample " + std::to_string(est->first_sample);
  const std::string what = "reference " + name;
  auto refused = single_frequency_refusal(est->r, d.sample_time_s, where, what.c_str(), &s.reference_excitation);
  if (refused && options.check_excitation) return fail(ErrorCode::kNotExcited, *refused);
  s.used = true;
  s.decision = std::string(options.mode == ClosedLoop::kYes ? "yes (--closed-loop yes)"
                                                            : "yes (auto: the reference '" + name + "' varies)");
  s.u_measured = d.u;
  if (options.model == ClosedLoopModel::kReference) {
    est->u_offset = est->r(0);
    d.u = est->r.array() - est->r(0);
    est->rest_samples = static_cast<int>(rest_samples(d.u));
    s.method = "closed-loop(" + name + "->y)+";
    return s;
  }
  auto proj = project_on_reference(d.u, est->r, d.sample_time_s);
  if (!proj) return std::unexpected(proj.error());
  // Stage 2 on the samples where u_r is known (the FIR's edges left out): the initial state there is free.
  const Eigen::Index from = proj->fit_from, len = proj->fit_to - proj->fit_from;
  s.y_measured = d.y;
  d.u = proj->u_r.segment(from, len);
  d.y = Eigen::VectorXd(d.y.segment(from, len));
  d.t0_s += static_cast<double>(from) * d.sample_time_s;
  est->r = Eigen::VectorXd(est->r.segment(from, len));
  est->first_sample += static_cast<int>(from);
  est->trimmed_samples += static_cast<int>(from);
  est->rest_samples = static_cast<int>(rest_samples(d.u));
  s.edge_samples_dropped = static_cast<int>(proj->u_r.size() - len);
  s.method = "two-stage(u on " + name + ")+";
  s.projection = std::move(*proj);
  return s;
}

void refine_closed_loop(const ClosedLoopOptions& options, ClosedLoopSummary* summary, PreprocessResult* est,
                        FitResult* fit, Eigen::VectorXd* innovations, Eigen::VectorXd* innovations_u) {
  if (!summary->used || summary->model != ClosedLoopModel::kPlant || !summary->projection) return;
  if (!options.refine) {
    summary->refinement = "not asked: the two-stage fit stands";
    return;
  }
  const ReferenceProjection& p = *summary->projection;
  // The start's covariance in the sandwich form (its residuals hold the loop's noise, coloured), for the
  // refinement's specification check.
  FitResult start = *fit;
  const Dataset& d = est->data;
  const OeSimulator sim(fit->structure, d.u, d.sample_time_s);
  const auto np = static_cast<Eigen::Index>(fit->theta.size());
  Eigen::VectorXd ys(d.size());
  Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> jr(d.size(), np);
  if (sim.simulate(fit->theta.data(), ys.data(), jr.data())) {
    const Eigen::VectorXd e = d.y - ys;
    const int lags = sandwich_lags(e, 2.0 / std::sqrt(static_cast<double>(d.size())), 20);
    const Eigen::MatrixXd t = search_jacobian(fit->structure, fit->theta);
    auto sw = sandwich_covariance(Eigen::MatrixXd(jr) * t, e, lags);
    if (sw) sw = map_covariance(std::move(*sw), t);
    if (sw) start.covariance = sw->covariance;
  }
  auto pem = refine_under_feedback(summary->u_measured, summary->y_measured, p.fit_from, p.fit_to,
                                   est->data.sample_time_s, start, options.load_hold_samples);
  if (!pem) {
    summary->refinement = "not run (" + pem.error().message + "): the two-stage fit stands";
    return;
  }
  const std::string rms =
      "innovations' rms " + g(pem->start_rms) + " -> " + g(pem->refined_rms) +
      (pem->hold_samples > 0 ? ", load held " + std::to_string(pem->hold_samples) + " samples (phase " +
                                   std::to_string(pem->hold_phase) + ")"
                             : ", load pole " + g(pem->alpha) + " per sample") +
      ", " + std::to_string(pem->iterations) + " Levenberg-Marquardt steps, delay " +
      std::to_string(pem->delay_samples) + " samples (two-stage: " + std::to_string(fit->delay_samples) + ")" +
      (pem->gap_limit > 0.0
           ? ", G against the start chi^2 " + g(pem->gap_chi2) + " (99 % point " + g(pem->gap_limit) + ")"
           : std::string());
  if (!pem->used) {
    summary->refinement = "not kept (" + pem->note + "; " + rms + "): the two-stage fit stands";
    return;
  }
  summary->refined = true;
  summary->refinement = "kept: " + rms;
  summary->prediction_fit_percent = pem->prediction_fit_percent;
  *fit = std::move(pem->fit);
  *innovations = std::move(pem->innovations);
  *innovations_u = std::move(pem->innovations_u);
  est->data.u = summary->u_measured.segment(p.fit_from, p.fit_to - p.fit_from);
  est->rest_samples = static_cast<int>(rest_samples(est->data.u));
}

std::string ClosedLoopSummary::report() const {
  std::string s = "closed loop: " + decision + "\n";
  if (!used) return s;
  if (model == ClosedLoopModel::kReference) {
    return s + "             the closed loop r -> y is fitted (--closed-loop-model reference): G(s) below is r -> y\n";
  }
  const ReferenceProjection& p = *projection;
  s += "             plant u -> y by two stages: u's part explained by r (least squares on a " +
       std::to_string(p.fir_taps) + "-tap FIR of r, " + std::to_string(p.fir_lead) + " of them ahead, " +
       g(p.fir_taps * p.sample_time_s) + " s) holds " + strf("%.1f", p.explained_percent) +
       " % of u's variance;\n             the output-error fit of that part -> y (the rest of u is the loop's "
       "noise, left to the residuals), without the FIR's first " +
       std::to_string(p.fit_from) + " and last " + std::to_string(p.u_r.size() - p.fit_to) + " samples\n";
  if (!refinement.empty()) {
    s += "             refined by the direct prediction-error method (measured u, a Kalman predictor of a load at the "
         "input): " +
         refinement + "\n";
  }
  return s;
}

}  // namespace sea::identify
