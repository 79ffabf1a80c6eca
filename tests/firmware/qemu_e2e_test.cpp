// The STM32F405 firmware (plant-in-the-loop image, built from configs/sim.json) on an emulated board
// (scripts/sea-qemu.sh: QEMU netduinoplus2, USART1 on a PTY), driven by the host tools and the host link
// exactly as a user drives a real actuator: a chirp with sea-chirp, an upload with readback, a run whose
// host dies (the firmware's watchdog stops it within 100 ms + 1 sample of the host's last frame), a y-limit
// fault, a chirp reference the firmware makes (and one it refuses above Nyquist). Run by
// scripts/test-firmware.sh (not by ctest: it needs the cross-built image and QEMU), with SEA_FW_ELF naming
// the image.
//
// Emulation runs in real time (SysTick at its programmed rate), so every timing here is the device's own
// clock from telemetry, never the host's wall clock; wall-clock waits only bound how long a test may take
// and are generous for a loaded machine.
#include <gtest/gtest.h>
#include <signal.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <string>
#include <thread>

#include "../apps/sea_run_support.hpp"
#include "sea/device/chirp.hpp"
#include "sea/device/protocol.hpp"
#include "sea/link/controller_upload.hpp"
#include "sea/link/open_port.hpp"
#include "sea/link/session.hpp"

namespace sea::run_test {
namespace {

void sleep_s(double s) { std::this_thread::sleep_for(std::chrono::duration<double>(s)); }

std::string firmware_image() {
  const char* elf = std::getenv("SEA_FW_ELF");
  return elf ? elf : std::string(SEA_SOURCE_DIR) + "/build/firmware/sea-fw-plant.elf";
}

// One emulated board for one test: sea-qemu.sh started on the image, stopped (SIGTERM) at the end.
class Board {
 public:
  explicit Board(const std::string& dir)
      : child_({"/bin/bash", std::string(SEA_SOURCE_DIR) + "/scripts/sea-qemu.sh", "--image", firmware_image()}, "",
               dir + "/qemu.stderr") {
    pty_ = child_.first_line(20.0);
  }
  ~Board() {
    if (child_.running()) {
      child_.signal(SIGTERM);
      if (child_.wait(5.0) < 0) child_.kill();
    }
  }
  Board(const Board&) = delete;
  Board& operator=(const Board&) = delete;
  const std::string& pty() const { return pty_; }
  // sea-qemu.sh's exit code after SIGTERM (0 = QEMU stopped cleanly).
  int stop() {
    child_.signal(SIGTERM);
    return child_.wait(5.0);
  }
  // SIGKILL to sea-qemu.sh itself: it gets no chance to stop QEMU.
  void kill_launcher() { child_.kill(); }

 private:
  Child child_;
  std::string pty_;
};

// A process that runs (not gone, not a zombie waiting for its reaper).
bool running(pid_t pid) {
  std::ifstream stat("/proc/" + std::to_string(pid) + "/stat");
  std::string line;
  if (!std::getline(stat, line)) return false;
  const size_t paren = line.rfind(')');
  return paren != std::string::npos && paren + 2 < line.size() && line[paren + 2] != 'Z';
}

std::unique_ptr<link::Session> connect(const std::string& pty, double heartbeat_period_s = 0.0) {
  auto t = link::open_port(pty);
  if (!t) {
    ADD_FAILURE() << t.error().message;
    return nullptr;
  }
  link::SessionOptions o;
  o.heartbeat_period_s = heartbeat_period_s;
  auto s = std::make_unique<link::Session>(std::move(*t), o);
  auto info = s->handshake();
  if (!info) {
    ADD_FAILURE() << info.error().message;
    return nullptr;
  }
  return s;
}

TEST(Firmware, BootsInQemuAndIdentifiesItselfWithTheLimitsOfSimJson) {
  const std::string dir = scratch_dir("fw_info");
  Board board(dir);
  ASSERT_EQ(board.pty().rfind("/dev/pts/", 0), 0u) << board.pty();
  auto s = connect(board.pty());
  ASSERT_TRUE(s);
  const device::InfoMsg& info = s->info();
  EXPECT_EQ(std::string(info.name.data(), strnlen(info.name.data(), info.name.size())), "stm32f405-plant");
  EXPECT_EQ(info.protocol_version, device::kProtocolVersion);
  // configs/sim.json's "device" block.
  EXPECT_FLOAT_EQ(info.u_max, 800.0f);
  EXPECT_FLOAT_EQ(info.y_max, 9.0f);
  EXPECT_EQ(info.watchdog_ms, 100);
  EXPECT_EQ(info.sample_rate_hz, 1000u);
  EXPECT_EQ(info.state, device::State::kIdle);
  s.reset();
  EXPECT_EQ(board.stop(), 0);  // SIGTERM stops QEMU cleanly
}

TEST(Firmware, QemuDoesNotOutliveAKilledSeaQemu) {
  const std::string dir = scratch_dir("fw_launcher_killed");
  Board board(dir);
  ASSERT_FALSE(board.pty().empty());
  // sea-qemu.sh names QEMU's pid on stderr once the PTY is printed.
  std::string err;
  pid_t qemu = 0;
  for (int i = 0; i < 100 && qemu == 0; ++i, sleep_s(0.05)) {
    std::ifstream f(dir + "/qemu.stderr");
    err.clear();
    for (std::string line; std::getline(f, line);) err += line + "\n";
    if (const size_t at = err.find("QEMU pid "); at != std::string::npos) qemu = std::atoi(err.c_str() + at + 9);
  }
  ASSERT_GT(qemu, 0) << err;
  ASSERT_TRUE(running(qemu));
  board.kill_launcher();  // SIGKILL: no trap runs
  for (int i = 0; i < 100 && running(qemu); ++i) sleep_s(0.05);
  const bool orphan = running(qemu);
  if (orphan) ::kill(qemu, SIGKILL);
  EXPECT_FALSE(orphan) << "QEMU " << qemu << " kept running without sea-qemu.sh";
}

TEST(Firmware, SeaChirpRecordsEverySampleOfAChirpWithTheDeviceClockExact) {
  const std::string dir = scratch_dir("fw_chirp");
  Board board(dir);
  ASSERT_FALSE(board.pty().empty());
  const std::string log = dir + "/chirp.csv";
  const Exec e = run_command(tool("sea-chirp") + " --port " + board.pty() + " --config " + SEA_SOURCE_DIR +
                                 "/configs/chirp.json --duration-s 3 --settle-s 0.5 -o " + log + " --force",
                             dir);
  ASSERT_EQ(e.exit_code, 0) << e.err;
  EXPECT_NE(e.err.find("logged 3500 samples"), std::string::npos) << e.err;
  EXPECT_NE(e.err.find("(0 missing)"), std::string::npos) << e.err;
  EXPECT_NE(e.err.find("device clock vs sample index: 0 us at most"), std::string::npos) << e.err;
  // The plant answered: at 0.1..20 Hz with A = 200 the static gain b0/a0 moves y by ~2.8 at the
  // slow end; even a 3 s sweep (fast) gives many ADC steps (0.0049).
  const size_t at = e.err.find("y in [");
  ASSERT_NE(at, std::string::npos) << e.err;
  double lo = 0, hi = 0;
  ASSERT_EQ(std::sscanf(e.err.c_str() + at, "y in [%lf, %lf]", &lo, &hi), 2) << e.err;
  EXPECT_GT(hi - lo, 0.2);
  EXPECT_LT(hi - lo, 10.0);
}

TEST(Firmware, AcceptsAControllerUploadAndReadsItBackByteForByte) {
  const std::string dir = scratch_dir("fw_upload");
  Board board(dir);
  auto s = connect(board.pty());
  ASSERT_TRUE(s);
  const auto d = paper_design();
  const auto t0 = std::chrono::steady_clock::now();
  auto set = link::upload_controller(*s, d.params);
  const double upload_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  ASSERT_TRUE(set.has_value()) << set.error().message;
  EXPECT_EQ(set->blob(), link::encode_params(d.params));
  EXPECT_EQ(set->attempts(), 1);
  // Written, committed and read back (2 x ~ 330 bytes of frames) at the emulated USART's ~6-10 kB/s.
  std::printf("upload with readback of %zu bytes in %zu chunks: %.3f s\n", set->blob().size(), set->chunks(), upload_s);
  EXPECT_LT(upload_s, 5.0);
  // A fresh session sees the committed set (INFO after HELLO does not clear it).
  s.reset();
  auto again = connect(board.pty());
  ASSERT_TRUE(again);
  auto read = again->command(device::ParamReadCmd{0, 16});
  ASSERT_TRUE(read.has_value()) << read.error().message;
  ASSERT_TRUE(again->last_param_data().has_value());
  const auto& pd = *again->last_param_data();
  ASSERT_EQ(pd.n, 16);
  for (int i = 0; i < 16; ++i) EXPECT_EQ(pd.bytes[i], set->blob()[i]) << i;
}

TEST(Firmware, RefusesAChirpSlowerThanTheIwdgAllowsAnIdleLoopToSleep) {
  const std::string dir = scratch_dir("fw_slow_chirp");
  Board board(dir);
  auto s = connect(board.pty());
  ASSERT_TRUE(s);
  // Valid for the device core at 20 Hz (below Nyquist, long enough), but a 50 ms tick would let an idle
  // main loop sleep close to the IWDG's shortest timeout (68 ms): refused, the device stays idle.
  device::ChirpStartCmd slow;
  slow.chirp.sample_rate_hz = 20;
  slow.chirp.f0_hz = 0.1f;
  slow.chirp.f1_hz = 5.0f;
  slow.chirp.duration_s = 2.0f;
  slow.chirp.amplitude = 1.0f;
  slow.chirp.fade_s = 0.0f;
  slow.chirp.settle_s = 0.0f;
  ASSERT_EQ(device::validate(slow.chirp), device::ChirpError::kOk);
  const auto r = s->command(slow);
  ASSERT_FALSE(r.has_value()) << "a 20 Hz chirp was accepted";
  EXPECT_NE(r.error().message.find("sample rate"), std::string::npos) << r.error().message;
  s.reset();
  auto again = connect(board.pty());
  ASSERT_TRUE(again);
  EXPECT_EQ(again->info().state, device::State::kIdle);
}

TEST(Firmware, StopsARunOnItsWatchdogWithin100msAndOneSampleOfTheHostsLastFrame) {
  const std::string dir = scratch_dir("fw_watchdog_exact");
  Board board(dir);
  // No heartbeat: the host's last frame is RUN_START, which the device handles between two ticks, at
  // most one sample before sample 0 (t_us = 0). The device clock of the FAULT frame then says exactly how
  // long after the last frame the actuator was stopped.
  auto s = connect(board.pty(), 1e6);
  ASSERT_TRUE(s);
  auto set = link::upload_controller(*s, paper_design().params);
  ASSERT_TRUE(set.has_value()) << set.error().message;
  std::optional<device::FaultMsg> fault;
  uint32_t last_seq = 0;
  uint32_t last_t_us = 0;
  float last_u = -1;
  s->on_fault([&](const device::FaultMsg& m) { fault = m; });
  s->on_run([&](const device::TelemetryRunMsg& m) {
    last_seq = m.seq;
    last_t_us = m.t_us;
    last_u = m.u;
  });
  ASSERT_TRUE(link::start_run(*s, *set, link::RunRequest{}).has_value());
  std::string last_error;
  // poll() returns as soon as it dispatched something: bound the wait by wall time, not by calls.
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(10);
  while (!fault && std::chrono::steady_clock::now() < deadline) {
    auto r = s->poll(0.05);
    if (!r) last_error = r.error().message;
  }
  ASSERT_TRUE(fault.has_value()) << "last poll error: " << last_error << "; last telemetry seq " << last_seq;
  EXPECT_EQ(fault->code, device::Fault::kWatchdog);
  // t_us from sample 0: >= 100 ms after it, and the last frame arrived at most one sample (1 ms) before.
  EXPECT_GE(fault->t_us, 100000u);
  EXPECT_LE(fault->t_us, 101000u);
  std::printf("watchdog: FAULT at t = %.3f ms after sample 0 (host silent since RUN_START, <= 1 ms before)\n",
              fault->t_us / 1000.0);
  // Telemetry ran until the fault: the last sample logged is at most one before the fault's.
  EXPECT_GE(last_seq + 1, fault->t_us / 1000u);
  EXPECT_LE(last_t_us, fault->t_us);
  (void)last_u;
}

TEST(Firmware, AKilledSeaRunLeavesTheFirmwareStoppedOnItsWatchdog) {
  const std::string dir = scratch_dir("fw_host_killed");
  Board board(dir);
  const std::string controller = dir + "/controller.json";
  const auto d = paper_design();
  ASSERT_TRUE(write_controller(d, d.params, controller));
  const std::string log = dir + "/run.csv";
  Child run({tool("sea-run"), "--port", board.pty(), controller, "--duration-s", "0", "-o", log}, dir + "/run.stdout",
            dir + "/run.stderr");
  for (int i = 0; i < 400 && count_rows(log) < 300; ++i) sleep_s(0.025);
  ASSERT_GE(count_rows(log), 300u);
  run.kill();    // SIGKILL: no STOP, no goodbye
  sleep_s(0.5);  // > watchdog (100 ms); the device's clock decides, this only waits for it
  auto s = connect(board.pty());
  ASSERT_TRUE(s);
  EXPECT_EQ(s->info().state, device::State::kFault);
  EXPECT_EQ(s->info().fault, device::Fault::kWatchdog);
  EXPECT_GE(count_rows(log), 300u);
}

TEST(Firmware, AnOutputBeyondYMaxStopsTheRunWithExitFive) {
  const std::string dir = scratch_dir("fw_y_limit");
  Board board(dir);
  const std::string controller = dir + "/controller.json";
  const auto d = paper_design();
  ASSERT_TRUE(write_controller(d, d.params, controller));
  const std::string log = dir + "/run.csv";
  // A step to r = 10 on a device whose y_max is 9 (configs/sim.json): the loop follows it into the limit.
  const Exec e = run_command(tool("sea-run") + " --port " + board.pty() + " " + controller +
                                 " --reference step:10@0.2 --duration-s 3 -o " + log,
                             dir);
  EXPECT_EQ(e.exit_code, 5) << e.err;
  EXPECT_NE(e.err.find("y limit"), std::string::npos) << e.err;
  const auto run_log = read_run_log(log);
  ASSERT_TRUE(run_log.has_value());
  ASSERT_FALSE(run_log->y.empty());
  EXPECT_GT(std::fabs(run_log->y.back()), 9.0);
  EXPECT_EQ(run_log->u.back(), 0.0);
  EXPECT_LT(run_log->y.size(), 3000u);
}

TEST(Firmware, RunsAChirpReferenceItMakesOnItsOwnClockAndRefusesOneAboveNyquist) {
  const std::string dir = scratch_dir("fw_chirp_reference");
  Board board(dir);
  ASSERT_FALSE(board.pty().empty());
  const std::string controller = dir + "/controller.json";
  const auto d = paper_design();
  ASSERT_TRUE(write_controller(d, d.params, controller));
  const std::string log = dir + "/run.csv";
  const Exec e = run_command(tool("sea-run") + " --port " + board.pty() + " " + controller +
                                 " --reference chirp:0.5,0.5,5,4 --duration-s 3 -o " + log,
                             dir);
  ASSERT_EQ(e.exit_code, 0) << e.err;
  const auto run_log = read_run_log(log);
  ASSERT_TRUE(run_log.has_value());
  ASSERT_GE(run_log->r.size(), 300u);
  // The board's r, sample by sample (its fixed-point phase), is the formula: 0.5 sin(2 pi (0.5 t + 4.5 t^2 / 8)).
  double worst = 0.0;
  for (size_t k = 0; k < run_log->r.size(); ++k) {
    const double t = run_log->seq[k] / 1000.0;
    const double want = 0.5 * std::sin(2.0 * 3.14159265358979323846 * (0.5 * t + 4.5 * t * t / 8.0));
    worst = std::max(worst, std::fabs(run_log->r[k] - want));
  }
  EXPECT_LT(worst, 2e-6);
  // The firmware refuses a sweep past its Nyquist by name (sent through the link, past sea-run's own check).
  auto s = connect(board.pty());
  ASSERT_TRUE(s);
  auto set = link::upload_controller(*s, d.params);
  ASSERT_TRUE(set.has_value()) << set.error().message;
  link::RunRequest req;
  req.reference.kind = device::ReferenceKind::kChirp;
  req.reference.amplitude = 0.5f;
  req.reference.frequency_hz = 0.5f;
  req.reference.frequency_end_hz = 600.0f;
  req.reference.sweep_s = 4.0f;
  auto r = link::start_run(*s, *set, req);
  ASSERT_FALSE(r.has_value());
  EXPECT_NE(r.error().message.find(device::to_string(device::ReferenceError::kBadFrequency)), std::string::npos)
      << r.error().message;
}

}  // namespace
}  // namespace sea::run_test
