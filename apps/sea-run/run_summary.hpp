// The closing summary of a run: the same closed-loop metrics as sea-design's prediction (design/metrics.hpp,
// the same function on the same definitions), side by side with the prediction stored in controller.json.
//
// The error e is the prediction's: e = x1 - x1_nominal, the deviation of the measured x1 = y / c[0] (the
// paper's states) from the nominal discrete closed loop x+ = (A_d + B_d K) x + B_d N r driven by the same r
// from the same start, i.e. what a perfect ISMC would give. So with r = 0 and the paper's d = 200 it is the
// disturbance's effect on the output, and with a reference it is the departure from the designed response.
// For a model whose C is not [c0 0 ...] (a plant with zeros) x1 is not y / c0: e is then in y units.
//
// Agreement: a metric disagrees when |run - predicted| > tolerance * max(|run|, |predicted|) + floor, with
// floors that keep near-zero values from tripping it (the floors are listed in metric_floor()).
#pragma once

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "run_loop.hpp"
#include "run_store.hpp"
#include "sea/design/metrics.hpp"
#include "sea/device/controller.hpp"

namespace sea::run {

struct RunMetrics {
  design::Metrics metrics;
  double mean_d_e = 0.0;         // over the whole run
  double mean_d_e_steady = 0.0;  // over the last 10 % (what the DOB settled on)
  bool e_in_x1_units = true;
  std::size_t samples = 0;
  double sample_time_s = 0.0;
};

// The metrics of the run spooled in `spool` (each record's e from NominalLoop). Errors: kIo reading it back.
io::Result<RunMetrics> run_metrics(const SampleSpool& spool, bool e_in_x1_units, double sample_time_s);

// What controller.json says the same scenario should give (from sea-design's prediction).
struct Prediction {
  std::string scenario;    // e.g. "paper: d = 200 step at 1 s, 6 s"
  std::string controller;  // which row of the table (the selected controller)
  design::Metrics metrics;
  bool has_mean_d_e = false;
  double mean_d_e = 0.0;
};

struct ComparisonRow {
  std::string name;
  double run = 0.0;
  std::optional<double> predicted;
  bool disagrees = false;
};

struct Comparison {
  std::vector<ComparisonRow> rows;
  bool any_disagreement = false;
  double tolerance = 0.25;
};

double metric_floor(const std::string& name);

Comparison compare(const RunMetrics& run, const std::optional<Prediction>& prediction, double tolerance);

// The table as text lines (no trailing newline on each), for stdout and the log's closing comments.
std::vector<std::string> format_summary(const RunMetrics& run, const Comparison& cmp,
                                        const std::optional<Prediction>& prediction);

}  // namespace sea::run
