#include "sea/identify/order_selection.hpp"

#include <algorithm>
#include <cstdio>
#include <limits>

#include "sea/lti/simulate.hpp"

namespace sea::identify {

Eigen::VectorXd simulate_fit(const FitResult& fit, const Dataset& data) {
  return lti::simulate_zoh(fit.tf, data.u, data.sample_time_s, fit.delay_samples);
}

Result<OrderSelectionResult> select_order(const Dataset& estimation, const Dataset* validation,
                                          const FitOptions& base, const OrderRange& range) {
  if (range.min_poles < 1 || range.max_poles > kMaxPoles || range.min_poles > range.max_poles) {
    return fail(ErrorCode::kInvalidOptions, "orders: expected a range within 1:" + std::to_string(kMaxPoles) +
                                                ", got " + std::to_string(range.min_poles) + ":" +
                                                std::to_string(range.max_poles));
  }
  OrderSelectionResult out;
  out.on_validation = validation != nullptr;
  if (!validation) {
    out.note = "no validation data: ranked on the estimation data (BIC guards against overfitting, a "
               "separate --validate log does so better)";
  }
  std::string first_error;
  for (int n = range.min_poles; n <= range.max_poles; ++n) {
    for (int m = 0; m < n; ++m) {
      OrderCandidate c;
      c.poles = n;
      c.zeros = m;
      FitOptions o = base;
      o.poles = n;
      o.zeros = m;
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
        c.validation = compute_metrics(validation->y, simulate_fit(c.fit, *validation), p);
        c.criterion = c.validation->bic;
      }
      out.candidates.push_back(std::move(c));
    }
  }
  std::stable_sort(out.candidates.begin(), out.candidates.end(),
                   [](const OrderCandidate& a, const OrderCandidate& b) { return a.criterion < b.criterion; });
  if (!out.candidates.front().ok) {
    return fail(ErrorCode::kDidNotConverge, "orders: no structure could be fitted (" + first_error + ")");
  }
  return out;
}

std::string OrderSelectionResult::table() const {
  std::string s;
  char line[160];
  std::snprintf(line, sizeof line, "  %-5s %-5s %10s %10s %14s %14s\n", "poles", "zeros", "fit % est",
                on_validation ? "fit % val" : "", "AIC", "BIC");
  s += line;
  for (std::size_t i = 0; i < candidates.size(); ++i) {
    const auto& c = candidates[i];
    if (!c.ok) {
      std::snprintf(line, sizeof line, "  %-5d %-5d   failed: ", c.poles, c.zeros);
      s += line + c.error + "\n";
      continue;
    }
    const FitMetrics& ranked = c.validation ? *c.validation : c.estimation;
    char val[16] = "";
    if (c.validation) std::snprintf(val, sizeof val, "%.2f", c.validation->fit_percent);
    std::snprintf(line, sizeof line, "  %-5d %-5d %10.2f %10s %14.1f %14.1f%s\n", c.poles, c.zeros,
                  c.estimation.fit_percent, val, ranked.aic, ranked.bic, i == 0 ? "  <- best (BIC)" : "");
    s += line;
  }
  if (!note.empty()) s += "  note: " + note + "\n";
  return s;
}

}  // namespace sea::identify
