#include "sea/identify/preprocess.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>
#include <string>

namespace sea::identify {
namespace {

bool contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

// A 1 kHz log: 0.2 s at rest (u = u0, y = y0), then a linear chirp from 1 Hz rising 14 Hz/s; y is any
// signal.
Signals chirp_log(int n, double u0 = 0.0, double y0 = 0.0) {
  Signals s;
  s.source = "log.csv";
  const double dt = 0.001;
  for (int k = 0; k < n; ++k) {
    const double t = k * dt;
    const double ts = t - 0.2;
    const double u = ts < 0.0 ? 0.0 : std::sin(2.0 * std::numbers::pi * (1.0 * ts + 0.5 * 14.0 * ts * ts));
    s.t.push_back(t);
    s.u.push_back(u0 + u);
    s.y.push_back(y0 + 0.5 * u);
    s.lines.push_back(k + 3);  // comment line + header before the rows
  }
  return s;
}

TEST(Preprocess, ProducesAUniformDatasetWithInitialOffsetsRemoved) {
  auto r = preprocess(chirp_log(5000, 1.5, -2.0), {});
  ASSERT_TRUE(r) << r.error().message;
  EXPECT_NEAR(r->data.sample_time_s, 0.001, 1e-15);
  EXPECT_EQ(r->data.size(), 5000);
  EXPECT_DOUBLE_EQ(r->u_offset, 1.5);
  EXPECT_DOUBLE_EQ(r->y_offset, -2.0);
  EXPECT_NEAR(r->data.u(0), 0.0, 1e-15);
  EXPECT_NEAR(r->data.y(100), 0.0, 1e-15);
  EXPECT_GT(r->excitation.band_hi_hz, 30.0);
  EXPECT_LT(r->excitation.band_lo_hz, 20.0);
}

TEST(Preprocess, RemovesTheMeanOrNothingWhenAsked) {
  PreprocessOptions o;
  o.offset = OffsetRemoval::kMean;
  const Signals s = chirp_log(4000, 1.0, 3.0);
  auto mean = preprocess(s, o);
  ASSERT_TRUE(mean);
  EXPECT_NEAR(mean->data.u.mean(), 0.0, 1e-12);
  EXPECT_NEAR(mean->data.y.mean(), 0.0, 1e-12);
  o.offset = OffsetRemoval::kNone;
  auto none = preprocess(s, o);
  ASSERT_TRUE(none);
  EXPECT_DOUBLE_EQ(none->data.y(0), 3.0);
}

TEST(Preprocess, TrimsTheStart) {
  PreprocessOptions o;
  o.trim_s = 0.5;
  auto r = preprocess(chirp_log(3000), o);
  ASSERT_TRUE(r) << r.error().message;
  EXPECT_EQ(r->trimmed_samples, 500);
  EXPECT_EQ(r->data.size(), 2500);
  EXPECT_NEAR(r->data.t0_s, 0.5, 1e-12);
}

TEST(Preprocess, RejectsTimeGoingBackwardsNamingTheLine) {
  Signals s = chirp_log(1000);
  s.t[400] = s.t[398];
  auto r = preprocess(s, {});
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().code, ErrorCode::kBadData);
  EXPECT_TRUE(contains(r.error().message, "log.csv line 403: time goes backwards")) << r.error().message;
}

TEST(Preprocess, RejectsNonUniformTimeWithTheToleranceStated) {
  Signals s = chirp_log(1000);
  for (std::size_t k = 600; k < s.t.size(); ++k) s.t[k] += 0.0005;  // one 1.5 ms step
  auto r = preprocess(s, {});
  ASSERT_FALSE(r);
  EXPECT_TRUE(contains(r.error().message, "log.csv line 603: non-uniform time step")) << r.error().message;
  EXPECT_TRUE(contains(r.error().message, "tolerance 1 %")) << r.error().message;
  // Jitter well inside the tolerance is accepted.
  Signals j = chirp_log(3000);
  for (std::size_t k = 0; k < j.t.size(); ++k) j.t[k] += (k % 2 ? 1e-6 : 0.0);
  EXPECT_TRUE(preprocess(j, {}));
}

TEST(Preprocess, RejectsASequenceGap) {
  Signals s = chirp_log(1000);
  for (int k = 0; k < 1000; ++k) s.seq.push_back(k < 700 ? k : k + 3);
  auto r = preprocess(s, {});
  ASSERT_FALSE(r);
  EXPECT_TRUE(contains(r.error().message,
                       "log.csv line 703: sequence gap, seq jumps from 699 to 703 (3 "
                       "samples lost)"))
      << r.error().message;
  // A decimated log (seq steps of 2) is fine.
  Signals d = chirp_log(3000);
  for (int k = 0; k < 3000; ++k) d.seq.push_back(2 * k);
  EXPECT_TRUE(preprocess(d, {}));
}

TEST(Preprocess, RejectsTooFewSamplesStatingTheMinimum) {
  auto r = preprocess(chirp_log(50), {});
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().code, ErrorCode::kTooFewSamples);
  EXPECT_EQ(r.error().message, "log.csv line 52: the log ends after 50 samples; at least 100 are needed");
  PreprocessOptions o;
  o.trim_s = 0.95;
  auto trimmed = preprocess(chirp_log(1000), o);
  ASSERT_FALSE(trimmed);
  EXPECT_TRUE(contains(trimmed.error().message, "(after trimming 0.95 s)")) << trimmed.error().message;
}

TEST(Preprocess, RejectsAConstantInput) {
  Signals s = chirp_log(1000);
  for (auto& u : s.u) u = 2.0;
  auto r = preprocess(s, {});
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().code, ErrorCode::kNotExcited);
  EXPECT_TRUE(contains(r.error().message, "log.csv line 3: input u is constant (2)")) << r.error().message;
}

// Issue 25, item 5: a log whose y never moves identified at "fit 100 %" with exit 0.
TEST(Preprocess, RefusesAConstantOutputNamingIt) {
  Signals s = chirp_log(3000);
  for (double& y : s.y) y = 0.0;
  auto r = preprocess(s, {});
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().code, ErrorCode::kNotExcited);
  EXPECT_TRUE(contains(r.error().message, "log.csv line 3: output y is constant (0) over the whole record"))
      << r.error().message;
  for (double& y : s.y) y = 4.25;
  auto level = preprocess(s, {});
  ASSERT_FALSE(level);
  EXPECT_TRUE(contains(level.error().message, "output y is constant (4.25)")) << level.error().message;
}

// Issue 25, item 12: one finite but huge sample gave "the input does not excite the model structure".
TEST(Preprocess, NamesTheLineOfAHugeSample) {
  Signals s = chirp_log(3000);
  s.y[1234] = 1e308;
  auto r = preprocess(s, {});
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().code, ErrorCode::kBadData);
  EXPECT_TRUE(contains(r.error().message, "log.csv line 1237: y = 1e+308 is too large to be a sample"))
      << r.error().message;
  s.y[1234] = 0.0;
  s.u[40] = -1e200;
  auto u = preprocess(s, {});
  ASSERT_FALSE(u);
  EXPECT_TRUE(contains(u.error().message, "log.csv line 43: u = -1e+200 is too large")) << u.error().message;
}

TEST(Preprocess, NamesTheLineOfAnIsolatedCorruptSample) {
  Signals s = chirp_log(3000);
  s.y[2000] = 3e7;  // the others are within 0.5 of the median
  auto r = preprocess(s, {});
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().code, ErrorCode::kBadData);
  EXPECT_TRUE(contains(r.error().message, "log.csv line 2003: y = 30000000 is more than 1e+06 times farther"))
      << r.error().message;
  // A large but not isolated excursion (a step of 1e5 held for many samples) is data.
  Signals step = chirp_log(3000);
  for (std::size_t k = 2000; k < 2100; ++k) step.y[k] = 1e5;
  EXPECT_TRUE(preprocess(step, {})) << "a held step is not a corrupt sample";
}

TEST(Preprocess, RejectsASingleSineButAcceptsNoise) {
  Signals s = chirp_log(8000);
  for (std::size_t k = 0; k < s.u.size(); ++k) s.u[k] = std::sin(2.0 * std::numbers::pi * 3.0 * s.t[k]);
  auto r = preprocess(s, {});
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().code, ErrorCode::kNotExcited);
  EXPECT_TRUE(contains(r.error().message, "near 3")) << r.error().message;
  std::mt19937 rng(42);
  std::normal_distribution<double> g(0.0, 1.0);
  for (auto& u : s.u) u = g(rng);
  EXPECT_TRUE(preprocess(s, {}));
}

// Printed by the hand-written radix-2 FFT before the switch to Eigen's FFT: the excitation check of a record
// whose length (3001) is not a power of two (zero padded to 4096) must not move by more than rounding.
TEST(Excitation, ReproducesTheRadix2ResultsToRounding) {
  const int n = 3001;
  std::mt19937 rng(9);  // its raw output is fixed by the standard
  Eigen::VectorXd u(n);
  for (int k = 0; k < n; ++k) {
    const double t = k * 1e-3;
    const double noise = static_cast<double>(rng()) / 4294967296.0 - 0.5;
    u(k) = std::sin(2.0 * std::numbers::pi * (1.0 * t + 0.5 * 13.0 * t * t)) + 0.01 * noise;
  }
  const Excitation e = excitation(u, 1e-3);
  EXPECT_NEAR(e.peak_fraction, 0.14934049818526568, 1e-12 * 0.14934049818526568);
  EXPECT_DOUBLE_EQ(e.peak_hz, 20.5078125);  // bin 84 of 4096 at 1 kHz
  EXPECT_DOUBLE_EQ(e.band_lo_hz, 11.474609375);
  EXPECT_DOUBLE_EQ(e.band_hi_hz, 29.541015625);
}

TEST(Preprocess, RejectsNonFiniteValuesAndUnequalLengths) {
  Signals s = chirp_log(500);
  s.y[10] = std::nan("");
  auto r = preprocess(s, {});
  ASSERT_FALSE(r);
  EXPECT_TRUE(contains(r.error().message, "log.csv line 13: y is not a finite number"));
  Signals l = chirp_log(500);
  l.u.pop_back();
  EXPECT_FALSE(preprocess(l, {}));
}

TEST(Preprocess, NamesTheSampleWhenThereAreNoLines) {
  Signals s = chirp_log(500);
  s.lines.clear();
  s.source.clear();
  s.t[200] = s.t[199];
  auto r = preprocess(s, {});
  ASSERT_FALSE(r);
  EXPECT_TRUE(contains(r.error().message, "data sample 200: time repeats")) << r.error().message;
}

}  // namespace
}  // namespace sea::identify
