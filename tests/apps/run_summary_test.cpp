// sea-run's judgement of a run against sea-design's prediction (apps/sea-run/run_summary.hpp): against the band
// over noise seeds (controller.json version 2), widened by its whole width on each side plus the per-metric floor;
// against one figure +- the tolerance without a band (version 1).
#include "sea-run/run_summary.hpp"

#include <gtest/gtest.h>

#include <string>

namespace sea::run {
namespace {

Prediction banded(double lo, double median, double hi) {
  Prediction p;
  p.scenario = "paper";
  p.metrics.max_abs_e = median;
  p.band = PredictionBand{};
  p.band->seeds = 10;
  p.band->low.max_abs_e = lo;
  p.band->high.max_abs_e = hi;
  return p;
}

RunMetrics run_with(double max_abs_e) {
  RunMetrics r;
  r.metrics.max_abs_e = max_abs_e;
  r.samples = 6000;
  r.sample_time_s = 1e-3;
  return r;
}

const ComparisonRow& row(const Comparison& c, const std::string& name) {
  for (const auto& r : c.rows) {
    if (r.name == name) return r;
  }
  ADD_FAILURE() << "no row " << name;
  return c.rows.front();
}

TEST(RunSummary, EveryRunOfTheTenSimSeedsPassesTheRecommendedDesignsBand) {
  // The recommended design's band (sea-design, 10 seeds): max|e1| 0.0563..0.0844; `sea-run --port sim` seeds 1-10
  // gave 0.0563..0.0844, the emulated STM32F405 0.084..0.091.
  const Prediction p = banded(0.0562514, 0.0703142, 0.0843771);
  for (const double run : {0.0562514, 0.0632828, 0.0703142, 0.0843771, 0.091}) {
    const Comparison c = compare(run_with(run), p, 0.25);
    EXPECT_FALSE(row(c, "max_abs_e").disagrees) << run;
    EXPECT_EQ(c.band_seeds, 10);
  }
}

TEST(RunSummary, ARunOutsideTheWidenedBandDiffers) {
  const Prediction p = banded(0.056, 0.070, 0.084);
  // Allowed: 0.056 - (0.028 + 0.005) .. 0.084 + (0.028 + 0.005) = 0.023 .. 0.117.
  const Comparison c = compare(run_with(0.118), p, 0.25);
  const ComparisonRow& r = row(c, "max_abs_e");
  ASSERT_TRUE(r.allowed);
  EXPECT_NEAR((*r.allowed)[0], 0.023, 1e-12);
  EXPECT_NEAR((*r.allowed)[1], 0.117, 1e-12);
  EXPECT_TRUE(r.disagrees);
  EXPECT_TRUE(c.any_disagreement);
  EXPECT_TRUE(row(compare(run_with(0.022), p, 0.25), "max_abs_e").disagrees);
  EXPECT_FALSE(row(compare(run_with(0.116), p, 0.25), "max_abs_e").disagrees);
}

TEST(RunSummary, ABandOfZeroWidthStillAllowsThePerMetricFloor) {
  const Prediction p = banded(0.3, 0.3, 0.3);
  EXPECT_FALSE(row(compare(run_with(0.3049), p, 0.25), "max_abs_e").disagrees);
  EXPECT_TRUE(row(compare(run_with(0.3051), p, 0.25), "max_abs_e").disagrees);
}

TEST(RunSummary, WithoutABandTheToleranceJudgesAsBefore) {
  Prediction p;
  p.metrics.max_abs_e = 0.063;
  // |run - p| <= 0.25 max(|run|, |p|) + 0.005: passes up to 0.0907.
  EXPECT_FALSE(row(compare(run_with(0.084), p, 0.25), "max_abs_e").disagrees);
  EXPECT_TRUE(row(compare(run_with(0.091), p, 0.25), "max_abs_e").disagrees);
  EXPECT_EQ(compare(run_with(0.084), p, 0.25).band_seeds, 0);
}

TEST(RunSummary, TheSummaryShowsTheBandAndHowTheRunWasJudged) {
  const Prediction p = banded(0.056, 0.070, 0.084);
  const RunMetrics r = run_with(0.07);
  const auto lines = format_summary(r, compare(r, p, 0.25), p);
  std::string text;
  for (const auto& l : lines) text += l + "\n";
  EXPECT_NE(text.find("band (min..max)"), std::string::npos) << text;
  EXPECT_NE(text.find("0.056..0.084"), std::string::npos) << text;
  EXPECT_NE(text.find("band over 10 noise seeds"), std::string::npos) << text;
}

}  // namespace
}  // namespace sea::run
