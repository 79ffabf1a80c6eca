// The linearity check (identify/linearity.hpp): a log of several sweeps split by its sweep column, each sweep
// fitted and compared with the largest, and the verdict a user acts on.
#include "sea/identify/linearity.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "chirp_data.hpp"

namespace sea::identify {
namespace {

using testing::ChirpLog;
using testing::make_chirp_log;
using testing::paper_plant;

Signals sweep_at(double amplitude, unsigned seed) {
  ChirpLog c;
  c.f0_hz = 0.2;
  c.f1_hz = 20.0;
  c.duration_s = 8.0;
  c.amplitude = amplitude;
  c.noise_fraction = 0.02;
  c.seed = seed;
  return make_chirp_log(paper_plant(), c);
}

// The same sweep through a dead zone of `force` at the plant input: what Coulomb friction does to a spring-mass
// drive (a fixed force taken off every command), so a small sweep moves less than in proportion.
Signals dead_zone_sweep(double amplitude, double force, unsigned seed) {
  Signals s = sweep_at(amplitude, seed);
  Eigen::VectorXd u_eff(static_cast<Eigen::Index>(s.u.size()));
  for (std::size_t k = 0; k < s.u.size(); ++k) {
    const double u = s.u[k];
    u_eff(static_cast<Eigen::Index>(k)) = std::copysign(std::max(std::abs(u) - force, 0.0), u);
  }
  const Eigen::VectorXd y = lti::simulate_zoh(paper_plant(), u_eff, 1e-3);
  std::mt19937 rng(seed);
  std::normal_distribution<double> noise(0.0, 1e-4);
  for (std::size_t k = 0; k < s.y.size(); ++k) s.y[k] = y(static_cast<Eigen::Index>(k)) + noise(rng);
  return s;
}

Signals joined(const std::vector<Signals>& parts, std::vector<double>* sweep) {
  Signals all;
  all.source = "log.csv";
  int line = 40;
  for (std::size_t i = 0; i < parts.size(); ++i) {
    for (std::size_t k = 0; k < parts[i].u.size(); ++k) {
      all.t.push_back(parts[i].t[k]);
      all.u.push_back(parts[i].u[k]);
      all.y.push_back(parts[i].y[k]);
      all.seq.push_back(parts[i].seq[k]);
      all.lines.push_back(line++);
      sweep->push_back(static_cast<double>(i));
    }
  }
  return all;
}

TEST(SplitSweeps, GivesEachSweepAsARecordOfItsOwnInIndexOrder) {
  std::vector<double> sweep;
  const Signals all = joined({sweep_at(50, 1), sweep_at(200, 2)}, &sweep);
  auto parts = split_sweeps(all, sweep);
  ASSERT_TRUE(parts) << parts.error().message;
  ASSERT_EQ(parts->size(), 2u);
  EXPECT_EQ((*parts)[0].u.size(), all.u.size() / 2);
  EXPECT_EQ((*parts)[1].t.front(), 0.0);  // time restarts in each sweep
  EXPECT_EQ((*parts)[1].source, "log.csv (sweep 1)");
  EXPECT_EQ((*parts)[1].lines.front(), 40 + static_cast<int>(all.u.size() / 2));
  EXPECT_NEAR(sweep_amplitude((*parts)[1]), 200.0, 0.5);
  EXPECT_EQ(largest_sweep(*parts), 1);
}

TEST(SplitSweeps, KeepsTheReferenceColumnOfAClosedLoopLog) {
  std::vector<double> sweep;
  Signals all = joined({sweep_at(50, 1), sweep_at(200, 2)}, &sweep);
  all.r = all.u;  // a run log's reference beside u
  auto parts = split_sweeps(all, sweep);
  ASSERT_TRUE(parts) << parts.error().message;
  ASSERT_EQ(parts->size(), 2u);
  for (const Signals& s : *parts) EXPECT_EQ(s.r, s.u);
}

TEST(SplitSweeps, RefusesASweepThatBeginsAgainAfterAnother) {
  std::vector<double> sweep;
  const Signals all = joined({sweep_at(50, 1), sweep_at(200, 2)}, &sweep);
  sweep.back() = 0.0;
  auto parts = split_sweeps(all, sweep);
  ASSERT_FALSE(parts);
  EXPECT_EQ(parts.error().code, ErrorCode::kBadData);
  EXPECT_NE(parts.error().message.find("log.csv:" + std::to_string(all.lines.back()) + ": sweep 0 begins again"),
            std::string::npos)
      << parts.error().message;
}

TEST(SplitSweeps, RefusesASweepIndexThatIsNotAWholeNumber) {
  std::vector<double> sweep;
  const Signals all = joined({sweep_at(50, 1), sweep_at(200, 2)}, &sweep);
  sweep[3] = 0.5;
  auto parts = split_sweeps(all, sweep);
  ASSERT_FALSE(parts);
  EXPECT_NE(parts.error().message.find("log.csv:43: the sweep column holds 0.5"), std::string::npos)
      << parts.error().message;
}

TEST(Linearity, ALinearPlantIsLinearWithinNoise) {
  auto r = check_linearity({sweep_at(50, 3), sweep_at(200, 4)}, IdentifyOptions{});
  ASSERT_TRUE(r) << r.error().message;
  EXPECT_TRUE(r->linear) << r->report();
  EXPECT_EQ(r->reference, 1);
  EXPECT_LT(std::abs(r->gain_change), 0.01) << r->report();
  EXPECT_EQ(r->verdict.rfind("linear within", 0), 0u) << r->verdict;
  ASSERT_EQ(r->names, (std::vector<std::string>{"b0", "a1", "a0"}));
  EXPECT_NE(r->report().find("ref"), std::string::npos);
}

TEST(Linearity, AFrictionLikeDeadZoneIsAGainChangeThatNamesFriction) {
  int calls = 0;
  LinearityOptions lo;
  lo.friction_check = [&calls](const std::vector<SweepFit>& fits) -> std::optional<std::string> {
    ++calls;
    EXPECT_EQ(fits.size(), 2u);
    return "a friction model of 15 accounts for it";
  };
  auto r = check_linearity({dead_zone_sweep(50, 15, 5), dead_zone_sweep(200, 15, 6)}, IdentifyOptions{}, lo);
  ASSERT_TRUE(r) << r.error().message;
  EXPECT_FALSE(r->linear) << r->report();
  EXPECT_LT(r->gain_change, -0.1) << r->report();  // the small sweep moves less than in proportion
  EXPECT_EQ(r->gain_change_sweep, 0);
  EXPECT_NE(r->verdict.find("the gain changes with amplitude by"), std::string::npos) << r->verdict;
  EXPECT_NE(r->verdict.find("try --friction auto"), std::string::npos) << r->verdict;
  EXPECT_EQ(calls, 1);
  EXPECT_NE(r->report().find("a friction model of 15 accounts for it"), std::string::npos) << r->report();
}

TEST(Linearity, NeedsTwoSweeps) {
  auto r = check_linearity({sweep_at(50, 3)}, IdentifyOptions{});
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().code, ErrorCode::kInvalidOptions);
}

}  // namespace
}  // namespace sea::identify
