#include "run_summary.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>

#include "sea/lti/strf.hpp"

namespace sea::run {

std::vector<double> nominal_response(const device::ControllerParams& p, const std::vector<RunSample>& s,
                                     bool* e_in_x1_units) {
  const size_t n = static_cast<size_t>(std::clamp<int>(p.order, 1, device::kMaxOrder));
  bool x1_units = p.c[0] != 0.0f;
  for (size_t j = 1; j < n; ++j) x1_units = x1_units && p.c[j] == 0.0f;
  if (e_in_x1_units != nullptr) *e_in_x1_units = x1_units;
  std::vector<double> out;
  out.reserve(s.size());
  if (s.empty()) return out;
  // The device starts at rest at its first y: x = [y0 / c0, 0, ...] (the controller's reset assumes the same).
  std::array<double, device::kMaxOrder> x{};
  if (p.c[0] != 0.0f) x[0] = static_cast<double>(s.front().y) / static_cast<double>(p.c[0]);
  for (const RunSample& smp : s) {
    double y_n = 0.0;
    for (size_t j = 0; j < n; ++j) y_n += static_cast<double>(p.c[j]) * x[j];
    out.push_back(x1_units ? x[0] : y_n);
    double u0 = static_cast<double>(p.feedforward) * static_cast<double>(smp.r);
    for (size_t j = 0; j < n; ++j) u0 += static_cast<double>(p.k[j]) * x[j];
    std::array<double, device::kMaxOrder> next{};
    for (size_t i = 0; i < n; ++i) {
      double acc = static_cast<double>(p.b_d[i]) * u0;
      for (size_t j = 0; j < n; ++j) acc += static_cast<double>(p.a_d[i][j]) * x[j];
      next[i] = acc;
    }
    x = next;
  }
  return out;
}

RunMetrics run_metrics(const device::ControllerParams& p, const std::vector<RunSample>& samples, double sample_time_s) {
  RunMetrics m;
  m.samples = samples.size();
  m.sample_time_s = sample_time_s;
  const std::vector<double> nominal = nominal_response(p, samples, &m.e_in_x1_units);
  std::vector<double> e, u, s2;
  std::vector<uint8_t> sat;
  e.reserve(samples.size());
  for (size_t k = 0; k < samples.size(); ++k) {
    const double y = static_cast<double>(samples[k].y);
    const double measured = m.e_in_x1_units ? y / static_cast<double>(p.c[0]) : y;
    e.push_back(measured - nominal[k]);
    u.push_back(static_cast<double>(samples[k].u));
    s2.push_back(static_cast<double>(samples[k].s2));
    sat.push_back((samples[k].flags & device::kFlagSaturated) != 0 ? 1 : 0);
  }
  m.metrics = design::compute_metrics(e, u, s2, sat, sample_time_s);
  if (!samples.empty()) {
    double sum = 0.0;
    for (const auto& smp : samples) sum += static_cast<double>(smp.d_e);
    m.mean_d_e = sum / static_cast<double>(samples.size());
    const size_t tail = std::max<size_t>(1, samples.size() / 10);
    double tail_sum = 0.0;
    for (size_t k = samples.size() - tail; k < samples.size(); ++k) tail_sum += static_cast<double>(samples[k].d_e);
    m.mean_d_e_steady = tail_sum / static_cast<double>(tail);
  }
  return m;
}

double metric_floor(const std::string& name) {
  // Absolute slack below which a difference is noise, in each metric's units (x1 units for e: the paper's
  // ISMC keeps max |e1| near 0.016, so 0.005 still separates it from the 0.55 of ISMC+DOB).
  if (name == "max_abs_e" || name == "rms_e" || name == "steady_state_e") return 0.005;
  if (name == "tv_u_per_s") return 5.0;
  if (name == "hf_rms_u") return 1.0;
  if (name == "p2p_u") return 2.0;
  if (name == "s2_band") return 1e-4;
  if (name == "saturation_time_s") return 0.01;
  if (name == "mean_d_e") return 2.0;
  return 0.0;
}

Comparison compare(const RunMetrics& run, const std::optional<Prediction>& prediction, double tolerance) {
  Comparison c;
  c.tolerance = tolerance;
  const auto names = design::metric_names();
  const auto values = design::metric_values(run.metrics);
  std::vector<double> predicted;
  if (prediction) predicted = design::metric_values(prediction->metrics);
  for (size_t i = 0; i < names.size(); ++i) {
    ComparisonRow row;
    row.name = names[i];
    row.run = values[i];
    if (prediction) row.predicted = predicted[i];
    c.rows.push_back(row);
  }
  ComparisonRow de;
  de.name = "mean_d_e";
  de.run = run.mean_d_e;
  if (prediction && prediction->has_mean_d_e) de.predicted = prediction->mean_d_e;
  c.rows.push_back(de);
  for (auto& row : c.rows) {
    if (!row.predicted) continue;
    const double scale = std::max(std::fabs(row.run), std::fabs(*row.predicted));
    row.disagrees = std::fabs(row.run - *row.predicted) > tolerance * scale + metric_floor(row.name);
    c.any_disagreement = c.any_disagreement || row.disagrees;
  }
  return c;
}

std::vector<std::string> format_summary(const RunMetrics& run, const Comparison& cmp,
                                        const std::optional<Prediction>& prediction) {
  using sea::strf;
  std::vector<std::string> lines;
  lines.push_back(strf("summary over %zu samples (%.3f s), e = x1 - x1_nominal%s", run.samples,
                       static_cast<double>(run.samples) * run.sample_time_s,
                       run.e_in_x1_units ? " (x1 = y / c0, the paper's states)" : " (in y units)"));
  if (prediction) {
    lines.push_back("prediction from controller.json: " + prediction->scenario +
                    (prediction->controller.empty() ? "" : ", controller " + prediction->controller));
  }
  lines.push_back(strf("  %-18s %14s %14s", "metric", "run", prediction ? "predicted" : ""));
  for (const auto& row : cmp.rows) {
    lines.push_back(row.predicted ? strf("  %-18s %14.6g %14.6g%s", row.name.c_str(), row.run, *row.predicted,
                                         row.disagrees ? "  <- differs" : "")
                                  : strf("  %-18s %14.6g", row.name.c_str(), row.run));
  }
  lines.push_back(strf("  %-18s %14.6g", "mean_d_e (last 10%)", run.mean_d_e_steady));
  if (prediction) {
    lines.push_back(
        strf("tolerance: |run - predicted| <= %.0f %% of the larger plus a per-metric floor", 100.0 * cmp.tolerance));
  }
  return lines;
}

}  // namespace sea::run
