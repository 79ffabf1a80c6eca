#include "sea/link/reference_spec.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace sea::link {
namespace {

TEST(ReferenceSpec, ParsesAStepWithItsStartTime) {
  auto s = parse_reference_spec("step:1@0.5");
  ASSERT_TRUE(s.has_value()) << s.error().message;
  EXPECT_EQ(s->params.kind, device::ReferenceKind::kStep);
  EXPECT_FLOAT_EQ(s->params.amplitude, 1.0f);
  EXPECT_FLOAT_EQ(s->params.start_s, 0.5f);
  EXPECT_EQ(s->text, "step:1@0.5");
}

TEST(ReferenceSpec, ParsesSineAndSquareAmplitudeAndFrequency) {
  auto s = parse_reference_spec("sine:0.5,2");
  ASSERT_TRUE(s.has_value());
  EXPECT_EQ(s->params.kind, device::ReferenceKind::kSine);
  EXPECT_FLOAT_EQ(s->params.amplitude, 0.5f);
  EXPECT_FLOAT_EQ(s->params.frequency_hz, 2.0f);
  EXPECT_FLOAT_EQ(s->params.start_s, 0.0f);
  auto q = parse_reference_spec("square:-1.5,0.25@1");
  ASSERT_TRUE(q.has_value());
  EXPECT_EQ(q->params.kind, device::ReferenceKind::kSquare);
  EXPECT_FLOAT_EQ(q->params.amplitude, -1.5f);
  EXPECT_FLOAT_EQ(q->params.start_s, 1.0f);
}

TEST(ReferenceSpec, ParsesAChirpsAmplitudeFrequenciesSweepAndStart) {
  auto c = parse_reference_spec("chirp:0.5,0.5,5,4@1.5");
  ASSERT_TRUE(c.has_value()) << c.error().message;
  EXPECT_EQ(c->params.kind, device::ReferenceKind::kChirp);
  EXPECT_FLOAT_EQ(c->params.amplitude, 0.5f);
  EXPECT_FLOAT_EQ(c->params.frequency_hz, 0.5f);
  EXPECT_FLOAT_EQ(c->params.frequency_end_hz, 5.0f);
  EXPECT_FLOAT_EQ(c->params.sweep_s, 4.0f);
  EXPECT_FLOAT_EQ(c->params.start_s, 1.5f);
  EXPECT_EQ(describe(c->params, {}), "chirp 0.5 from 0.5 to 5 Hz in 4 s, repeated from 1.5 s");
  auto down = parse_reference_spec("chirp:1,20,0.1,60");  // a falling sweep is a sweep too
  ASSERT_TRUE(down.has_value());
  EXPECT_FLOAT_EQ(down->params.frequency_end_hz, 0.1f);
  EXPECT_FLOAT_EQ(down->params.start_s, 0.0f);
}

TEST(ReferenceSpec, NamesTheBadPartOfAChirpInOneLine) {
  const struct {
    const char* spec;
    const char* says;
  } cases[] = {
      {"chirp:0.5,0.5,5", "chirp takes 4 values (A,f0,f1,T), got 3"},
      {"chirp:0.5,0.5,5,4,1", "chirp takes 4 values (A,f0,f1,T), got 5"},
      {"chirp:x,0.5,5,4", "A is not a number"},
      {"chirp:0.5,,5,4", "f0 is not a number"},
      {"chirp:0.5,0.5,five,4", "f1 is not a number"},
      {"chirp:0.5,0.5,5,inf", "T is not finite"},
      {"chirp:0.5,0,5,4", "the start frequency f0 must be > 0 Hz"},
      {"chirp:0.5,0.5,-5,4", "the end frequency f1 must be > 0 Hz"},
      {"chirp:0.5,0.5,5,0", "the sweep time T must be > 0 s"},
      {"chirp:0.5,0.5,5,4@-1", "the start time must be finite and >= 0"},
      {"chirp:0.5,0.5,5,4@", "the start time after '@' is not a number"},
  };
  for (const auto& c : cases) {
    auto s = parse_reference_spec(c.spec);
    ASSERT_FALSE(s.has_value()) << c.spec;
    EXPECT_EQ(s.error().code, ErrorCode::kInvalid);
    EXPECT_EQ(s.error().message.find('\n'), std::string::npos) << s.error().message;
    EXPECT_NE(s.error().message.find(std::string("--reference '") + c.spec + "': " + c.says), std::string::npos)
        << s.error().message;
    EXPECT_NE(s.error().message.find("chirp:A,f0,f1,T[@t0]"), std::string::npos) << s.error().message;
  }
}

TEST(ReferenceSpec, ParsesZeroAndAFilePath) {
  auto z = parse_reference_spec("zero");
  ASSERT_TRUE(z.has_value());
  EXPECT_EQ(z->params.kind, device::ReferenceKind::kZero);
  auto f = parse_reference_spec("file:data/ref,1.csv");
  ASSERT_TRUE(f.has_value());
  EXPECT_EQ(f->params.kind, device::ReferenceKind::kTable);
  EXPECT_EQ(f->file, "data/ref,1.csv");
}

TEST(ReferenceSpec, RefusesMalformedSpecsWithAReason) {
  for (const char* bad : {"ramp:1", "step", "step:", "step:x", "step:1,2", "sine:1", "sine:1,0", "square:1,-2",
                          "step:1@-1", "step:nan", "file:", "sine:1,2@"}) {
    auto s = parse_reference_spec(bad);
    ASSERT_FALSE(s.has_value()) << bad;
    EXPECT_EQ(s.error().code, ErrorCode::kInvalid);
    EXPECT_NE(s.error().message.find(bad), std::string::npos) << s.error().message;
  }
}

TEST(ReferenceTableFit, KeepsAShortFileAsIs) {
  const std::vector<double> t = {0.0, 1.0, 2.0};
  const std::vector<double> r = {0.0, 1.0, 0.5};
  auto fit = fit_reference_table(t, r);
  ASSERT_TRUE(fit.has_value());
  EXPECT_FALSE(fit->resampled);
  ASSERT_EQ(fit->table.count, 3);
  EXPECT_FLOAT_EQ(fit->table.points[2].r, 0.5f);
  EXPECT_EQ(fit->max_error, 0.0);
}

TEST(ReferenceTableFit, ReducesALongFileToTheTableKeepingItsCorners) {
  // 1000 samples of a trapezoid: 0, ramp up over [1, 2], hold 1, step down to 0 at 3.
  std::vector<double> t, r;
  for (int i = 0; i < 1000; ++i) {
    const double ti = i * 0.004;
    t.push_back(ti);
    r.push_back(ti < 1.0 ? 0.0 : ti < 2.0 ? ti - 1.0 : ti < 3.0 ? 1.0 : 0.0);
  }
  auto fit = fit_reference_table(t, r);
  ASSERT_TRUE(fit.has_value());
  EXPECT_TRUE(fit->resampled);
  EXPECT_EQ(fit->source_points, 1000u);
  EXPECT_LE(fit->table.count, device::kMaxReferencePoints);
  EXPECT_GE(fit->table.count, 6);
  EXPECT_LT(fit->max_error, 1e-6);  // a trapezoid is exactly piecewise linear
  for (uint8_t i = 1; i < fit->table.count; ++i) {
    EXPECT_GT(fit->table.points[i].t_s, fit->table.points[i - 1].t_s);
  }
}

TEST(ReferenceTableFit, ReportsTheWorstDeviationOfACurveItCannotHoldExactly) {
  std::vector<double> t, r;
  for (int i = 0; i < 2000; ++i) {
    t.push_back(i * 0.001);
    r.push_back(std::sin(2.0 * 3.141592653589793 * 1.0 * i * 0.001));
  }
  auto fit = fit_reference_table(t, r);
  ASSERT_TRUE(fit.has_value());
  EXPECT_EQ(fit->table.count, device::kMaxReferencePoints);
  EXPECT_GT(fit->max_error, 0.0);
  EXPECT_LT(fit->max_error, 0.02);  // 64 points over two periods of a unit sine
}

TEST(ReferenceTableFit, RefusesTimesThatDoNotIncrease) {
  const std::vector<double> t = {0.0, 1.0, 1.0};
  const std::vector<double> r = {0.0, 0.0, 1.0};
  auto fit = fit_reference_table(t, r);
  ASSERT_FALSE(fit.has_value());
  EXPECT_NE(fit.error().message.find("sample 3"), std::string::npos) << fit.error().message;
  EXPECT_FALSE(fit_reference_table(std::vector<double>{}, std::vector<double>{}).has_value());
  EXPECT_FALSE(fit_reference_table(std::vector<double>{-1.0}, std::vector<double>{0.0}).has_value());
}

}  // namespace
}  // namespace sea::link
