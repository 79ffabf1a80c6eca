#include "sea/design/metrics.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace sea::design {
namespace {

// One pass of a 2nd-order Butterworth high-pass (bilinear, prewarped), started at rest relative to x[0] so a
// record that starts at a nonzero level does not count that level as high frequency.
void highpass_pass(std::vector<double>* x, double cutoff_hz, double sample_time_s) {
  const double k = std::tan(std::numbers::pi * cutoff_hz * sample_time_s);
  const double q = std::numbers::sqrt2;
  const double norm = 1.0 / (1.0 + q * k + k * k);
  const double b0 = norm;
  const double b1 = -2.0 * norm;
  const double b2 = norm;
  const double a1 = 2.0 * (k * k - 1.0) * norm;
  const double a2 = (1.0 - q * k + k * k) * norm;
  if (x->empty()) return;
  const double x0 = (*x)[0];
  double z1 = 0.0;
  double z2 = 0.0;
  for (double& v : *x) {
    const double in = v - x0;
    const double out = b0 * in + z1;
    z1 = b1 * in - a1 * out + z2;
    z2 = b2 * in - a2 * out;
    v = out;
  }
}

}  // namespace

std::vector<double> zero_phase_highpass(std::span<const double> x, double cutoff_hz, double sample_time_s) {
  std::vector<double> y(x.begin(), x.end());
  highpass_pass(&y, cutoff_hz, sample_time_s);
  std::reverse(y.begin(), y.end());
  highpass_pass(&y, cutoff_hz, sample_time_s);
  std::reverse(y.begin(), y.end());
  return y;
}

Metrics compute_metrics(std::span<const double> e, std::span<const double> u, std::span<const double> s2,
                        std::span<const uint8_t> saturated, double sample_time_s, const MetricsOptions& options) {
  Metrics m;
  const size_t n = e.size();
  if (n == 0 || u.size() != n) return m;
  const double duration_s = static_cast<double>(n) * sample_time_s;
  double sum2 = 0.0;
  for (double v : e) {
    m.max_abs_e = std::max(m.max_abs_e, std::fabs(v));
    sum2 += v * v;
  }
  m.rms_e = std::sqrt(sum2 / static_cast<double>(n));
  const size_t tail = std::max<size_t>(1, static_cast<size_t>(options.steady_fraction * static_cast<double>(n)));
  double tail_sum = 0.0;
  for (size_t i = n - tail; i < n; ++i) tail_sum += e[i];
  m.steady_state_e = tail_sum / static_cast<double>(tail);

  double tv = 0.0;
  for (size_t i = 1; i < n; ++i) tv += std::fabs(u[i] - u[i - 1]);
  m.tv_u_per_s = tv / duration_s;
  const auto [lo, hi] = std::minmax_element(u.begin(), u.end());
  m.p2p_u = *hi - *lo;
  const std::vector<double> hp = zero_phase_highpass(u, options.hf_cutoff_hz, sample_time_s);
  double hp2 = 0.0;
  for (double v : hp) hp2 += v * v;
  m.hf_rms_u = std::sqrt(hp2 / static_cast<double>(n));

  if (s2.size() == n) {
    const auto [slo, shi] = std::minmax_element(s2.begin() + static_cast<std::ptrdiff_t>(n / 2), s2.end());
    m.s2_band = *shi - *slo;
  }
  if (saturated.size() == n) {
    m.saturation_time_s =
        static_cast<double>(std::count_if(saturated.begin(), saturated.end(), [](uint8_t v) { return v != 0; })) *
        sample_time_s;
  }
  return m;
}

std::vector<std::string> metric_names() {
  return {"max_abs_e", "rms_e", "steady_state_e", "tv_u_per_s", "hf_rms_u", "p2p_u", "s2_band", "saturation_time_s"};
}

std::vector<double> metric_values(const Metrics& m) {
  return {m.max_abs_e, m.rms_e, m.steady_state_e, m.tv_u_per_s, m.hf_rms_u, m.p2p_u, m.s2_band, m.saturation_time_s};
}

Metrics metrics_from_values(std::span<const double> v) {
  Metrics m;
  const auto at = [&](size_t i) { return i < v.size() ? v[i] : 0.0; };
  m.max_abs_e = at(0);
  m.rms_e = at(1);
  m.steady_state_e = at(2);
  m.tv_u_per_s = at(3);
  m.hf_rms_u = at(4);
  m.p2p_u = at(5);
  m.s2_band = at(6);
  m.saturation_time_s = at(7);
  return m;
}

}  // namespace sea::design
