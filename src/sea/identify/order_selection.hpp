// Order selection (`sea-identify --orders 1:4`): fit every structure with n poles in a range and m zeros,
// 0 <= m <= n - 1, and rank them by an information criterion. On a separate validation record (when
// given) each model is simulated from rest and scored there, which penalizes overfitting by the data
// itself; otherwise the criterion is computed on the estimation data and the ranking says so in a note.
//
// The criterion is BIC = N ln(MSE) + p ln(N) + const (metrics.hpp). BIC rather than AIC: at the record
// lengths of a chirp log (10^4 - 10^5 samples) AIC's 2 p penalty is small against N ln(MSE) and keeps
// adding zeros that only fit noise; BIC's p ln(N) is consistent (picks the true order as N grows). AIC is
// reported beside it. A structure whose fit fails is listed with its error and ranked last. Each structure
// starts, besides its own starts, from the best fit nested in it (FitOptions::nested_start), and one that still
// fits worse than a nested structure is listed as not converged and not ranked.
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
  // The optimizer converged (Ceres' summary) and the fit is no worse, by more than kNestedCostSlack of its cost,
  // than that of a structure exactly nested in this one (fewer poles and as many fewer zeros: a cancelling pair
  // per extra pole gives the same model) nor than its start from a nested fit (FitResult::nested_start_cost): a
  // higher structure holds those models, so a worse fit stopped in a poor basin.
  bool converged = false;
  bool ranked = false;                   // converged and stable: eligible to be chosen
  std::string error;                     // when !ok, or why it was not ranked
  FitResult fit;                         // when ok
  FitMetrics estimation;                 // on the estimation data
  std::optional<FitMetrics> validation;  // on the validation data, when given
  double criterion = 0.0;                // BIC on validation data if given, else on estimation data
};

// The slack of that comparison: a fast pole stands in for "no pole" only up to the Nyquist bound, so a higher
// structure's best may cost marginally more than a nested one's (0.1 % of the cost is 0.0006 points of fit at
// 99 %).
inline constexpr double kNestedCostSlack = 1e-3;

struct OrderSelectionResult {
  std::vector<OrderCandidate> candidates;  // best first
  bool on_validation = false;
  std::string note;  // e.g. "no validation data: ranked on the estimation data"

  const OrderCandidate& best() const { return candidates.front(); }
  // A table: poles, zeros, fit % (estimation, validation), AIC, BIC, the best marked.
  std::string table() const;
};

// A fitted model replayed on another data set.
struct Replay {
  Eigen::VectorXd y_sim;
  OeStructure structure;     // the fit's dynamics and delay, this data set's nuisance parameters
  Eigen::VectorXd nuisance;  // x0, y_level, u_level of this data set (structure's order)
  std::vector<std::string> names;
  std::string note;  // what was estimated on this data set, one line
};

// Simulates a fitted model on a data set with that data set's OWN levels and initial state, as
// MATLAB's compare does with estimated initial conditions: y_level when the fit had one, u_level
// when the fit had levels and this data set's input moves at once (no rest period), x0 when the fit
// estimated one or decided it automatically (then kept only when BIC asks for it here too). The
// model's b and a stay fixed; the output is linear in the nuisance parameters, so one linear least
// squares gives them exactly. With none of those, the model is simulated from rest.
Replay replay_fit(const FitResult& fit, const Dataset& data, bool auto_initial_state);

// The same, y_sim only.
Eigen::VectorXd simulate_fit(const FitResult& fit, const Dataset& data, bool auto_initial_state = false);

// Errors: kInvalidOptions (range empty or outside 1..kMaxPoles, or base.validate() fails for a
// structure), kDidNotConverge when no structure could be fitted (the message carries the first error).
Result<OrderSelectionResult> select_order(const Dataset& estimation, const Dataset* validation, const FitOptions& base,
                                          const OrderRange& range);

}  // namespace sea::identify
