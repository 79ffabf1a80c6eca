#include "sea/identify/order_selection.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <optional>

#include "sea/identify/preprocess.hpp"
#include "sea/lti/simulate.hpp"
#include "sea/lti/transfer_function.hpp"

namespace sea::identify {

namespace {

// Why a fitted model may not be chosen (empty when it may): it did not converge, or it has a pole
// that is unstable or beyond the Nyquist frequency (the sampled data cannot show such a pole; it
// stands for something the structure lacks, e.g. a feedthrough or a delay).
std::string unacceptable(const FitResult& fit, double sample_time_s) {
  if (!fit.converged) return "the fit did not converge";
  const Eigen::VectorXcd p = lti::poles(fit.tf);
  const double nyquist = std::numbers::pi / sample_time_s;
  for (Eigen::Index i = 0; i < p.size(); ++i) {
    if (!(p(i).real() < 0.0)) return "an unstable pole";
    if (std::abs(p(i)) > nyquist) return "a pole beyond the Nyquist frequency";
  }
  return {};
}

}  // namespace

Replay replay_fit(const FitResult& fit, const Dataset& data, bool auto_initial_state) {
  Replay out;
  OeStructure st = fit.structure;
  if (st.poles == 0) {  // a FitResult not made by fit_transfer_function: dynamics only
    st.poles = fit.tf.order();
    st.zeros = static_cast<int>(fit.tf.num.size()) - 1;
  }
  st.delay_samples = fit.delay_samples;
  const bool levels = st.estimate_output_level;
  st.estimate_input_level = levels && rest_samples(data.u) <= 1;
  const bool try_x0 = st.estimate_initial_state || auto_initial_state;
  const int nm = st.num_model();
  OeStructure dyn;
  dyn.poles = st.poles;
  dyn.zeros = st.zeros;
  const Eigen::VectorXd model = fit.theta.size() >= nm ? Eigen::VectorXd(fit.theta.head(nm)) : tf_to_theta(dyn, fit.tf);

  // y_sim = y0 + Jn nu exactly (the output is linear in x0, y_level and u_level).
  auto solve = [&](const OeStructure& s, double* ssr) {
    const int p = s.num_parameters();
    Eigen::VectorXd theta = Eigen::VectorXd::Zero(p);
    theta.head(nm) = model;
    const OeSimulator sim(s, data.u, data.sample_time_s);
    Eigen::VectorXd y0(data.size());
    Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> jac(data.size(), p);
    if (!sim.simulate(theta.data(), y0.data(), jac.data())) {
      *ssr = std::numeric_limits<double>::infinity();
      return theta;
    }
    if (p > nm) {
      const Eigen::MatrixXd jn = jac.rightCols(p - nm);
      const Eigen::VectorXd nu = jn.colPivHouseholderQr().solve(data.y - y0);
      if (nu.allFinite()) theta.tail(p - nm) = nu;
    }
    const Eigen::VectorXd y = sim.simulate(theta);
    *ssr = y.size() == 0 ? std::numeric_limits<double>::infinity() : (data.y - y).squaredNorm();
    return theta;
  };
  OeStructure s0 = st;
  s0.estimate_initial_state = false;
  double ssr0 = 0.0;
  Eigen::VectorXd theta = solve(s0, &ssr0);
  OeStructure chosen = s0;
  if (try_x0) {
    OeStructure s1 = st;
    s1.estimate_initial_state = true;
    s1.estimate_input_level = false;
    double ssr1 = 0.0;
    Eigen::VectorXd t1 = solve(s1, &ssr1);
    const double n = static_cast<double>(data.size());
    const bool take =
        st.estimate_initial_state && !auto_initial_state
            ? true
            : n * std::log(ssr0 / std::max(ssr1, 1e-300)) > (s1.num_parameters() - s0.num_parameters()) * std::log(n);
    if (take && std::isfinite(ssr1)) {
      theta = t1;
      chosen = s1;
    }
  }
  out.structure = chosen;
  out.nuisance = theta.tail(chosen.num_parameters() - nm);
  const std::vector<std::string> all = parameter_names(chosen);
  out.names.assign(all.begin() + nm, all.end());
  const OeSimulator sim(chosen, data.u, data.sample_time_s);
  out.y_sim = sim.simulate(theta);
  if (out.y_sim.size() == 0) {
    out.y_sim = lti::simulate_zoh(fit.tf, data.u, data.sample_time_s, fit.delay_samples);
  }
  if (out.names.empty()) {
    out.note = "simulated from rest";
  } else {
    out.note = "own ";
    for (std::size_t i = 0; i < out.names.size(); ++i) out.note += (i ? ", " : "") + out.names[i];
    out.note += " estimated on this data (model held fixed)";
  }
  return out;
}

Eigen::VectorXd simulate_fit(const FitResult& fit, const Dataset& data, bool auto_initial_state) {
  return replay_fit(fit, data, auto_initial_state).y_sim;
}

Result<OrderSelectionResult> select_order(const Dataset& estimation, const Dataset* validation, const FitOptions& base,
                                          const OrderRange& range) {
  if (range.min_poles < 1 || range.max_poles > kMaxPoles || range.min_poles > range.max_poles) {
    return fail(ErrorCode::kInvalidOptions, "orders: expected a range within 1:" + std::to_string(kMaxPoles) +
                                                ", got " + std::to_string(range.min_poles) + ":" +
                                                std::to_string(range.max_poles));
  }
  OrderSelectionResult out;
  out.on_validation = validation != nullptr;
  if (!validation) {
    out.note =
        "no validation data: ranked on the estimation data (BIC guards against overfitting, a "
        "separate --validate log does so better)";
  }
  std::string first_error;
  // The delay of the best ranked structure so far starts the next one's delay search: it is the
  // delay the data favour, and it spares a second full start (with its global stage) from a poor
  // equation-error estimate, which for over-parametrized structures is often far off.
  std::optional<int> best_delay;
  double best_criterion = std::numeric_limits<double>::infinity();
  for (int n = range.min_poles; n <= range.max_poles; ++n) {
    for (int m = 0; m < n; ++m) {
      OrderCandidate c;
      c.poles = n;
      c.zeros = m;
      FitOptions o = base;
      o.poles = n;
      o.zeros = m;
      if (!o.delay_samples && best_delay) o.start_delay_samples = best_delay;
      if (!validation && std::isfinite(best_criterion)) {
        // The cost at which this structure's BIC (compute_metrics) ties the best so far, with its
        // fewest parameters (x0 not estimated): a fit above it cannot be chosen.
        OeStructure s;
        s.poles = n;
        s.zeros = m;
        s.estimate_initial_state = o.estimate_initial_state;
        s.estimate_output_level = o.estimate_output_level;
        s.estimate_input_level = o.estimate_input_level && !o.estimate_initial_state;
        const double n_samples = static_cast<double>(estimation.size());
        const double gauss = n_samples * (std::log(2.0 * std::numbers::pi) + 1.0);
        o.cost_to_beat =
            0.5 * n_samples * std::exp((best_criterion - s.num_parameters() * std::log(n_samples) - gauss) / n_samples);
      }
      // The best fit so far of a structure nested in this one (fewer or as many poles and zeros, a relative degree
      // no larger): its start, and the bar this fit must not be worse than.
      // Exactly nested: the same relative degree (a cancelling pole-zero pair per extra pole); else nested through
      // fast poles, which only approach "no pole" below the Nyquist bound. The start is the best exactly nested
      // fit, else the best other.
      const OrderCandidate* exact = nullptr;
      const OrderCandidate* close = nullptr;
      for (const auto& prev : out.candidates) {
        if (!prev.ok || prev.poles > n || prev.zeros > m || prev.poles - prev.zeros > n - m) continue;
        const OrderCandidate*& slot = prev.poles - prev.zeros == n - m ? exact : close;
        if (!slot || prev.fit.cost < slot->fit.cost) slot = &prev;
      }
      const OrderCandidate* start = exact ? exact : close;
      if (start) o.nested_start = start->fit.tf;
      if (auto bad = o.validate()) return fail(ErrorCode::kInvalidOptions, *bad);
      auto fit = fit_transfer_function(estimation, o);
      if (!fit) {
        c.ok = false;
        c.error = fit.error().message;
        c.criterion = std::numeric_limits<double>::infinity();
        if (first_error.empty()) first_error = c.error;
        out.candidates.push_back(std::move(c));
        continue;
      }
      c.ok = true;
      c.fit = std::move(*fit);
      const int p = static_cast<int>(c.fit.theta.size());
      c.estimation = compute_metrics(estimation.y, c.fit.y_sim, p);
      c.criterion = c.estimation.bic;
      if (validation) {
        c.validation = compute_metrics(validation->y, simulate_fit(c.fit, *validation, base.auto_initial_state), p);
        // On separate data the residuals themselves judge: BIC of the validation residuals is the
        // validation fit (N ln MSE) with the p ln N price of each parameter.
        c.criterion = c.validation->bic;
      }
      std::string why = unacceptable(c.fit, estimation.sample_time_s);
      char text[160];
      if (why.empty() && exact && c.fit.cost > exact->fit.cost * (1.0 + kNestedCostSlack)) {
        std::snprintf(text, sizeof text, "worse than the nested %d/%d fit (%.2f %% against %.2f %%)", exact->poles,
                      exact->zeros, c.estimation.fit_percent, exact->estimation.fit_percent);
        why = text;
      } else if (why.empty() && start && c.fit.nested_start_cost &&
                 c.fit.cost > *c.fit.nested_start_cost * (1.0 + kNestedCostSlack)) {
        const double start_fit = 100.0 * (1.0 - std::sqrt(*c.fit.nested_start_cost / std::max(c.fit.cost, 1e-300)) *
                                                    (1.0 - c.estimation.fit_percent / 100.0));
        std::snprintf(text, sizeof text, "worse than its start from the %d/%d fit (%.2f %% against %.2f %%)",
                      start->poles, start->zeros, c.estimation.fit_percent, start_fit);
        why = text;
      }
      c.converged = why.empty() || why == "an unstable pole" || why == "a pole beyond the Nyquist frequency";
      c.ranked = why.empty();
      if (!c.ranked) {
        c.error = why;
        c.criterion = std::numeric_limits<double>::infinity();  // listed, never chosen
      }
      if (c.ranked && c.criterion < best_criterion) {
        best_criterion = c.criterion;
        best_delay = c.fit.delay_samples;
      }
      out.candidates.push_back(std::move(c));
    }
  }
  std::stable_sort(out.candidates.begin(), out.candidates.end(), [](const OrderCandidate& a, const OrderCandidate& b) {
    if (a.ranked != b.ranked) return a.ranked;
    return a.criterion < b.criterion;
  });
  if (!out.candidates.front().ranked) {
    const auto& f = out.candidates.front();
    return fail(
        ErrorCode::kDidNotConverge,
        "orders: no structure gave a converged, stable model (" +
            (first_error.empty() ? std::to_string(f.poles) + " poles, " + std::to_string(f.zeros) + " zeros: " + f.error
                                 : first_error) +
            ")");
  }
  return out;
}

std::string OrderSelectionResult::table() const {
  std::string s;
  char line[200];
  std::snprintf(line, sizeof line, "  %-5s %-5s %-5s %-9s %10s %10s %14s %14s\n", "poles", "zeros", "delay",
                "converged", "fit % est", on_validation ? "fit % val" : "", "AIC", "BIC");
  s += line;
  for (std::size_t i = 0; i < candidates.size(); ++i) {
    const auto& c = candidates[i];
    if (!c.ok) {
      std::snprintf(line, sizeof line, "  %-5d %-5d   failed: ", c.poles, c.zeros);
      s += line + c.error + "\n";
      continue;
    }
    char val[16] = "";
    if (c.validation) std::snprintf(val, sizeof val, "%.2f", c.validation->fit_percent);
    std::snprintf(line, sizeof line, "  %-5d %-5d %-5d %-9s %10.2f %10s %14.1f %14.1f", c.poles, c.zeros,
                  c.fit.delay_samples, c.converged ? "yes" : "no", c.estimation.fit_percent, val, c.estimation.aic,
                  c.estimation.bic);
    s += line;
    if (i == 0) s += "  <- best (BIC)";
    if (!c.ranked) s += "  not ranked: " + c.error;
    s += "\n";
  }
  if (!note.empty()) s += "  note: " + note + "\n";
  return s;
}

}  // namespace sea::identify
