#include "sea/sim/sim_clock.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace sea::sim {
namespace {

TEST(SimClock, RealTimeFollowsTheWallClock) {
  SimClock c({.mode = ClockMode::kRealTime, .speed = 1.0});
  c.anchor(100.0, 5.0);
  EXPECT_DOUBLE_EQ(c.target_sim_s(100.5, 5.0, true, 5.0), 5.5);
  EXPECT_DOUBLE_EQ(c.target_sim_s(102.0, 5.5, false, 0.0), 7.0);
}

TEST(SimClock, SpeedTenRunsTenTimesFasterWhileIdle) {
  SimClock c({.mode = ClockMode::kRealTime, .speed = 10.0});
  c.anchor(0.0, 0.0);
  EXPECT_DOUBLE_EQ(c.target_sim_s(1.0, 0.0, false, 0.0), 10.0);
}

TEST(SimClock, ActiveSpedUpSimWaitsForTheHostAtTheLead) {
  SimClock c({.mode = ClockMode::kRealTime, .speed = 10.0, .lead_s = 0.05});
  c.anchor(0.0, 0.0);
  // The host spoke at sim 0.0; 0.1 s of wall would be 1 s of sim, but it may only lead by 50 ms...
  EXPECT_DOUBLE_EQ(c.target_sim_s(0.1, 0.0, true, 0.0), 0.05);
  EXPECT_TRUE(c.stalled());
  // ...then it continues at real-time pace, so a silent host meets the watchdog in real time.
  EXPECT_NEAR(c.target_sim_s(0.2, 0.05, true, 0.0), 0.15, 1e-12);
}

TEST(SimClock, ActiveSpedUpSimResumesWhenTheHostSpeaks) {
  SimClock c({.mode = ClockMode::kRealTime, .speed = 10.0, .lead_s = 0.05});
  c.anchor(0.0, 0.0);
  c.target_sim_s(0.1, 0.0, true, 0.0);                           // stalled at 0.05
  const double t = c.target_sim_s(0.101, 0.05, true, 0.05);      // host pinged at 0.05
  EXPECT_FALSE(c.stalled());
  EXPECT_NEAR(t, 0.05 + 0.01, 1e-9) << "10x from where it stood, no burst";
}

TEST(SimClock, FastIsUnlimitedWhileTheHostKeepsUp) {
  SimClock c({.mode = ClockMode::kFast, .lead_s = 0.05});
  c.anchor(0.0, 0.0);
  c.target_sim_s(0.0, 0.0, false, 0.0);
  EXPECT_DOUBLE_EQ(c.target_sim_s(0.0, 3.0, true, 3.0), 3.05);  // active: limited only by the lead
  EXPECT_DOUBLE_EQ(c.target_sim_s(0.001, 3.0, true, 3.04), 3.09);
}

TEST(SimClock, FastKeepsRealTimeWhileIdle) {
  SimClock c({.mode = ClockMode::kFast});
  c.anchor(10.0, 0.0);
  EXPECT_DOUBLE_EQ(c.target_sim_s(10.5, 0.0, false, 0.0), 0.5);
}

TEST(SimClock, PlainRealTimeHasNoLeadLimit) {
  SimClock c({.mode = ClockMode::kRealTime, .speed = 1.0, .lead_s = 0.05});
  c.anchor(0.0, 0.0);
  EXPECT_DOUBLE_EQ(c.target_sim_s(1.0, 0.99, true, 0.0), 1.0);
  EXPECT_FALSE(c.stalled());
}

}  // namespace
}  // namespace sea::sim
