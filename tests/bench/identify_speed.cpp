// Speed of sea-identify on the record: 60 000+ samples (a 60 s chirp 0.1-20 Hz at 1 kHz through the
// paper plant, 5 % noise), CSV parse included. Aim: the whole process under 50 ms on a 2-core machine.
// Prints the median over repeats of (a) each library stage, (b) identify() on the parsed log, and (c) the
// built tool run as a process (fork + exec + parse + identify + report + model.json), with and without
// --orders 1:4. Run: build/<dir>/tests/bench/identify_speed [repeats]. Aims (issue 9): the whole
// process (defaults: levels, initial-state decision, delay search) under 100 ms, --orders 1:4 under 2 s.
#include <sys/resource.h>
#include <sys/time.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "../identify/chirp_data.hpp"
#include "sea/identify/fit.hpp"
#include "sea/identify/frf.hpp"
#include "sea/identify/identify.hpp"
#include "sea/identify/metrics.hpp"
#include "sea/identify/preprocess.hpp"
#include "sea/identify/residual_tests.hpp"
#include "sea/io/csv_reader.hpp"

namespace {

// CPU time (user + system) of this process and of its finished children: on a shared 2-core machine the
// wall clock measures the other jobs as much as ours, the CPU time only ours. Both are printed.
double cpu_ms() {
  rusage self{}, kids{};
  getrusage(RUSAGE_SELF, &self);
  getrusage(RUSAGE_CHILDREN, &kids);
  auto ms = [](const timeval& t) {
    return 1e3 * static_cast<double>(t.tv_sec) + 1e-3 * static_cast<double>(t.tv_usec);
  };
  return ms(self.ru_utime) + ms(self.ru_stime) + ms(kids.ru_utime) + ms(kids.ru_stime);
}

struct Timing {
  double cpu_ms;
  double wall_ms;
};

Timing median_ms(int repeats, const std::function<void()>& f) {
  std::vector<double> cpu, wall;
  for (int i = 0; i < repeats; ++i) {
    const double c0 = cpu_ms();
    const auto w0 = std::chrono::steady_clock::now();
    f();
    wall.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - w0).count());
    cpu.push_back(cpu_ms() - c0);
  }
  std::sort(cpu.begin(), cpu.end());
  std::sort(wall.begin(), wall.end());
  return {cpu[cpu.size() / 2], wall[wall.size() / 2]};
}

void row(const char* what, Timing t) { std::printf("  %-44s %9.2f %9.2f\n", what, t.cpu_ms, t.wall_ms); }

sea::identify::Signals to_signals(const sea::io::LogSignals& log) {
  return {.t = log.t, .u = log.u, .y = log.y, .seq = log.seq, .r = log.r, .lines = log.lines, .source = log.path};
}

}  // namespace

int main(int argc, char** argv) {
  const int repeats = argc > 1 ? std::max(1, std::atoi(argv[1])) : 7;
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / "sea_identify_speed";
  fs::create_directories(dir);
  const std::string csv = (dir / "chirp_60s.csv").string();
  sea::identify::testing::ChirpLog c;  // 0.5 s settle + 60 s sweep at 1 kHz = 60 500 samples
  sea::identify::testing::write_log_csv(
      sea::identify::testing::make_chirp_log(sea::identify::testing::paper_plant(), c), csv);

  auto log = sea::io::read_log(csv);
  if (!log) {
    std::fprintf(stderr, "%s\n", log.error().message.c_str());
    return 1;
  }
  const sea::identify::Signals sig = to_signals(*log);
  const auto pre = sea::identify::preprocess(sig, {});
  if (!pre) return 1;
  const sea::identify::Dataset& d = pre->data;
  sea::identify::FitOptions auto_delay;  // --delay auto (0..50)
  sea::identify::FitOptions no_delay;
  no_delay.delay_samples = 0;
  auto fit = sea::identify::fit_transfer_function(d, auto_delay);
  if (!fit) return 1;

  std::printf("sea-identify speed, %lld samples, median of %d runs\n", static_cast<long long>(d.size()), repeats);
  std::printf("  %-44s %9s %9s\n", "", "CPU ms", "wall ms");
  row("CSV read + parse (read_log)", median_ms(repeats, [&] { (void)sea::io::read_log(csv); }));
  row("preprocess (checks, excitation, offsets)",
      median_ms(repeats, [&] { (void)sea::identify::preprocess(sig, {}); }));
  row("fit, --delay 0", median_ms(repeats, [&] { (void)sea::identify::fit_transfer_function(d, no_delay); }));
  row("fit, --delay auto (0..50)",
      median_ms(repeats, [&] { (void)sea::identify::fit_transfer_function(d, auto_delay); }));
  row("metrics + residual tests", median_ms(repeats, [&] {
        (void)sea::identify::compute_metrics(d.y, fit->y_sim, 3);
        (void)sea::identify::test_residuals(d.y - fit->y_sim, d.u);
      }));
  row("H1 frequency response (Welch)",
      median_ms(repeats, [&] { (void)sea::identify::estimate_frf(d.u, d.y, d.sample_time_s); }));
  sea::identify::IdentifyOptions io;
  row("identify() (all of the above, delay auto)",
      median_ms(repeats, [&] { (void)sea::identify::identify(sig, nullptr, io); }));
  sea::identify::IdentifyOptions orders = io;
  orders.orders = sea::identify::OrderRange{1, 4};
  row("identify() --orders 1:4 (10 structures)",
      median_ms(std::max(1, repeats / 2), [&] { (void)sea::identify::identify(sig, nullptr, orders); }));

  const std::string tool = SEA_BINARY_DIR "/apps/sea-identify/sea-identify";
  if (!fs::exists(tool)) {
    std::printf("  (the tool is not built at %s: process timings skipped)\n", tool.c_str());
    return 0;
  }
  const std::string model = (dir / "model.json").string();
  auto process = [&](const std::string& extra) {
    const std::string cmd = "'" + tool + "' '" + csv + "' -o '" + model + "' " + extra + " >/dev/null 2>&1";
    return median_ms(repeats, [&] {
      const int rc = std::system(cmd.c_str());
      if (rc != 0) std::fprintf(stderr, "tool failed: %s\n", cmd.c_str());
    });
  };
  row("process: sea-identify LOG -o model.json", process(""));
  row("process: ... --delay 0", process("--delay 0"));
  row("process: ... --orders 1:4", process("--orders 1:4"));
  std::printf("(aims, issue 9: the whole process under 100 ms; --orders 1:4 under 2 s)\n");
  return 0;
}
