#include "sea/sim/sim_clock.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace sea::sim {
namespace {

// target_sim_s(wall, sim, active, rx_sim, rx_wall): rx_* are the times of the host's last byte.

TEST(SimClock, RealTimeFollowsTheWallClock) {
  SimClock c({.mode = ClockMode::kRealTime, .speed = 1.0});
  c.anchor(100.0, 5.0);
  EXPECT_DOUBLE_EQ(c.target_sim_s(100.5, 5.0, true, 5.49, 100.49), 5.5);  // the host spoke 10 ms ago
  EXPECT_DOUBLE_EQ(c.target_sim_s(102.0, 5.5, false, 0.0, 0.0), 7.0);
}

TEST(SimClock, SpeedTenRunsTenTimesFasterWhileIdle) {
  SimClock c({.mode = ClockMode::kRealTime, .speed = 10.0});
  c.anchor(0.0, 0.0);
  EXPECT_DOUBLE_EQ(c.target_sim_s(1.0, 0.0, false, 0.0, 0.0), 10.0);
}

TEST(SimClock, ActiveSpedUpSimWaitsForTheHostAtTheLead) {
  SimClock c({.mode = ClockMode::kRealTime, .speed = 10.0, .lead_s = 0.05});
  c.anchor(0.0, 0.0);
  // The host spoke at sim 0.0 (wall 0.0); 30 ms of wall would be 0.3 s of sim, but it may only lead by 50 ms...
  EXPECT_DOUBLE_EQ(c.target_sim_s(0.03, 0.0, true, 0.0, 0.0), 0.05);
  EXPECT_TRUE(c.stalled());
  // ...and a host that stays silent sees the device clock at wall-clock pace from its last byte: the watchdog
  // fires watchdog_ms of wall time after it, as on the bench.
  EXPECT_NEAR(c.target_sim_s(0.2, 0.05, true, 0.0, 0.0), 0.2, 1e-12);
}

TEST(SimClock, ActiveSpedUpSimResumesWhenTheHostSpeaks) {
  SimClock c({.mode = ClockMode::kRealTime, .speed = 10.0, .lead_s = 0.05});
  c.anchor(0.0, 0.0);
  c.target_sim_s(0.03, 0.0, true, 0.0, 0.0);                        // stalled at 0.05
  const double t = c.target_sim_s(0.031, 0.05, true, 0.05, 0.031);  // host pinged at 0.05
  EXPECT_FALSE(c.stalled());
  EXPECT_NEAR(t, 0.05 + 0.01, 1e-9) << "10x from where it stood, no burst";
}

TEST(SimClock, FastIsUnlimitedWhileTheHostKeepsUp) {
  SimClock c({.mode = ClockMode::kFast, .lead_s = 0.05});
  c.anchor(0.0, 0.0);
  c.target_sim_s(0.0, 0.0, false, 0.0, 0.0);
  EXPECT_DOUBLE_EQ(c.target_sim_s(0.0, 3.0, true, 3.0, 0.0), 3.05);  // active: limited only by the lead
  EXPECT_DOUBLE_EQ(c.target_sim_s(0.001, 3.0, true, 3.04, 0.001), 3.09);
}

TEST(SimClock, FastWithASilentHostFaultsAWatchdogPeriodOfWallTimeAfterItsLastByte) {
  SimClock c({.mode = ClockMode::kFast, .lead_s = 0.05});
  c.anchor(0.0, 0.0);
  c.target_sim_s(0.0, 0.0, false, 0.0, 0.0);
  EXPECT_DOUBLE_EQ(c.target_sim_s(1.0, 2.0, true, 2.0, 1.0), 2.05);
  EXPECT_DOUBLE_EQ(c.target_sim_s(1.06, 2.05, true, 2.0, 1.0), 2.0 + 0.06) << "60 ms of silence: 60 ms";
  EXPECT_DOUBLE_EQ(c.target_sim_s(1.1, 2.06, true, 2.0, 1.0), 2.1) << "the watchdog's 100 ms";
}

TEST(SimClock, FastKeepsRealTimeWhileIdle) {
  SimClock c({.mode = ClockMode::kFast});
  c.anchor(10.0, 0.0);
  EXPECT_DOUBLE_EQ(c.target_sim_s(10.5, 0.0, false, 0.0, 0.0), 0.5);
}

TEST(SimClock, PlainRealTimeFollowsTheWallWhileTheHostPings) {
  SimClock c({.mode = ClockMode::kRealTime, .speed = 1.0, .lead_s = 0.05});
  c.anchor(0.0, 0.0);
  EXPECT_DOUBLE_EQ(c.target_sim_s(1.0, 0.99, true, 0.975, 0.975), 1.0);
  EXPECT_FALSE(c.stalled());
}

TEST(SimClock, RealTimeAfterAStallCatchesUpFrameByFrameNotInOneBurst) {
  // The process was stopped for 0.3 s at sim 1.0; the host's pings waited in the PTY meanwhile.
  SimClock c({.mode = ClockMode::kRealTime, .speed = 1.0, .lead_s = 0.05});
  c.anchor(0.0, 0.0);
  // Resumed at wall 1.3: the backlog is delivered at sim 1.0, so the sim may only run to 1.05...
  EXPECT_DOUBLE_EQ(c.target_sim_s(1.3, 1.0, true, 1.0, 1.3), 1.05);
  EXPECT_TRUE(c.stalled());
  // ...the next ping (wall 1.325, delivered at sim 1.05) lets it run 50 ms past that...
  EXPECT_NEAR(c.target_sim_s(1.325, 1.05, true, 1.05, 1.325), 1.10, 1e-12);
  // ...and once it has caught up it follows the wall clock again (the anchor was kept).
  EXPECT_DOUBLE_EQ(c.target_sim_s(1.6, 1.58, true, 1.58, 1.59), 1.6);
  EXPECT_FALSE(c.stalled());
}

TEST(SimClock, RealTimeWithASilentHostRunsInRealTimeSoTheWatchdogFires) {
  SimClock c({.mode = ClockMode::kRealTime, .speed = 1.0, .lead_s = 0.05});
  c.anchor(0.0, 0.0);
  EXPECT_DOUBLE_EQ(c.target_sim_s(0.2, 0.04, true, 0.0, 0.0), 0.2);  // 200 ms of silence: 200 ms
}

}  // namespace
}  // namespace sea::sim
