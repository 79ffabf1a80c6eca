// The closed loop on the virtual SEA through the real link, in-process (what sea-run does, minus the CLI):
// disturbance rejection, chattering, the prediction's trajectory reproduced exactly, robustness to a plant
// 30 % off the model with the simulator's non-idealities on, the watchdog when the host goes silent, and the
// y limit.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>

#include "sea/design/prediction.hpp"
#include "sea/design/run_metrics.hpp"
#include "sea/link/controller_upload.hpp"
#include "sea/link/session.hpp"
#include "sea/link/sim_transport.hpp"
#include "sea/sim/virtual_sea.hpp"
#include "sea_run_support.hpp"
#include "support/paper.hpp"

namespace paper = sea::test::paper;

namespace sea::run_test {
namespace {

std::vector<double> column_y(const InProcessRun& r) {
  std::vector<double> y;
  for (const auto& f : r.frames) y.push_back(static_cast<double>(f.y));
  return y;
}

double max_abs(const std::vector<double>& v, size_t from = 0) {
  double m = 0.0;
  for (size_t i = from; i < v.size(); ++i) m = std::max(m, std::fabs(v[i]));
  return m;
}

double mean_abs_tail(const std::vector<double>& v, size_t tail) {
  double s = 0.0;
  for (size_t i = v.size() - tail; i < v.size(); ++i) s += std::fabs(v[i]);
  return s / static_cast<double>(tail);
}

design::Metrics u_metrics(const InProcessRun& r) {
  std::vector<double> e(r.frames.size(), 0.0), u;
  for (const auto& f : r.frames) u.push_back(static_cast<double>(f.u));
  return design::compute_metrics(e, u, {}, {}, 1e-3);
}

TEST(SeaRunLoop, IsmcDobKeepsTheOutputNearTheNominalResponseUnderTheStepDisturbance) {
  const auto d = paper_design();
  const auto plant = paper_plant_with_step();
  const InProcessRun robust = run_in_process(d.params, plant, 6.0);
  const InProcessRun plain = run_in_process(variant(d, "state feedback"), plant, 6.0);
  ASSERT_FALSE(robust.refused) << robust.message;
  ASSERT_FALSE(robust.fault.has_value());
  ASSERT_EQ(robust.frames.size(), 6000u);
  ASSERT_EQ(plain.frames.size(), 6000u);
  const auto y = column_y(robust);
  const auto y_sf = column_y(plain);
  // r = 0: the nominal response is y = 0. State feedback alone (from the observer, which does not know d)
  // settles several y units away.
  EXPECT_GT(mean_abs_tail(y_sf, 500), 2.0);
  EXPECT_LT(max_abs(y), 0.1 * max_abs(y_sf));
  EXPECT_LT(mean_abs_tail(y, 1000), 0.01 * mean_abs_tail(y_sf, 1000));
  // Before the disturbance starts nothing moves.
  EXPECT_LT(max_abs(std::vector<double>(y.begin(), y.begin() + 999)), 1e-6);
  // The DOB sees the disturbance.
  EXPECT_NEAR(static_cast<double>(robust.frames.back().d_e), 200.0, 2.0);
}

TEST(SeaRunLoop, IsmcWithDobChattersLessThanIsmcAlone) {
  const auto d = paper_design();
  const auto plant = paper_plant_with_step();
  const InProcessRun ismc = run_in_process(variant(d, "ISMC sign"), plant, 6.0);
  const InProcessRun both = run_in_process(variant(d, "ISMC+DOB sign"), plant, 6.0);
  ASSERT_EQ(ismc.frames.size(), 6000u);
  ASSERT_EQ(both.frames.size(), 6000u);
  const auto m_ismc = u_metrics(ismc);
  const auto m_both = u_metrics(both);
  RecordProperty("hf_rms_u_ismc", std::to_string(m_ismc.hf_rms_u));
  RecordProperty("hf_rms_u_ismc_dob", std::to_string(m_both.hf_rms_u));
  EXPECT_LT(m_both.hf_rms_u, 0.5 * m_ismc.hf_rms_u);
  EXPECT_LT(m_both.tv_u_per_s, 0.5 * m_ismc.tv_u_per_s);
}

TEST(SeaRunLoop, TheDevicesLoopGivesThePredictionsTrajectorySampleForSample) {
  const auto d = paper_design();
  const auto plant = paper_plant_with_step();
  design::Scenario sc = design::paper_scenario();
  sc.full_state = false;  // the device measures y alone, as the deployed controller does
  sc.disturbance = plant.disturbance;
  const design::Trace pred = design::simulate_loop(d.params, plant::PlantConfig::paper(), sc);
  const InProcessRun run = run_in_process(d.params, plant, sc.duration_s);
  ASSERT_EQ(run.frames.size(), pred.u.size());
  size_t mismatches = 0;
  for (size_t k = 0; k < pred.u.size(); ++k) {
    const auto& f = run.frames[k];
    // Same code, same numbers: the controller's float outputs are identical, y up to its float rounding.
    if (f.u != static_cast<float>(pred.u[k]) || f.d_e != static_cast<float>(pred.d_e[k]) ||
        f.s2 != static_cast<float>(pred.s2[k]) || f.y != static_cast<float>(pred.y[k])) {
      if (mismatches++ < 3) {
        ADD_FAILURE() << "sample " << k << ": device u " << f.u << " y " << f.y << ", prediction u " << pred.u[k]
                      << " y " << pred.y[k];
      }
    }
  }
  EXPECT_EQ(mismatches, 0u);
}

TEST(SeaRunLoop, StaysStableAndRejectsTheDisturbanceWithThePlant30PercentOffAndNonIdealitiesOn) {
  const auto d = paper_design();
  // The real SEA: gain 30 % high, damping 30 % low, stiffness 30 % high, against the identified model.
  plant::PlantConfig p =
      plant::PlantConfig::from_transfer_function(paper::kB0 * 1.3, paper::kA1 * 0.7, paper::kA0 * 1.3);
  p.disturbance = paper_plant_with_step().disturbance;
  p.noise_std = 0.002;
  p.adc_bits = 12;
  p.adc_range = 40.0;
  p.friction = sea::plant::FrictionLaw::coulomb(5.0);
  p.one_sample_delay = true;
  p.u_max = 900.0;
  const InProcessRun robust = run_in_process(d.params, p, 6.0, {}, 7);
  const InProcessRun plain = run_in_process(variant(d, "state feedback"), p, 6.0, {}, 7);
  ASSERT_FALSE(robust.refused) << robust.message;
  ASSERT_FALSE(robust.fault.has_value()) << "fault " << static_cast<int>(*robust.fault);
  ASSERT_EQ(robust.frames.size(), 6000u);
  ASSERT_EQ(plain.frames.size(), 6000u);
  const auto y = column_y(robust);
  const auto y_sf = column_y(plain);
  const double sf = mean_abs_tail(y_sf, 1000);
  const double rob = mean_abs_tail(y, 1000);
  RecordProperty("steady_abs_y_state_feedback", std::to_string(sf));
  RecordProperty("steady_abs_y_ismc_dob", std::to_string(rob));
  EXPECT_GT(sf, 3.0);
  EXPECT_LT(rob, 0.05 * sf);  // far better than state feedback alone
  // Stable: bounded, and the last second is no worse than the second before it.
  EXPECT_LT(max_abs(y), 0.5 * max_abs(y_sf));
  EXPECT_LT(max_abs(y, 5000), 2.0 * max_abs(std::vector<double>(y.begin() + 4000, y.begin() + 5000)) + 0.01);
}

// A transport that remembers when the host last wrote (on the simulated clock).
class WatchedSim final : public link::Transport {
 public:
  explicit WatchedSim(const plant::PlantConfig& p) : inner_(p, sim::default_device_config(p), 1) {}
  link::Result<std::size_t> write(std::span<const std::uint8_t> data) override {
    last_write_s_ = inner_.now_s();
    return inner_.write(data);
  }
  link::Result<std::size_t> read(std::span<std::uint8_t> b, double t) override { return inner_.read(b, t); }
  std::string describe() const override { return "sim"; }
  double now_s() const override { return inner_.now_s(); }
  double last_write_s() const { return last_write_s_; }
  sim::VirtualSea& sea() { return inner_.sea(); }

 private:
  link::SimTransport inner_;
  double last_write_s_ = 0.0;
};

TEST(SeaRunLoop, TheDeviceStopsWithinTheWatchdogPlusOneSampleWhenTheHostDies) {
  const auto d = paper_design();
  auto owned = std::make_unique<WatchedSim>(paper_plant_with_step());
  WatchedSim* sim = owned.get();
  link::Session session(std::move(owned));
  ASSERT_TRUE(session.handshake().has_value());
  auto set = link::upload_controller(session, d.params);
  ASSERT_TRUE(set.has_value()) << set.error().message;
  link::RunRequest req;  // r = 0 until STOP
  ASSERT_TRUE(link::start_run(session, *set, req).has_value());
  while (sim->now_s() - sim->last_write_s() < 2.0 && sim->sea().time_s() < 2.0) {
    ASSERT_TRUE(session.poll(0.05).has_value());
  }
  ASSERT_EQ(sim->sea().device().state(), device::State::kRunning);
  ASSERT_NE(sim->sea().plant().applied_input(), 0.0);  // the disturbance is being fought
  // The host dies: nobody writes any more. Step the device on its own clock.
  const double silent_from_s = sim->last_write_s();
  const double period_s = sim->sea().sample_period_s();
  while (sim->sea().device().state() == device::State::kRunning && sim->sea().time_s() < silent_from_s + 1.0) {
    sim->sea().step_sample();
  }
  // step_sample() ticks at time_s() and then advances the clock: the stopping tick was one period ago.
  const double stopped_s = sim->sea().time_s() - period_s;
  EXPECT_EQ(sim->sea().device().state(), device::State::kFault);
  EXPECT_EQ(sim->sea().device().fault(), device::Fault::kWatchdog);
  EXPECT_EQ(sim->sea().plant().applied_input(), 0.0);
  const double watchdog_s = sim->sea().device().watchdog_ms() * 1e-3;
  RecordProperty("stop_after_silence_s", std::to_string(stopped_s - silent_from_s));
  EXPECT_GT(stopped_s - silent_from_s, watchdog_s);
  EXPECT_LE(stopped_s - silent_from_s, watchdog_s + period_s + 1e-9);
}

TEST(SeaRunLoop, AnOutputBeyondItsLimitIsAFault) {
  auto d = paper_design();
  device::ControllerParams p = d.params;
  p.y_max = 0.5f;  // the set's own limit; the device uses the tighter of it and its own
  device::ReferenceParams step;
  step.kind = device::ReferenceKind::kStep;
  step.amplitude = 1.0f;
  const InProcessRun run = run_in_process(p, plant::PlantConfig::paper(), 3.0, step);
  ASSERT_FALSE(run.refused) << run.message;
  ASSERT_TRUE(run.fault.has_value());
  EXPECT_EQ(*run.fault, device::Fault::kYLimit);
  ASSERT_FALSE(run.frames.empty());
  EXPECT_TRUE((run.frames.back().flags & device::kFlagFault) != 0);
  EXPECT_EQ(run.frames.back().u, 0.0f);
  EXPECT_LT(run.frames.size(), 3000u);
}

}  // namespace
}  // namespace sea::run_test
