// The friction fit's figures (issue 20): on the virtual SEA (sea::plant::Plant, paper plant, 5 % output noise,
// sea-chirp's 60 s sweep 0.1-20 Hz at 1 kHz) with friction, sea-identify's defaults (--friction auto):
//   targets  truth vs estimate +- sigma for Coulomb 15 and for stiction + Stribeck, amplitude 50 and 200
//            (aims: Coulomb b0/a1/a0 within 3 %, F_c within 15 %; Stribeck within 5 % / 25 %)
//   table    the table (friction 0/5/15/30 at amplitude 50, 15 at 200), --friction none vs auto
//   linear   30 seeds of a linear plant: how often auto picks friction (aim: at most 1 of 30)
//   speed    identify() and the tool's whole process on a 60 000-sample linear log with --friction auto (aim < 1 s)
// Run: build/<dir>/tests/bench/friction_fit_bench [targets|table|linear|speed] (all when none is given).
#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include "../identify/chirp_data.hpp"
#include "../identify/friction_data.hpp"
#include "sea/base/format.hpp"
#include "sea/identify/identify.hpp"

namespace {

using sea::identify::FrictionChoice;
using sea::identify::IdentifyOptions;
using sea::identify::IdentifyResult;
using sea::identify::testing::FrictionLog;
using sea::plant::FrictionLaw;

constexpr double kB0 = 0.6945, kA1 = 21.57, kA0 = 49.95;

double pct(double est, double truth) { return 100.0 * (est - truth) / truth; }

IdentifyResult run(const sea::identify::Signals& s, FrictionChoice choice) {
  IdentifyOptions o;
  o.friction = choice;
  auto r = sea::identify::identify(s, nullptr, o);
  if (!r) {
    std::fprintf(stderr, "identify failed: %s\n", r.error().message.c_str());
    std::exit(1);
  }
  return std::move(*r);
}

void print_row(const char* name, double truth, double est, double sd) {
  std::printf("    %-4s %10.4g %10.4g +- %-9.3g %+7.2f %%  (%.1f sigma)\n", name, truth, est, sd, pct(est, truth),
              sd > 0 ? std::abs(est - truth) / sd : 0.0);
}

double cpu_s() {
  rusage self{}, kids{};
  getrusage(RUSAGE_SELF, &self);
  getrusage(RUSAGE_CHILDREN, &kids);
  auto s = [](const timeval& t) { return static_cast<double>(t.tv_sec) + 1e-6 * static_cast<double>(t.tv_usec); };
  return s(self.ru_utime) + s(self.ru_stime) + s(kids.ru_utime) + s(kids.ru_stime);
}

void targets() {
  std::printf("targets: virtual SEA (paper plant, 5 %% noise), sea-chirp sweep 60 s, defaults (--friction auto)\n");
  struct Case {
    const char* name;
    FrictionLaw law;
    double amplitude;
  };
  const Case cases[] = {{"Coulomb 15, amplitude 50", FrictionLaw::coulomb(15.0), 50.0},
                        {"Coulomb 15, amplitude 200", FrictionLaw::coulomb(15.0), 200.0},
                        {"Coulomb 10 + stiction 8, v_s 0.1, amplitude 50", {10.0, 10.0, 8.0, 0.1}, 50.0},
                        {"Coulomb 10 + stiction 8, v_s 0.1, amplitude 200", {10.0, 10.0, 8.0, 0.1}, 200.0},
                        {"Coulomb 15 + stiction 15, v_s 0.02, amplitude 50", {15.0, 15.0, 15.0, 0.02}, 50.0}};
  for (const Case& c : cases) {
    FrictionLog log;
    log.friction = c.law;
    log.amplitude = c.amplitude;
    const auto s = sea::identify::testing::make_friction_log(log);
    const double c0 = cpu_s();
    const IdentifyResult r = run(s, FrictionChoice::kAuto);
    const double ms = 1e3 * (cpu_s() - c0);
    std::printf("  %s: model %s, fit %.2f %%, identify() %.0f ms CPU, %d LM iterations\n    decision: %s\n", c.name,
                r.friction.model(), r.metrics.fit_percent, ms, r.friction.fit ? r.friction.fit->iterations : 0,
                r.friction.decision.c_str());
    print_row("b0", kB0, r.fit.theta(0), r.fit.std(0));
    print_row("a1", kA1, r.fit.theta(1), r.fit.std(1));
    print_row("a0", kA0, r.fit.theta(2), r.fit.std(2));
    if (r.friction.fit) {
      const FrictionLaw l = r.friction.fit->law(), e = r.friction.fit->law_std();
      print_row("Fc+", c.law.coulomb_positive, l.coulomb_positive, e.coulomb_positive);
      if (!l.symmetric()) print_row("Fc-", c.law.coulomb_negative, l.coulomb_negative, e.coulomb_negative);
      if (r.friction.fit->structure.stribeck) {
        print_row("Fst", c.law.stiction, l.stiction, e.stiction);
        print_row("vs", c.law.stribeck_velocity, l.stribeck_velocity, e.stribeck_velocity);
      }
    }
  }
}

void table() {
  std::printf("table: virtual SEA (paper plant), sea-chirp sweep, --friction none vs auto\n");
  std::printf("  %-12s %4s | %-38s %8s | %-38s %8s %8s\n", "friction", "amp", "none: G", "b0 err", "auto: G", "b0 err",
              "F_c");
  const std::pair<double, double> rows[] = {{0.0, 50.0}, {5.0, 50.0}, {15.0, 50.0}, {30.0, 50.0}, {15.0, 200.0}};
  for (auto [fc, amp] : rows) {
    FrictionLog log;
    log.friction = FrictionLaw::coulomb(fc);
    log.amplitude = amp;
    const auto s = sea::identify::testing::make_friction_log(log);
    const IdentifyResult n = run(s, FrictionChoice::kNone);
    const IdentifyResult a = run(s, FrictionChoice::kAuto);
    auto g = [](const IdentifyResult& r) {
      char b[80];
      std::snprintf(b, sizeof b, "%.4g / (s^2 + %.4g s + %.4g)", r.fit.theta(0), r.fit.theta(1), r.fit.theta(2));
      return std::string(b);
    };
    const std::string fcs =
        a.friction.fit ? sea::strf("%.3g", a.friction.fit->law().coulomb_positive) : std::string("none");
    std::printf("  %-12.3g %4.0f | %-38s %+7.2f%% | %-38s %+7.2f%% %8s\n", fc, amp, g(n).c_str(),
                pct(n.fit.theta(0), kB0), g(a).c_str(), pct(a.fit.theta(0), kB0), fcs.c_str());
  }
}

void linear(int seeds) {
  std::printf(
      "linear: %d seeds of a linear plant (paper G, 5 %% noise, sea-chirp sweep at amplitude 50 and the\n"
      "identification tests' chirp at 100): how often --friction auto picks friction\n",
      seeds);
  int picked_plant = 0, picked_chirp = 0;
  double worst_plant = -1e300, worst_chirp = -1e300;
  for (int i = 0; i < seeds; ++i) {
    FrictionLog log;
    log.seed = 1000 + static_cast<uint64_t>(i);
    const IdentifyResult a = run(sea::identify::testing::make_friction_log(log), FrictionChoice::kAuto);
    picked_plant += a.friction.fit ? 1 : 0;
    if (a.friction.bic_gain) worst_plant = std::max(worst_plant, *a.friction.bic_gain);
    sea::identify::testing::ChirpLog c;
    c.seed = 2000 + static_cast<unsigned>(i);
    const IdentifyResult b =
        run(sea::identify::testing::make_chirp_log(sea::identify::testing::paper_plant(), c), FrictionChoice::kAuto);
    picked_chirp += b.friction.fit ? 1 : 0;
    if (b.friction.bic_gain) worst_chirp = std::max(worst_chirp, *b.friction.bic_gain);
  }
  std::printf(
      "  virtual SEA without friction: friction chosen in %d of %d (largest BIC gain beyond price and margin "
      "%.3g; > 0 would choose)\n",
      picked_plant, seeds, worst_plant);
  std::printf("  exact-ZOH chirp log:          friction chosen in %d of %d (largest %.3g)\n", picked_chirp, seeds,
              worst_chirp);
}

void speed() {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / "sea_friction_bench";
  fs::create_directories(dir);
  sea::identify::testing::ChirpLog c;  // 60 500 samples, the identify_speed log
  const auto s = sea::identify::testing::make_chirp_log(sea::identify::testing::paper_plant(), c);
  const std::string csv = (dir / "chirp_60s.csv").string();
  sea::identify::testing::write_log_csv(s, csv);
  FrictionLog fl;
  fl.friction = FrictionLaw::coulomb(15.0);
  const auto sf = sea::identify::testing::make_friction_log(fl);
  const std::string csvf = (dir / "friction_60s.csv").string();
  sea::identify::testing::write_log_csv(sf, csvf);
  std::printf("speed (median of 5; CPU and wall seconds):\n");
  auto time = [](const auto& f) {
    std::vector<double> cpu, wall;
    for (int i = 0; i < 5; ++i) {
      const double c0 = cpu_s();
      const auto w0 = std::chrono::steady_clock::now();
      f();
      wall.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - w0).count());
      cpu.push_back(cpu_s() - c0);
    }
    std::sort(cpu.begin(), cpu.end());
    std::sort(wall.begin(), wall.end());
    return std::pair{cpu[2], wall[2]};
  };
  auto row = [](const char* what, std::pair<double, double> t) {
    std::printf("  %-58s %7.3f %7.3f\n", what, t.first, t.second);
  };
  row("identify(), linear log, --friction none", time([&] { (void)run(s, FrictionChoice::kNone); }));
  row("identify(), linear log, --friction auto", time([&] { (void)run(s, FrictionChoice::kAuto); }));
  row("identify(), Coulomb-15 log, --friction auto", time([&] { (void)run(sf, FrictionChoice::kAuto); }));
  const std::string tool = SEA_BINARY_DIR "/apps/sea-identify/sea-identify";
  if (!fs::exists(tool)) {
    std::printf("  (the tool is not built at %s: process timings skipped)\n", tool.c_str());
    return;
  }
  auto process = [&](const std::string& log, const std::string& extra) {
    const std::string cmd =
        "'" + tool + "' '" + log + "' -o '" + (dir / "model.json").string() + "' " + extra + " >/dev/null 2>&1";
    return time([&] {
      if (std::system(cmd.c_str()) != 0) std::fprintf(stderr, "tool failed: %s\n", cmd.c_str());
    });
  };
  row("process: sea-identify LOG -o model.json (linear, auto)", process(csv, ""));
  row("process: ... --friction none (linear)", process(csv, "--friction none"));
  row("process: sea-identify LOG -o model.json (Coulomb 15, auto)", process(csvf, ""));
  std::printf("  (aim, issue 20: the 60 000-sample fit with --friction auto under 1 s whole process)\n");
}

}  // namespace

int main(int argc, char** argv) {
  const std::string what = argc > 1 ? argv[1] : "all";
  if (what == "targets" || what == "all") targets();
  if (what == "table" || what == "all") table();
  if (what == "linear" || what == "all") linear(argc > 2 ? std::max(1, std::atoi(argv[2])) : 30);
  if (what == "speed" || what == "all") speed();
  return 0;
}
