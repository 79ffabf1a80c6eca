// Order selection (`sea-identify --orders 1:4`): fit every structure with n poles in a range and m zeros,
// 0 <= m <= n - 1, and rank them by an information criterion. On a separate validation record (when
// given) each model is simulated from rest and scored there, which penalizes overfitting by the data
// itself; otherwise the criterion is computed on the estimation data and the ranking says so in a note.
//
// The criterion is BIC = N ln(MSE) + p ln(N) + const (metrics.hpp). BIC rather than AIC: at the record
// lengths of a chirp log (10^4 - 10^5 samples) AIC's 2 p penalty is small against N ln(MSE) and keeps
// adding zeros that only fit noise; BIC's p ln(N) is consistent (picks the true order as N grows). AIC is
// reported beside it. A structure whose fit fails is listed with its error and ranked last.
// What it does not do: search delays per structure beyond what FitOptions says, or mix in noise models.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "sea/identify/dataset.hpp"
#include "sea/identify/error.hpp"
#include "sea/identify/fit.hpp"
#include "sea/identify/metrics.hpp"

namespace sea::identify {

struct OrderRange {
  int min_poles = 1;
  int max_poles = 4;  // <= kMaxPoles
};

struct OrderCandidate {
  int poles = 0;
  int zeros = 0;
  bool ok = false;
  std::string error;                   // when !ok
  FitResult fit;                       // when ok
  FitMetrics estimation;               // on the estimation data
  std::optional<FitMetrics> validation;  // on the validation data, when given
  double criterion = 0.0;              // BIC on validation data if given, else on estimation data
};

struct OrderSelectionResult {
  std::vector<OrderCandidate> candidates;  // best first
  bool on_validation = false;
  std::string note;                        // e.g. "no validation data: ranked on the estimation data"

  const OrderCandidate& best() const { return candidates.front(); }
  // A table: poles, zeros, fit % (estimation, validation), AIC, BIC, the best marked.
  std::string table() const;
};

// Simulates a fitted model on a data set from rest (zero initial state), with the fit's delay.
Eigen::VectorXd simulate_fit(const FitResult& fit, const Dataset& data);

// Errors: kInvalidOptions (range empty or outside 1..kMaxPoles, or base.validate() fails for a
// structure), kDidNotConverge when no structure could be fitted (the message carries the first error).
Result<OrderSelectionResult> select_order(const Dataset& estimation, const Dataset* validation,
                                          const FitOptions& base, const OrderRange& range);

}  // namespace sea::identify
