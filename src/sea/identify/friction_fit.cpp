#include "sea/identify/friction_fit.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <utility>

#include "sea/base/format.hpp"
#include "sea/identify/covariance.hpp"

namespace sea::identify {
namespace {

// Finite-difference steps, relative to each parameter's scale: forward while iterating (the simulation is exact
// to ~1e-15, so a 1e-6 step gives ~9 digits of the derivative), central for the covariance (1e-5: wider than the
// kinks of single stops, so the derivative is that of the cost's smooth trend).
constexpr double kForwardStep = 1e-6;
constexpr double kCentralStep = 1e-5;
// Converged when an accepted step lowers the cost by less than this share: at N = 60 000 and 5 % noise a drop of
// 1e-8 of the cost is 3e-4 of one sigma^2, far below what moves an estimate by a share of its sigma.
constexpr double kCostTolerance = 1e-8;

double rms(const Eigen::VectorXd& v) { return v.size() > 0 ? std::sqrt((v.array() - v.mean()).square().mean()) : 0.0; }

// The least-squares problem of one structure.
class Problem {
 public:
  Problem(const Dataset& data, const FrictionStructure& s, const FitResult& linear)
      : data_(data), sim_(s, data.u, data.sample_time_s), s_(s) {
    const int p = s.num_parameters();
    scale_ = Eigen::VectorXd::Ones(p);
    lower_ = Eigen::VectorXd::Constant(p, -std::numeric_limits<double>::infinity());
    const double y_rms = std::max(rms(data.y), 1e-12);
    const double u_rms = std::max(rms(data.u), 1e-12);
    Eigen::VectorXd dy = Eigen::VectorXd::Zero(std::max<Eigen::Index>(linear.y_sim.size() - 1, 1));
    for (Eigen::Index k = 0; k + 1 < linear.y_sim.size(); ++k) {
      dy(k) = (linear.y_sim(k + 1) - linear.y_sim(k)) / data.sample_time_s;
    }
    v_rms_ = std::max(rms(dy), 1e-12);
    u_amp_ = std::sqrt(2.0) * u_rms;
    const OeStructure& l = s.linear;
    for (int i = 0; i < l.num_model(); ++i) scale_(i) = std::max(std::abs(linear.theta(i)), 1e-6);
    const double b0 = std::max(std::abs(linear.theta(0)), 1e-12);
    for (int i = 0; i < l.num_x0(); ++i) scale_(l.num_model() + i) = (i == 0 ? 1.0 : v_rms_) * y_rms / b0;
    if (l.output_level_index() >= 0) scale_(l.output_level_index()) = y_rms;
    if (l.input_level_index() >= 0) scale_(l.input_level_index()) = u_rms;
    const int f = s.friction_index();
    for (int i = f; i < p; ++i) {
      scale_(i) = u_amp_;
      lower_(i) = 0.0;
    }
    if (s.stribeck) {
      scale_(p - 1) = v_rms_;
      lower_(p - 1) = 1e-3 * v_rms_;  // v_s -> 0 is the stiction-without-curve limit, reached continuously
    }
  }

  const FrictionSimulator& sim() const { return sim_; }
  double u_amplitude() const { return u_amp_; }
  double v_rms() const { return v_rms_; }
  const Eigen::VectorXd& lower() const { return lower_; }
  const Eigen::VectorXd& scale() const { return scale_; }

  bool cost(const Eigen::VectorXd& th, Eigen::VectorXd* ys, double* c) const {
    ys->resize(data_.size());
    if (!sim_.simulate(th.data(), ys->data())) return false;
    *c = 0.5 * (*ys - data_.y).squaredNorm();
    return std::isfinite(*c);
  }

  // d y_sim / d theta by differences (forward, or central), N x p. A step that leaves the feasible set (a level
  // below 0, a pole beyond Nyquist) is taken to the other side.
  bool jacobian(const Eigen::VectorXd& th, const Eigen::VectorXd& ys, bool central, Eigen::MatrixXd* jac) const {
    const Eigen::Index n = data_.size();
    jac->resize(n, th.size());
    Eigen::VectorXd tp = th, yp(n), ym(n);
    for (Eigen::Index i = 0; i < th.size(); ++i) {
      const double h = (central ? kCentralStep : kForwardStep) * scale_(i);
      if (central) {
        tp(i) = th(i) + h;
        const bool up = sim_.simulate(tp.data(), yp.data());
        tp(i) = std::max(th(i) - h, lower_(i));
        const double down_step = th(i) - tp(i);
        const bool down = down_step > 0.0 && sim_.simulate(tp.data(), ym.data());
        tp(i) = th(i);
        if (up && down) {
          jac->col(i) = (yp - ym) / (h + down_step);
        } else if (up) {
          jac->col(i) = (yp - ys) / h;
        } else if (down) {
          jac->col(i) = (ys - ym) / down_step;
        } else {
          return false;
        }
      } else {
        tp(i) = th(i) + h;
        if (sim_.simulate(tp.data(), yp.data())) {
          jac->col(i) = (yp - ys) / h;
        } else {
          tp(i) = th(i) - h;
          if (tp(i) < lower_(i) || !sim_.simulate(tp.data(), yp.data())) return false;
          jac->col(i) = (ys - yp) / h;
        }
        tp(i) = th(i);
      }
    }
    return jac->allFinite();
  }

 private:
  const Dataset& data_;
  FrictionSimulator sim_;
  FrictionStructure s_;
  Eigen::VectorXd scale_, lower_;
  double v_rms_ = 0.0, u_amp_ = 0.0;
};

struct LmResult {
  Eigen::VectorXd theta, y_sim;
  double cost = 0.0;
  int iterations = 0;
  bool converged = false;
};

// Levenberg-Marquardt with Marquardt's scaling and an active set at the lower bounds (see the header).
LmResult levenberg_marquardt(const Problem& p, const Dataset& data, Eigen::VectorXd theta, Eigen::VectorXd ys,
                             double cost, int max_iterations) {
  LmResult r;
  double lambda = 1e-3;
  const Eigen::Index np = theta.size();
  Eigen::MatrixXd jac;
  for (int it = 0; it < max_iterations; ++it) {
    r.iterations = it + 1;
    if (!p.jacobian(theta, ys, false, &jac)) break;
    const Eigen::VectorXd res = ys - data.y;
    const Eigen::MatrixXd h = jac.transpose() * jac;
    const Eigen::VectorXd g = jac.transpose() * res;
    std::vector<Eigen::Index> free;
    for (Eigen::Index i = 0; i < np; ++i) {
      const bool at_bound = theta(i) <= p.lower()(i) + 1e-12 * p.scale()(i);
      if (!(at_bound && g(i) > 0.0)) free.push_back(i);
    }
    const auto nf = static_cast<Eigen::Index>(free.size());
    if (nf == 0) {
      r.converged = true;
      break;
    }
    Eigen::MatrixXd hf(nf, nf);
    Eigen::VectorXd gf(nf);
    for (Eigen::Index a = 0; a < nf; ++a) {
      gf(a) = g(free[a]);
      for (Eigen::Index b = 0; b < nf; ++b) hf(a, b) = h(free[a], free[b]);
    }
    const double dmax = hf.diagonal().maxCoeff();
    bool accepted = false;
    bool small_step = false;
    double new_cost = cost;
    for (int attempt = 0; attempt < 14; ++attempt) {
      Eigen::MatrixXd a = hf;
      for (Eigen::Index k = 0; k < nf; ++k) a(k, k) += lambda * std::max(hf(k, k), 1e-12 * dmax);
      const Eigen::VectorXd step = a.ldlt().solve(-gf);
      Eigen::VectorXd tn = theta;
      double rel = 0.0;
      for (Eigen::Index k = 0; k < nf; ++k) {
        const Eigen::Index i = free[k];
        tn(i) = std::max(theta(i) + step(k), p.lower()(i));
        rel = std::max(rel, std::abs(tn(i) - theta(i)) / p.scale()(i));
      }
      Eigen::VectorXd yn;
      double cn = 0.0;
      if (step.allFinite() && p.cost(tn, &yn, &cn) && cn < cost) {
        small_step = rel < 1e-9;
        new_cost = cn;
        theta = std::move(tn);
        ys = std::move(yn);
        lambda = std::max(lambda / 3.0, 1e-12);
        accepted = true;
        break;
      }
      if (rel < 1e-12) break;  // no step left to try: a minimum to the precision of the simulation
      lambda *= 5.0;
    }
    if (!accepted) {
      r.converged = true;  // no descent: a (local) minimum, to the kinks of the cost
      break;
    }
    const double drop = (cost - new_cost) / std::max(cost, 1e-300);
    cost = new_cost;
    if (drop < kCostTolerance || small_step) {
      r.converged = true;
      break;
    }
  }
  r.theta = std::move(theta);
  r.y_sim = std::move(ys);
  r.cost = cost;
  return r;
}

// The cheapest of the starts (a derivative-free screen), or false when none simulates.
bool best_start(const Problem& p, const std::vector<Eigen::VectorXd>& starts, Eigen::VectorXd* theta,
                Eigen::VectorXd* ys, double* cost) {
  bool any = false;
  for (const auto& th : starts) {
    Eigen::VectorXd y;
    double c = 0.0;
    if (p.cost(th, &y, &c) && (!any || c < *cost)) {
      *theta = th;
      *ys = std::move(y);
      *cost = c;
      any = true;
    }
  }
  return any;
}

// The covariance of the fit: central-difference Jacobian, white or sandwich (as identify.cpp does for the linear
// path).
void set_covariance(const Problem& p, const Dataset& data, const FrictionFitOptions& o, FrictionFit* f) {
  const Eigen::Index np = f->theta.size();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  f->std = Eigen::VectorXd::Constant(np, nan);
  f->covariance = Eigen::MatrixXd::Constant(np, np, nan);
  f->noise_std = std::sqrt(2.0 * f->cost / static_cast<double>(std::max<Eigen::Index>(data.size() - np, 1)));
  Eigen::MatrixXd jac;
  if (!p.jacobian(f->theta, f->y_sim, true, &jac)) {
    f->covariance_method = "not computed (the simulation fails next to the optimum)";
    return;
  }
  const Eigen::VectorXd e = data.y - f->y_sim;
  const ResidualTestResult rt = test_residuals(e, data.u, o.residuals);
  Result<ParameterCovariance> cov = fail(ErrorCode::kNumerical, "");
  if (rt.autocorrelation_pass) {
    cov = parameter_covariance(jac.transpose() * jac, 2.0 * f->cost, data.size());
    f->covariance_method = "white-noise formula sigma^2 (J^T J)^-1, J by central differences of the exact simulation";
  } else {
    const int lags = sandwich_lags(e, rt.bound, o.residuals.max_lag);
    cov = sandwich_covariance(jac, e, lags);
    f->covariance_method = "sandwich form for coloured residuals (Bartlett window, " + std::to_string(lags) +
                           " lags), J by central differences of the exact simulation";
  }
  if (cov) {
    f->covariance = cov->covariance;
    f->std = cov->std;
  } else {
    f->covariance_method += " failed: " + cov.error().message;
  }
}

// How many residual samples count as one independent one: the long-run variance ratio 1 + 2 sum_k w_k rho(k) of
// the residuals (Bartlett weights w_k = 1 - k / (L + 1) over the sandwich covariance's lag window), at least 1.
// White residuals give 1; a smooth model error gives tens to hundreds.
double correlation_time(const Eigen::VectorXd& e_in, const ResidualTestOptions& o) {
  const Eigen::VectorXd e = e_in.array() - e_in.mean();
  const double ee = e.squaredNorm();
  if (!(ee > 0.0)) return 1.0;
  const int lags = sandwich_lags(e, o.z / std::sqrt(static_cast<double>(e.size())), o.max_lag);
  const Eigen::Index n = e.size();
  double tau = 1.0;
  for (int k = 1; k <= lags && k < n; ++k) {
    const double rho = e.tail(n - k).dot(e.head(n - k)) / ee;
    tau += 2.0 * (1.0 - static_cast<double>(k) / (lags + 1)) * rho;
  }
  return std::max(tau, 1.0);
}

// The BIC drop from `from` to `to` beyond the price of `extra` parameters, on the effective sample count n / tau
// (tau: correlation_time of the residuals, the larger of the two models'), so that coloured residuals do not count
// as more evidence than they hold.
struct BicGain {
  double gain = 0.0;
  double samples = 0.0;  // effective
};
BicGain bic_gain(const FrictionFitOptions& o, const Dataset& data, const Eigen::VectorXd& sim_from, double cost_from,
                 const Eigen::VectorXd& sim_to, double cost_to, int extra) {
  const double tau =
      std::max(correlation_time(data.y - sim_from, o.residuals), correlation_time(data.y - sim_to, o.residuals));
  const double nd = static_cast<double>(data.size()) / tau;
  return {nd * std::log(cost_from / std::max(cost_to, 1e-300)) - extra * std::log(nd), nd};
}

std::string g3(double v) { return strf("%.3g", v); }

}  // namespace

plant::FrictionLaw FrictionFit::law_std() const {
  plant::FrictionLaw s;
  const int f = structure.friction_index();
  auto at = [&](int i) { return std.size() > f + i && std::isfinite(std(f + i)) ? std(f + i) : 0.0; };
  s.coulomb_positive = at(0);
  s.coulomb_negative = structure.asymmetric ? at(1) : at(0);
  if (structure.stribeck) {
    const int i = structure.asymmetric ? 2 : 1;
    s.stiction = at(i);
    s.stribeck_velocity = at(i + 1);
  }
  return s;
}

namespace {

// More Coulomb starts for a drive without a spring. Its linear fit can lose the damping altogether where the drive
// stops and goes (friction holds it, which a linear integrator can only mimic as a pure double integrator: a1 -> 0
// on the UNDCMotor's stairs record), so the linear start is no start: a1 over a grid spanning the record's time
// scales (4 / record length to 0.3 x Nyquist, 5 points) times the level over 3-35 % of the input's amplitude, each
// with b0 (and the output level) by least squares: y = b0 x1 + y_level is linear in them, since neither x1 nor the
// stops depend on b0 under Coulomb friction (stuck while |u - level| <= F_c).
void add_integrator_starts(const Problem& p, const Dataset& data, const FitResult& linear, const FrictionStructure& s,
                           std::vector<Eigen::VectorXd>* starts) {
  const int nl = s.linear.num_parameters();
  const double t = data.sample_time_s;
  const double lo = 4.0 / (static_cast<double>(data.size()) * t), hi = 0.3 * std::numbers::pi / t;
  if (!(hi > lo)) return;
  const int level = s.linear.output_level_index();
  Eigen::VectorXd th(s.num_parameters()), y(data.size());
  th.head(nl) = linear.theta.head(nl);
  for (int i = 0; i < 5; ++i) {
    th(1) = lo * std::pow(hi / lo, i / 4.0);
    for (double share : {0.03, 0.1, 0.2, 0.35}) {
      th(0) = 1.0;
      if (level >= 0) th(level) = 0.0;
      th(s.friction_index()) = share * p.u_amplitude();
      if (!p.sim().simulate(th.data(), y.data())) continue;
      if (level >= 0) {
        Eigen::MatrixXd a(data.size(), 2);
        a.col(0) = y;
        a.col(1).setOnes();
        const Eigen::Vector2d b = a.colPivHouseholderQr().solve(data.y);
        th(0) = b(0);
        th(level) = b(1);
      } else {
        th(0) = y.dot(data.y) / std::max(y.squaredNorm(), 1e-300);
      }
      if (std::isfinite(th(0)) && th(0) != 0.0) starts->push_back(th);
    }
  }
}

// Fits s from the linear fit (from == nullptr, s Coulomb and symmetric) or from a fitted structure nested in s.
Result<FrictionFit> fit_from(const Dataset& data, const FitResult& linear, const FrictionStructure& s,
                             const FrictionFitOptions& options, const FrictionFit* from) {
  const Problem p(data, s, linear);
  const int nl = s.linear.num_parameters();
  const int f = s.friction_index();
  std::vector<Eigen::VectorXd> starts;
  auto with = [&](const Eigen::VectorXd& lin, std::initializer_list<double> levels) {
    Eigen::VectorXd th(s.num_parameters());
    th.head(nl) = lin.head(nl);
    int i = f;
    for (double v : levels) th(i++) = v;
    starts.push_back(th);
  };
  if (from == nullptr) {
    // Coulomb from the linear model: the level over 0-40 % of the input's amplitude.
    for (double share : {0.0, 0.01, 0.03, 0.07, 0.15, 0.25, 0.4}) with(linear.theta, {share * p.u_amplitude()});
    if (s.linear.integrators > 0) add_integrator_starts(p, data, linear, s, &starts);
  } else {
    const plant::FrictionLaw l = from->law();
    const Eigen::VectorXd lin = from->theta.head(nl);
    if (s.asymmetric && !from->structure.asymmetric) {
      // The symmetric model itself, and the level moved to either side.
      const double fc = l.coulomb_positive;
      for (double split : {0.0, 0.2, -0.2}) {
        if (s.stribeck) {
          with(lin, {fc * (1 + split), fc * (1 - split), l.stiction, l.stribeck_velocity});
        } else {
          with(lin, {fc * (1 + split), fc * (1 - split)});
        }
      }
    } else {
      // A Stribeck curve from the Coulomb model: the Coulomb model itself (no stiction) and a grid of peaks
      // and velocities.
      const double fcp = l.coulomb_positive, fcn = l.coulomb_negative;
      const double vs0 = p.v_rms();
      auto add = [&](double scale, double st, double vs) {
        if (s.asymmetric) {
          with(lin, {fcp * scale, fcn * scale, st, vs});
        } else {
          with(lin, {fcp * scale, st, vs});
        }
      };
      add(1.0, 0.0, 0.1 * vs0);
      for (double st : {0.5, 1.0}) {
        for (double vs : {0.03, 0.1, 0.3, 1.0}) add(1.0, st * l.coulomb_mean(), vs * vs0);
      }
    }
  }
  Eigen::VectorXd th, ys;
  double cost = 0.0;
  if (!best_start(p, starts, &th, &ys, &cost)) {
    return fail(ErrorCode::kDidNotConverge, "friction fit: no start gives a finite simulation of the model");
  }
  LmResult lm = levenberg_marquardt(p, data, std::move(th), std::move(ys), cost, options.max_iterations);
  FrictionFit out;
  out.structure = s;
  out.names = friction_parameter_names(s);
  out.theta = std::move(lm.theta);
  out.y_sim = std::move(lm.y_sim);
  out.cost = lm.cost;
  out.iterations = lm.iterations;
  out.converged = lm.converged;
  set_covariance(p, data, options, &out);
  return out;
}

// The structures the friction model covers: 2 poles, 0 zeros, with a spring (a0 fitted) or without (one pole fixed
// at the origin, a0 = 0).
bool is_second_order(const FitResult& linear) {
  const OeStructure& s = linear.structure;
  return s.poles == 2 && s.zeros == 0 && s.integrators <= 1 && linear.theta.size() >= s.num_model();
}

}  // namespace

Result<FrictionFit> fit_friction(const Dataset& data, const FitResult& linear, const FrictionStructure& s,
                                 const FrictionFitOptions& options) {
  if (!is_second_order(linear)) {
    return fail(ErrorCode::kInvalidOptions, "friction fit: only for 2 poles and 0 zeros (at most 1 integrator)");
  }
  FrictionStructure c{.linear = linear.structure};
  auto fit = fit_from(data, linear, c, options, nullptr);
  if (!fit) return fit;
  if (s.stribeck) {
    FrictionStructure st = c;
    st.stribeck = true;
    auto next = fit_from(data, linear, st, options, &*fit);
    if (!next) return next;
    fit = std::move(next);
  }
  if (s.asymmetric) {
    auto next = fit_from(data, linear, s, options, &*fit);
    if (!next) return next;
    fit = std::move(next);
  }
  return fit;
}

Result<FrictionOutcome> decide_friction(const Dataset& data, const FitResult& linear, const FrictionFitOptions& options,
                                        bool probe) {
  FrictionOutcome out;
  out.asked = options.choice;
  const std::string margin = g3(kFrictionBicMargin);
  if (!is_second_order(linear)) {
    out.decision = "none: friction is fitted for the 2-pole, 0-zero structure only (with at most 1 integrator)";
    return out;
  }
  if (options.choice == FrictionChoice::kNone && !probe) {
    out.decision = "none (--friction none)";
    return out;
  }
  auto coulomb = fit_from(data, linear, FrictionStructure{.linear = linear.structure}, options, nullptr);
  if (!coulomb) {
    if (options.choice == FrictionChoice::kCoulomb || options.choice == FrictionChoice::kStribeck) {
      return std::unexpected(coulomb.error());
    }
    out.decision = "none: the friction fit failed (" + coulomb.error().message + ")";
    return out;
  }
  const BicGain b1 = bic_gain(options, data, linear.y_sim, linear.cost, coulomb->y_sim, coulomb->cost, 1);
  const double g1 = b1.gain;
  out.bic_gain = g1 - kFrictionBicMargin;
  const bool take1 = g1 > kFrictionBicMargin;
  const std::string why1 = "a Coulomb friction model lowers BIC by " + g3(g1) + " beyond its price (margin " + margin +
                           ", on " + g3(b1.samples) + " effective samples)";
  if (options.choice == FrictionChoice::kNone) {
    out.decision = "none (--friction none); " + why1;
    return out;
  }
  if (options.choice == FrictionChoice::kAuto && !take1) {
    out.decision = "none: " + why1 + ": not enough";
    return out;
  }
  FrictionFit best = std::move(*coulomb);
  std::string decision = options.choice == FrictionChoice::kAuto
                             ? why1
                             : "--friction " + std::string(name_or(kFrictionChoiceNames, options.choice, "?"));
  // Asymmetry: F_c+ and F_c- apart, kept by the same rule, decided on the Coulomb model (where it shows as the
  // level's two sides; the Stribeck structure then inherits it, so its costlier fit runs once).
  if (options.symmetry == FrictionSymmetry::kSymmetric) {
    decision += "; symmetric (--friction-symmetry symmetric)";
  } else {
    FrictionStructure sa = best.structure;
    sa.asymmetric = true;
    auto as = fit_from(data, linear, sa, options, &best);
    if (!as && options.symmetry == FrictionSymmetry::kAsymmetric) return std::unexpected(as.error());
    if (as) {
      const double g3v = bic_gain(options, data, best.y_sim, best.cost, as->y_sim, as->cost, 1).gain;
      if (options.symmetry == FrictionSymmetry::kAsymmetric) {
        decision += "; F_c+ != F_c- (--friction-symmetry asymmetric; BIC " + g3(g3v) + ")";
        best = std::move(*as);
      } else if (g3v > kFrictionBicMargin) {
        decision += "; F_c+ != F_c- lowers it by " + g3(g3v) + " more";
        best = std::move(*as);
      } else {
        decision += "; symmetric (F_c+ != F_c- would lower it by " + g3(g3v) + ")";
      }
    }
  }
  // The Stribeck structure (stiction and its velocity) against the Coulomb model.
  if (options.choice != FrictionChoice::kCoulomb) {
    FrictionStructure ss = best.structure;
    ss.stribeck = true;
    auto st = fit_from(data, linear, ss, options, &best);
    if (!st && options.choice == FrictionChoice::kStribeck) return std::unexpected(st.error());
    if (st) {
      const double g2 = bic_gain(options, data, best.y_sim, best.cost, st->y_sim, st->cost, 2).gain;
      if (options.choice == FrictionChoice::kStribeck || g2 > kFrictionBicMargin) {
        decision += "; stiction and a Stribeck curve lower it by " + g3(g2) + " more";
        best = std::move(*st);
      } else {
        decision += "; a Stribeck curve would lower it by only " + g3(g2) + " (kept Coulomb)";
      }
    }
  }
  out.bic_gain = bic_gain(options, data, linear.y_sim, linear.cost, best.y_sim, best.cost,
                          best.structure.num_parameters() - linear.structure.num_parameters())
                     .gain -
                 kFrictionBicMargin;
  out.decision = std::string(best.model()) + ": " + decision;
  out.fit = std::move(best);
  return out;
}

void adopt_friction_fit(const FrictionFit& f, FitResult* fit) {
  const int nl = f.structure.linear.num_parameters();
  fit->theta = f.theta.head(nl);
  fit->tf = theta_to_tf(f.structure.linear, fit->theta);
  fit->std = f.std.head(nl);
  fit->covariance = f.covariance.topLeftCorner(nl, nl);
  fit->y_sim = f.y_sim;
  fit->cost = f.cost;
  fit->noise_std = f.noise_std;
  // A friction fit stopped at its iteration limit still costs less than the converged linear fit it started from
  // (it is kept only then): the result stands, with the warning friction_warnings() gives, rather than failing the
  // whole identification as "did not converge".
  fit->method += f.converged ? "+friction(lm)" : "+friction(lm, iteration limit)";
}

Eigen::VectorXd replay_friction(const FrictionFit& f, const Dataset& data) {
  FrictionStructure s = f.structure;
  Eigen::VectorXd th = f.theta;
  const OeStructure& l = s.linear;
  for (int i = 0; i < l.num_x0(); ++i) th(l.num_model() + i) = 0.0;
  const FrictionSimulator sim(s, data.u, data.sample_time_s);
  Eigen::VectorXd y = sim.simulate(th);
  if (y.size() == 0) return y;
  if (l.output_level_index() >= 0) y.array() += (data.y - y).mean();
  return y;
}

std::string friction_report(const FrictionOutcome& o) {
  std::string s = "friction:    " + o.decision + "\n";
  if (!o.fit) return s;
  const FrictionFit& f = *o.fit;
  const plant::FrictionLaw l = f.law();
  s += "  friction at the input, u units, against v = y' sign(b0): F = F_c";
  // With the integrator (a0 = 0) no spring holds the mass: the input alone (less its level) must pass the breakaway.
  const char* net = f.structure.linear.integrators > 0 ? "|u|" : "|u - (a0/b0) y|";
  s += f.structure.stribeck
           ? std::string(" + F_st exp(-(v / v_s)^2) while sliding, stuck while ") + net + " <= F_c + F_st\n"
           : std::string(" while sliding, stuck while ") + net + " <= F_c\n";
  char line[160];
  const int first = f.structure.friction_index();
  for (int i = first; i < f.theta.size(); ++i) {
    const double v = f.theta(i), sd = f.std(i);
    const std::string& name = f.names[static_cast<std::size_t>(i)];
    const char* unit = name == "vs" ? "y/s" : "u";
    if (std::isfinite(sd)) {
      std::snprintf(line, sizeof line, "  %-8s %14.6g %14.3g %8.2f%%  (%s)\n", name.c_str(), v, sd,
                    v != 0.0 ? 100.0 * sd / std::abs(v) : 0.0, unit);
    } else {
      std::snprintf(line, sizeof line, "  %-8s %14.6g %14s %9s  (%s)\n", name.c_str(), v, "n/a", "n/a", unit);
    }
    s += line;
  }
  if (f.structure.stribeck) s += "  breakaway: +" + g3(l.breakaway(1.0)) + " / -" + g3(l.breakaway(-1.0)) + " u\n";
  s += "  (" + std::to_string(f.iterations) + " Levenberg-Marquardt iterations, " +
       (f.converged ? "converged" : "NOT converged") + "; sigma: " + f.covariance_method + ")\n";
  return s;
}

std::vector<std::string> friction_warnings(const FrictionOutcome& o, double max_relative_std) {
  std::vector<std::string> w;
  if (!o.fit) return w;
  const FrictionFit& f = *o.fit;
  if (!f.converged) w.push_back("the friction fit stopped at its iteration limit before converging");
  for (int i = f.structure.friction_index(); i < f.theta.size(); ++i) {
    const double v = f.theta(i), sd = f.std(i);
    if (!std::isfinite(sd) || std::abs(sd) > max_relative_std * std::abs(v)) {
      w.push_back("friction parameter " + f.names[static_cast<std::size_t>(i)] + " is poorly determined: " + g3(v) +
                  " +- " + (std::isfinite(sd) ? g3(sd) : std::string("n/a")) +
                  "; more excitation near zero velocity, or --friction coulomb");
    }
  }
  return w;
}

std::string input_correlation_warning(const FrictionOutcome& o) {
  std::string base = "residuals correlate with the input: the model misses input-output dynamics (order, delay)";
  if (o.fit) {
    return "residuals correlate with the input even with the " + std::string(o.model()) +
           " friction model: it misses input-output dynamics (order, delay) or friction of another shape";
  }
  if (o.bic_gain && *o.bic_gain > 0.0) {
    // Only --friction none gets here with a gain (auto keeps a model that has one).
    return "residuals correlate with the input: FRICTION explains it (a Coulomb friction model lowers BIC by " +
           g3(*o.bic_gain + kFrictionBicMargin) + " beyond its price): try --friction auto";
  }
  if (o.bic_gain) return base + "; a friction model was tried and does not explain it";
  return base;
}

}  // namespace sea::identify
