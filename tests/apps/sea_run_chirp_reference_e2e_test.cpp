// sea-run --reference chirp:A,f0,f1,T[@t0] as a user runs it: the device makes the sweep on its own clock
// (`--port sim` in-process and over a PTY served by sea-sim), the log's r is the formula, and a spec the
// parser or the controller's sample rate cannot take is refused in one line with exit 2.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "sea_run_support.hpp"
#include "support/paper.hpp"

namespace paper = sea::test::paper;

namespace sea::run_test {
namespace {

constexpr double kPi = 3.14159265358979323846;

struct Files {
  std::string dir, controller, sim_config, log;
};

Files setup(const std::string& name) {
  Files s;
  s.dir = scratch_dir(name);
  const auto d = paper_design();
  s.controller = s.dir + "/controller.json";
  EXPECT_TRUE(write_controller(d, d.params, s.controller));
  s.sim_config = write_text(s.dir + "/sim.json", paper::sim_json());
  s.log = s.dir + "/run.csv";
  return s;
}

// r of chirp:0.5,0.5,5,4@t0 at t: 0.5 sin(2 pi (0.5 s + 4.5 s^2 / 8)), s = (t - t0) mod 4; 0 before t0.
double chirp_r(double t, double t0) {
  if (t < t0) return 0.0;
  const double s = std::fmod(t - t0, 4.0);
  return 0.5 * std::sin(2.0 * kPi * (0.5 * s + (5.0 - 0.5) * s * s / (2.0 * 4.0)));
}

// The log follows the formula sample by sample, and the loop answered it.
void expect_chirp_log(const RunLog& log, size_t samples, double t0) {
  ASSERT_EQ(log.r.size(), samples);
  double worst = 0.0, y_max = 0.0;
  for (size_t k = 0; k < log.r.size(); ++k) {
    worst = std::max(worst, std::fabs(log.r[k] - chirp_r(log.seq[k] / 1000.0, t0)));
    y_max = std::max(y_max, std::fabs(log.y[k]));
  }
  EXPECT_LT(worst, 2e-6);  // float32 r on the wire
  // The paper's loop (poles at -4, -5 rad/s) follows the slow start of the sweep and rolls off above ~1 Hz.
  EXPECT_GT(y_max, 0.2);
  EXPECT_LT(y_max, 1.0);
}

TEST(SeaRunChirpReference, TheInProcessDeviceSweepsAndTheLoggedRIsTheFormula) {
  const Files s = setup("chirp_ref_sim");
  const Exec e = run_command(tool("sea-run") + " --port sim " + s.controller + " --sim-config " + s.sim_config +
                                 " --reference chirp:0.5,0.5,5,4@0.5 --duration-s 5 -o " + s.log,
                             s.dir);
  ASSERT_EQ(e.exit_code, 0) << e.err;
  const auto log = read_run_log(s.log);
  ASSERT_TRUE(log.has_value());
  expect_chirp_log(*log, 5000, 0.5);
  EXPECT_NE(log->text.find("# reference: chirp:0.5,0.5,5,4@0.5 (chirp 0.5 from 0.5 to 5 Hz in 4 s, repeated from "
                           "0.5 s)"),
            std::string::npos);
}

TEST(SeaRunChirpReference, SeaSimOverAPtySweepsTheSame) {
  const Files s = setup("chirp_ref_pty");
  Child sim({tool("sea-sim"), "--fast", "--config", s.sim_config}, "", s.dir + "/sim.stderr");
  const std::string pty = sim.first_line(10.0);
  ASSERT_FALSE(pty.empty()) << "sea-sim printed no PTY path";
  const Exec e = run_command(tool("sea-run") + " --port " + pty + " " + s.controller +
                                 " --reference chirp:0.5,0.5,5,4 --duration-s 5 -o " + s.log,
                             s.dir);
  ASSERT_EQ(e.exit_code, 0) << e.err;
  const auto log = read_run_log(s.log);
  ASSERT_TRUE(log.has_value());
  expect_chirp_log(*log, 5000, 0.0);
}

TEST(SeaRunChirpReference, RefusesABadChirpInOneLineWithExitTwo) {
  const Files s = setup("chirp_ref_bad");
  const struct {
    const char* spec;
    const char* says;
  } cases[] = {
      {"chirp:0.5,0.5,5", "chirp takes 4 values (A,f0,f1,T), got 3"},
      {"chirp:0.5,0.5,x,4", "f1 is not a number"},
      {"chirp:0.5,0.5,5,-4", "the sweep time T must be > 0 s"},
      // Beyond the controller's Nyquist (1 kHz): checked before anything is sent.
      {"chirp:0.5,0.5,600,4", "frequency must be > 0 and below Nyquist (controller.json's sample rate is 1000 Hz)"},
      {"chirp:0.5,0.5,5,0.001", "chirp sweep must last at least two samples"},
  };
  for (const auto& c : cases) {
    const Exec e = run_command(
        tool("sea-run") + " --port sim " + s.controller + " --reference '" + c.spec + "' --duration-s 1 -o " + s.log,
        s.dir);
    EXPECT_EQ(e.exit_code, 2) << c.spec << ": " << e.err;
    EXPECT_NE(e.err.find(c.says), std::string::npos) << e.err;
    EXPECT_EQ(std::count(e.err.begin(), e.err.end(), '\n'), 1) << e.err;
  }
}

}  // namespace
}  // namespace sea::run_test
