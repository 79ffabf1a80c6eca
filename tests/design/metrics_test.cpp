#include "sea/design/metrics.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

namespace sea::design {
namespace {

TEST(Metrics, HighFrequencyRmsSeesASineAboveTheCutoffAndNotBelow) {
  const double t = 1e-3;
  std::vector<double> fast(6000);
  std::vector<double> slow(6000);
  for (size_t k = 0; k < fast.size(); ++k) {
    fast[k] = 10.0 * std::sin(2.0 * std::numbers::pi * 100.0 * static_cast<double>(k) * t);
    slow[k] = 10.0 * std::sin(2.0 * std::numbers::pi * 2.0 * static_cast<double>(k) * t);
  }
  const std::vector<double> e(6000, 0.0);
  EXPECT_NEAR(compute_metrics(e, fast, {}, {}, t).hf_rms_u, 10.0 / std::sqrt(2.0), 0.15);
  EXPECT_LT(compute_metrics(e, slow, {}, {}, t).hf_rms_u, 0.1);
}

TEST(Metrics, ErrorTotalVariationPeakToPeakAndSaturation) {
  const double t = 0.01;
  std::vector<double> e{0.0, 1.0, -2.0, 0.5};
  std::vector<double> u{0.0, 1.0, 0.0, 1.0};
  std::vector<double> s2{5.0, 5.0, 1.0, 2.0};
  std::vector<uint8_t> sat{0, 1, 1, 0};
  const Metrics m = compute_metrics(e, u, s2, sat, t);
  EXPECT_DOUBLE_EQ(m.max_abs_e, 2.0);
  EXPECT_NEAR(m.rms_e, std::sqrt((1.0 + 4.0 + 0.25) / 4.0), 1e-12);
  EXPECT_DOUBLE_EQ(m.steady_state_e, 0.5);  // the last 10 % (at least one sample)
  EXPECT_NEAR(m.tv_u_per_s, 3.0 / 0.04, 1e-9);
  EXPECT_DOUBLE_EQ(m.p2p_u, 1.0);
  EXPECT_DOUBLE_EQ(m.s2_band, 1.0);  // last half: {1, 2}
  EXPECT_NEAR(m.saturation_time_s, 0.02, 1e-12);
}

TEST(Metrics, EmptyInputGivesZeros) {
  const Metrics m = compute_metrics({}, {}, {}, {}, 1e-3);
  EXPECT_EQ(m.max_abs_e, 0.0);
  EXPECT_EQ(metric_names().size(), metric_values(m).size());
}

}  // namespace
}  // namespace sea::design
