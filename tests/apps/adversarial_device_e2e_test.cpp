// A device that misbehaves, for sea-chirp and sea-run alike (issue 25, items 3, 4, 7, 8): it is stopped by a STOP
// from elsewhere mid-activity, goes silent, never answers, or faults; the log cannot be written (/dev/full); a
// flag value is bad. Each case asserts the exit code, what the log says (its closing `# end:` line and the true
// count of missing samples, or that an old log was left untouched) and the message. The misbehaving device is the
// in-process virtual SEA with its test hook (--sim-misbehave, link/sim_transport.hpp); the STOP from elsewhere
// is also sent by a second program on a sea-sim PTY.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <array>
#include <fstream>
#include <sstream>
#include <string>

#include "sea/device/protocol.hpp"
#include "sea_run_support.hpp"
#include "support/paper.hpp"

namespace paper = sea::test::paper;

namespace sea::run_test {
namespace {

const std::string kSimConfig = paper::sim_json(R"("disturbance": {"kind": "step", "amplitude": 200, "start_s": 1.0})");

// The paper plant whose output limit the run exceeds (a y-limit fault).
const std::string kLowLimitSimConfig =
    paper::sim_json(R"("disturbance": {"kind": "step", "amplitude": 200, "start_s": 1.0},
  "device": {"y_max": 0.5})");

// The chirp's output reaches 0.01 within its first second.
const std::string kTinyLimitSimConfig = paper::sim_json(R"("device": {"y_max": 0.01})");

std::string read_all(const std::string& path) {
  std::ifstream f(path);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

std::string end_line(const std::string& text) {
  const auto at = text.find("\n# end: ");
  if (at == std::string::npos) return "";
  return text.substr(at + 1, text.find('\n', at + 1) - at - 1);
}

bool contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

struct Tools {
  std::string dir, sim, controller, chirp_base, run_base;
};

Tools setup(const std::string& name, const std::string& sim_config = kSimConfig) {
  Tools t;
  t.dir = scratch_dir(name);
  t.sim = write_text(t.dir + "/sim.json", sim_config);
  t.controller = t.dir + "/controller.json";
  const auto d = paper_design();
  EXPECT_TRUE(write_controller(d, d.params, t.controller));
  t.chirp_base = tool("sea-chirp") + " --port sim --sim-config " + t.sim + " --duration-s 3 --quiet ";
  t.run_base = tool("sea-run") + " --port sim --sim-config " + t.sim + " " + t.controller + " --quiet ";
  return t;
}

// ---- a STOP from elsewhere one second in -------------------------------------------------------------

TEST(AdversarialDevice, SeaChirpStoppedFromElsewhereExitsFourWithTheDevicesReasonAndATrueMissingCount) {
  const Tools t = setup("adv_chirp_stop");
  const Exec r = run_command(t.chirp_base + "--sim-misbehave stop@1 -o " + t.dir + "/log.csv", t.dir);
  EXPECT_EQ(r.exit_code, 4) << r.err;
  EXPECT_TRUE(contains(r.err, "did not complete")) << r.err;
  EXPECT_TRUE(contains(r.err, "stopped by a command")) << r.err;
  EXPECT_FALSE(contains(r.err, "too slow")) << r.err;
  const std::string log = read_all(t.dir + "/log.csv");
  EXPECT_TRUE(contains(end_line(log), "# end: stopped early: the device went idle after sample 999 of 4000")) << log;
  EXPECT_TRUE(contains(log, "# samples: 1000 of 4000 planned in the log, 3000 missing")) << log;
  // sea-identify refuses the cut-short log, naming the file and its reason; --accept-incomplete only warns.
  const Exec id = run_command(tool("sea-identify") + " " + t.dir + "/log.csv", t.dir);
  EXPECT_EQ(id.exit_code, 3) << id.err;
  EXPECT_TRUE(contains(id.err, t.dir + "/log.csv: the recording ended early (# end: stopped early")) << id.err;
  const Exec id2 = run_command(tool("sea-identify") + " --accept-incomplete " + t.dir + "/log.csv", t.dir);
  EXPECT_TRUE(contains(id2.err, "warning: " + t.dir + "/log.csv: the recording ended early")) << id2.err;
}

TEST(AdversarialDevice, SeaIdentifyRefusesAChirpLogCutOffBeforeItsEndLine) {
  // A complete log whose closing lines are lost (the tool killed, the file copied while recording): its rows
  // look whole, but a log_version 2 log without `# end:` was cut off, and sea-identify says so.
  const Tools t = setup("adv_chirp_cut");
  const Exec r = run_command(t.chirp_base + "-o " + t.dir + "/log.csv", t.dir);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string log = read_all(t.dir + "/log.csv");
  ASSERT_TRUE(contains(log, "# log_version: 2\n")) << log;
  const std::size_t end = log.find("# end:");
  ASSERT_NE(end, std::string::npos) << log;
  const std::string cut = write_text(t.dir + "/cut.csv", log.substr(0, end));
  const Exec id = run_command(tool("sea-identify") + " " + cut, t.dir);
  EXPECT_EQ(id.exit_code, 3) << id.err;
  EXPECT_TRUE(contains(id.err, cut + ": the recording has no closing '# end:' line")) << id.err;
  const Exec id2 = run_command(tool("sea-identify") + " --accept-incomplete " + cut, t.dir);
  EXPECT_EQ(id2.exit_code, 0) << id2.err;
  EXPECT_TRUE(contains(id2.err, "warning: " + cut + ": the recording has no closing '# end:' line")) << id2.err;
}

TEST(AdversarialDevice, SeaRunStoppedFromElsewhereExitsFourWithTheDevicesReasonAndATrueMissingCount) {
  const Tools t = setup("adv_run_stop");
  const Exec r = run_command(t.run_base + "--sim-misbehave stop@1 -o " + t.dir + "/run.csv", t.dir);
  EXPECT_EQ(r.exit_code, 4) << r.err;
  EXPECT_TRUE(contains(r.err, "the run did not complete: the device went idle after sample 999 of 6000")) << r.err;
  const std::string log = read_all(t.dir + "/run.csv");
  EXPECT_TRUE(contains(end_line(log), "# end: stopped early:")) << log;
  EXPECT_TRUE(contains(log, "# samples: 1000 of 6000 planned in the log, 5000 missing")) << log;
  EXPECT_TRUE(contains(log, "not compared with the prediction: the run did not complete")) << log;
}

// A STOP 250 samples before the planned end is not a completed activity whose last frames were lost (found in
// review: a tolerance of 0.3 s of samples took it for one, exit 0 and '# end: completed').
TEST(AdversarialDevice, AStopShortlyBeforeThePlannedEndIsStillAnEarlyStopInBothTools) {
  const Tools t = setup("adv_late_stop");
  const Exec c = run_command(t.chirp_base + "--sim-misbehave stop@3.75 -o " + t.dir + "/log.csv", t.dir);
  EXPECT_EQ(c.exit_code, 4) << c.err;
  EXPECT_TRUE(contains(end_line(read_all(t.dir + "/log.csv")), "# end: stopped early:")) << c.err;
  const Exec r = run_command(t.run_base + "--duration-s 2 --sim-misbehave stop@1.75 -o " + t.dir + "/run.csv", t.dir);
  EXPECT_EQ(r.exit_code, 4) << r.err;
  EXPECT_TRUE(contains(end_line(read_all(t.dir + "/run.csv")), "# end: stopped early:")) << r.err;
}

// A real second program on a sea-sim PTY writes STOP while sea-chirp records.
TEST(AdversarialDevice, SeaChirpOnAPtyStoppedByASecondProgramExitsFour) {
  const Tools t = setup("adv_chirp_pty_stop");
  test::Process sim(test::tool_path("sea-sim"), {"--config", t.sim});
  const std::string pty = sim.first_line(10.0);
  ASSERT_FALSE(pty.empty()) << sim.err();
  test::Process chirp(test::tool_path("sea-chirp"),
                      {"--port", pty, "--duration-s", "3", "--quiet", "-o", t.dir + "/log.csv"});
  usleep(1'500'000);  // about one second into the chirp (after the handshake)
  const int fd = ::open(pty.c_str(), O_RDWR | O_NOCTTY);
  ASSERT_GE(fd, 0);
  std::array<uint8_t, device::kMaxWireFrame> frame{};
  const size_t n = device::encode_message(device::StopCmd{}, 0, frame.data(), frame.size());
  ASSERT_EQ(::write(fd, frame.data(), n), static_cast<ssize_t>(n));
  const int code = chirp.wait(20.0);
  ::close(fd);
  EXPECT_EQ(code, 4) << chirp.err();
  const std::string log = read_all(t.dir + "/log.csv");
  EXPECT_TRUE(contains(end_line(log), "# end: stopped early:")) << log << chirp.err();
}

// A run that ended with `code`, saying `what` on stderr, and whose log `log` closes with a line containing `end`.
void expect_end(const Exec& r, int code, const std::string& what, const std::string& log, const std::string& end) {
  EXPECT_EQ(r.exit_code, code) << r.err;
  EXPECT_TRUE(contains(r.err, what)) << r.err;
  EXPECT_TRUE(contains(end_line(read_all(log)), end)) << log;
}

// ---- a device that goes silent, never answers, faults ----------------------------------------------------

TEST(AdversarialDevice, ADeviceThatGoesSilentIsExitFourInBothTools) {
  const Tools t = setup("adv_silent");
  const Exec c = run_command(t.chirp_base + "--sim-misbehave silent@1 -o " + t.dir + "/log.csv", t.dir);
  expect_end(c, 4, "the device went silent", t.dir + "/log.csv", "# end: device silent: no telemetry");
  const Exec r = run_command(t.run_base + "--sim-misbehave silent@1 -o " + t.dir + "/run.csv", t.dir);
  expect_end(r, 4, "the device went silent", t.dir + "/run.csv", "# end: device silent: no telemetry");
}

TEST(AdversarialDevice, ADeviceThatNeverAnswersLeavesAGoodLogUntouchedEvenWithForceInBothTools) {
  const Tools t = setup("adv_mute");
  const std::string good = "# a good log\nseq,t,u,y\n0,0,0,0\n1,0.001,0,0\n";
  for (const std::string& base : {t.chirp_base, t.run_base}) {
    write_text(t.dir + "/good.csv", good);
    const Exec r = run_command(base + "--sim-misbehave mute --force -o " + t.dir + "/good.csv", t.dir);
    EXPECT_EQ(r.exit_code, 4) << r.err;
    EXPECT_TRUE(contains(r.err, "no device answered")) << r.err;
    EXPECT_TRUE(contains(r.err, t.dir + "/good.csv was not touched")) << r.err;
    EXPECT_EQ(read_all(t.dir + "/good.csv"), good);
  }
}

TEST(AdversarialDevice, AFaultIsExitFiveWithTheFaultInTheLogsEnd) {
  const Tools t = setup("adv_fault", kLowLimitSimConfig);
  const Exec r = run_command(t.run_base + "--reference step:1@0.2 --duration-s 3 -o " + t.dir + "/run.csv", t.dir);
  expect_end(r, 5, "the device stopped on a fault: y limit at t = ", t.dir + "/run.csv",
             "# end: fault: y limit at t = ");
  const Tools tc = setup("adv_fault_chirp", kTinyLimitSimConfig);
  const Exec c = run_command(tc.chirp_base + "-o " + t.dir + "/log.csv", t.dir);
  expect_end(c, 5, "the device stopped on a fault: y limit at t = ", t.dir + "/log.csv",
             "# end: fault: y limit at t = ");
}

// The host's heartbeat no longer reaches the device: its watchdog stops the activity on a fault.
TEST(AdversarialDevice, AWatchdogStopIsExitFiveNamingTheWatchdogInBothTools) {
  const Tools t = setup("adv_watchdog");
  for (const std::string& base : {t.chirp_base, t.run_base}) {
    const Exec r = run_command(base + "--sim-misbehave deaf@1 -o " + t.dir + "/wd.csv --force", t.dir);
    expect_end(r, 5, "the device stopped on a fault: watchdog at t = 1.", t.dir + "/wd.csv",
               "# end: fault: watchdog at t = 1.");
  }
}

// ---- outputs that cannot be written, bad flag values -----------------------------------------------------

TEST(AdversarialDevice, ALogOnAFullDiskIsExitThreeInBothToolsAndNotCalledKept) {
  const Tools t = setup("adv_full");
  for (const std::string& base : {t.chirp_base, t.run_base}) {
    const Exec r = run_command(base + "--force -o /dev/full", t.dir);
    EXPECT_EQ(r.exit_code, 3) << base << r.err;
    EXPECT_TRUE(contains(r.err, "/dev/full")) << r.err;
    EXPECT_TRUE(contains(r.err, "No space left on device")) << r.err;
    EXPECT_FALSE(contains(r.err, "kept")) << r.err;
  }
}

// A disk that fills mid-run: the shell's file size limit (100 kB; SIGXFSZ ignored, so the write fails with
// EFBIG) stops the log after about a second of samples.
TEST(AdversarialDevice, ALogThatCannotGrowMidActivityIsExitThreeAndStopsTheDeviceInBothTools) {
  const Tools t = setup("adv_fsize");
  const std::string limit = "trap '' XFSZ; ulimit -f 200; ";
  for (const std::string& base : {t.chirp_base, t.run_base}) {
    const Exec r = run_command(limit + base + "-o " + t.dir + "/grow.csv --force", t.dir);
    EXPECT_EQ(r.exit_code, 3) << base << r.err;
    EXPECT_TRUE(contains(r.err, "cannot write the log: " + t.dir + "/grow.csv: write failed")) << r.err;
    EXPECT_TRUE(contains(r.err, "the device was stopped")) << r.err;
    EXPECT_FALSE(contains(r.err, "kept")) << r.err;
  }
}

TEST(AdversarialDevice, BadRunFlagValuesAreUsageErrors) {
  const Tools t = setup("adv_flags");
  const Exec ref = run_command(t.run_base + "--reference sine:1,600 -o " + t.dir + "/a.csv", t.dir);
  EXPECT_EQ(ref.exit_code, 2) << ref.err;
  EXPECT_TRUE(contains(ref.err, "--reference sine:1,600")) << ref.err;
  for (const char* d : {"1e7", "-1", "nan", "inf", "86401"}) {
    const Exec r = run_command(t.run_base + "--duration-s " + d + " -o " + t.dir + "/b.csv", t.dir);
    EXPECT_EQ(r.exit_code, 2) << d << ": " << r.err;
    EXPECT_TRUE(contains(r.err, "--duration-s: expected seconds in [0, 86400]")) << r.err;
  }
  EXPECT_FALSE(std::ifstream(t.dir + "/a.csv").good());
}

TEST(AdversarialDevice, AnUnboundedRunIsNotComparedAsIfItLastedZeroSeconds) {
  const Tools t = setup("adv_unbounded");
  const Exec r = run_command(t.run_base + "--duration-s 0 --stop-after-samples 2500 -o " + t.dir + "/run.csv", t.dir);
  EXPECT_EQ(r.exit_code, 130) << r.err;
  EXPECT_FALSE(contains(r.out, "lasts 0 s")) << r.out;
  EXPECT_TRUE(contains(r.out, "the run lasts until stopped")) << r.out;
  const std::string log = read_all(t.dir + "/run.csv");
  EXPECT_TRUE(contains(log, "# duration_s: until stopped")) << log;
  EXPECT_TRUE(contains(log, "# samples: 2500 in the log, 0 missing")) << log;
}

}  // namespace
}  // namespace sea::run_test
