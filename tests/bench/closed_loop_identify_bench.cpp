// Monte Carlo check of identification under feedback (issue 21): logs of the recommended design
// (configs/design-recommended.json, designed for the paper plant with the noise_std 0.0025 that
// data/chirp_paper.csv gives) running on the virtual SEA in-process, exactly as `sea-run --port sim` does
// (Session over SimTransport, verified upload, every telemetry frame), with sensor noise 0.02 on y (12-bit ADC
// of span 20) and a random load of std 20 held 10 ms at the plant input. Each log is fitted by identify() with
// the default options, as sea-identify does: closed loop auto (the log's r varies, so the two-stage method, its
// start refined by the direct prediction-error method with an AR(1) load, closed_loop_pem.hpp), again with the
// load's exact model (closed_loop.load_hold_samples = 10: the load held 10 ms; the exact likelihood, so that row's
// mean sigma is the Cramer-Rao bound of the experiment and its RMSE/sigma near 1 says the bound is reached), with
// closed_loop.refine = false (the two-stage fit alone) and with closed_loop.mode = kNo (the open-loop method on the
// same log). SEA_BENCH_VERBOSE=1 prints each run's errors, method and refinement line. References:
//   square     square 0.5 at 0.5 Hz (the case),
//   chirp      chirp 0.5 from 0.5 to 5 Hz in 4 s, repeated (sea-run --reference chirp:0.5,0.5,5,4),
//   chirp-low  a re-identification chirp that starts lower (chirp_low(); SEA_BENCH_CHIRP_LOW=f0,f1,T to try
//              another): a0 (the DC gain's denominator) is set by the frequencies below G's slow pole (0.42 Hz),
//              which the 0.5 Hz start never visits,
//   steps      a table reference of 32 random levels (uniform in +-0.5) held for random times (0.5..3.2 s), the
//              64 points the device holds (not periodic: the method must not depend on the reference's kind).
// For b0, a1, a0 it prints the mean relative error (bias), the RMSE relative to the truth, the mean reported
// relative 1-sigma, RMSE over that mean sigma (near 1: the sigma is honest; below: conservative), and the share of
// runs whose truth lies within theta_hat +- the reported sigma (aim 60-76 %).
// Run: build/<dir>/tests/bench/closed_loop_identify_bench [runs=30] [square|chirp|chirp-low|steps|all]
// [duration_s=60] [first_seed=1] (run r uses seed r + first_seed). 30 seeds scatter: the default rows' RMSE is
// 3.5 % on seeds 1-30 and 5.8 % on seeds 31-90 (square, 60 s), about their mean sigma over all 90.
#include <Eigen/Dense>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "sea/design/design.hpp"
#include "sea/identify/identify.hpp"
#include "sea/io/design_config_json.hpp"
#include "sea/link/controller_upload.hpp"
#include "sea/link/session.hpp"
#include "sea/link/sim_transport.hpp"
#include "sea/plant/plant_config.hpp"
#include "sea/sim/virtual_sea.hpp"
#include "support/paper.hpp"

namespace paper = sea::test::paper;

namespace {

constexpr double kLoadHoldS = 0.01;  // the random load's hold

struct Log {
  sea::identify::Signals signals;
  bool ok = false;
};

// The random staircase of the `steps` case: 32 levels, each a pair of points 1 ms apart.
sea::device::ReferenceTable random_steps(unsigned seed, double duration_s) {
  std::mt19937 rng(seed * 7919u + 17u);
  std::uniform_real_distribution<double> level(-0.5, 0.5);
  std::uniform_real_distribution<double> hold(0.5, 3.2);
  sea::device::ReferenceTable table{};
  double t = 0.0, r = level(rng);
  table.points[0] = {0.0f, static_cast<float>(r)};
  std::size_t k = 1;
  while (k + 1 < sea::device::kMaxReferencePoints) {
    t += hold(rng);
    if (t >= duration_s) break;
    table.points[k++] = {static_cast<float>(t), static_cast<float>(r)};
    r = level(rng);
    table.points[k++] = {static_cast<float>(t + 1e-3), static_cast<float>(r)};
  }
  table.count = static_cast<uint8_t>(k);
  return table;
}

enum class Kind { kSquare, kSteps, kChirp, kChirpLow };

// The chirp-low case's sweep, sea-run --reference chirp:0.5,0.05,3,20 (SEA_BENCH_CHIRP_LOW=f0,f1,T overrides it): a0
// is the information below G's slow pole (2.64 rad/s, 0.42 Hz), where the 0.5 Hz start never goes; from 0.05 Hz a
// 20 s sweep spends 2.5 s of each sweep below it, and up to 3 Hz it still passes the fast pole (18.9 rad/s) for b0
// and a1. Tried on 10 seeds (mean sigma of a0, AR(1)): 0.1-5 Hz in 20 s 4.0 %, 0.2-5 Hz in 10 s 4.2 %, 0.05-5 Hz in
// 30 s 4.0 % (but RMSE 9-10 % for all three), 0.05-2 Hz in 20 s 4.0 % (b0, a1 4.6, 4.8 %), 0.05-3 Hz in 20 s 3.5 %.
struct Sweep {
  float f0_hz = 0.05f, f1_hz = 3.0f, sweep_s = 20.0f;
};
Sweep chirp_low() {
  Sweep s;
  if (const char* env = std::getenv("SEA_BENCH_CHIRP_LOW")) {
    if (std::sscanf(env, "%f,%f,%f", &s.f0_hz, &s.f1_hz, &s.sweep_s) != 3) s = Sweep{};
  }
  return s;
}

Log record(const sea::device::ControllerParams& params, Kind kind, unsigned seed, double duration_s) {
  const bool steps = kind == Kind::kSteps;
  sea::plant::PlantConfig plant = sea::plant::PlantConfig::paper();
  plant.noise_std = 0.02;
  plant.adc_bits = 12;
  plant.adc_range = 20.0;
  plant.disturbance.kind = sea::plant::DisturbanceKind::kRandom;
  plant.disturbance.amplitude = 20.0;
  plant.disturbance.hold_s = kLoadHoldS;
  Log log;
  sea::link::Session session(
      std::make_unique<sea::link::SimTransport>(plant, sea::sim::default_device_config(plant), seed));
  if (!session.handshake()) return log;
  auto set = sea::link::upload_controller(session, params);
  if (!set) return log;
  sea::link::RunRequest req;
  req.reference.duration_s = static_cast<float>(duration_s);
  if (steps) {
    const sea::device::ReferenceTable table = random_steps(seed, duration_s);
    if (!sea::link::upload_reference_table(session, table)) return log;
    req.reference.kind = sea::device::ReferenceKind::kTable;
  } else if (kind == Kind::kChirpLow) {
    const Sweep sw = chirp_low();
    req.reference.kind = sea::device::ReferenceKind::kChirp;
    req.reference.amplitude = 0.5f;
    req.reference.frequency_hz = sw.f0_hz;
    req.reference.frequency_end_hz = sw.f1_hz;
    req.reference.sweep_s = sw.sweep_s;
  } else if (kind == Kind::kChirp) {
    req.reference.kind = sea::device::ReferenceKind::kChirp;
    req.reference.amplitude = 0.5f;
    req.reference.frequency_hz = 0.5f;
    req.reference.frequency_end_hz = 5.0f;
    req.reference.sweep_s = 4.0f;
  } else {
    req.reference.kind = sea::device::ReferenceKind::kSquare;
    req.reference.amplitude = 0.5f;
    req.reference.frequency_hz = 0.5f;
  }
  bool done = false;
  auto& s = log.signals;
  session.on_run([&](const sea::device::TelemetryRunMsg& m) {
    s.t.push_back(1e-6 * m.t_us);
    s.r.push_back(m.r);
    s.u.push_back(m.u);
    s.y.push_back(m.y);
    done = (m.flags & sea::device::kFlagLast) != 0;
  });
  if (!sea::link::start_run(session, *set, req)) return log;
  while (!done) {
    if (!session.poll(0.05)) return log;
  }
  log.ok = true;
  return log;
}

struct Stats {
  std::vector<Eigen::Vector3d> rel_err, rel_std;
  int failed = 0;
};

void add(Stats* st, const sea::identify::IdentifyResult& r, const Eigen::Vector3d& truth) {
  Eigen::Vector3d e, sd;
  for (int i = 0; i < 3; ++i) {
    e(i) = (r.fit.theta(i) - truth(i)) / truth(i);
    sd(i) = r.fit.std(i) / truth(i);
  }
  st->rel_err.push_back(e);
  st->rel_std.push_back(sd);
}

void print(const char* what, const Stats& st) {
  const char* names[] = {"b0", "a1", "a0"};
  const double n = static_cast<double>(st.rel_err.size());
  std::printf("  %-26s %-4s %9s %9s %10s %10s %10s   (%zu fits, %d failed)\n", what, "", "bias %", "RMSE %",
              "mean 1s %", "RMSE/1s", "in 1 sigma", st.rel_err.size(), st.failed);
  for (int i = 0; i < 3; ++i) {
    double bias = 0, ms = 0, sd = 0, in = 0;
    for (std::size_t k = 0; k < st.rel_err.size(); ++k) {
      bias += st.rel_err[k](i);
      ms += st.rel_err[k](i) * st.rel_err[k](i);
      sd += st.rel_std[k](i);
      in += std::abs(st.rel_err[k](i)) <= st.rel_std[k](i) ? 1.0 : 0.0;
    }
    std::printf("  %-26s %-4s %9.2f %9.2f %10.2f %10.2f %9.0f%%\n", "", names[i], 100 * bias / n,
                100 * std::sqrt(ms / n), 100 * sd / n, std::sqrt(ms / n) / (sd / n), 100 * in / n);
  }
}

}  // namespace

int main(int argc, char** argv) {
  const int runs = argc > 1 ? std::atoi(argv[1]) : 30;
  const std::string which = argc > 2 ? argv[2] : "all";
  const double duration_s = argc > 3 ? std::atof(argv[3]) : 60.0;
  const int first_seed = argc > 4 ? std::atoi(argv[4]) : 1;
  auto cfg = sea::io::read_design_config(std::string(SEA_SOURCE_DIR) + "/configs/design-recommended.json");
  if (!cfg) {
    std::fprintf(stderr, "%s\n", cfg.error().message.c_str());
    return 1;
  }
  cfg->options.noise_std = 0.0025;  // what sea-identify gives for data/chirp_paper.csv
  sea::lti::TransferFunction g;
  g.num = Eigen::VectorXd::Constant(1, paper::kB0);
  g.den = Eigen::Vector3d(1.0, paper::kA1, paper::kA0);
  auto design = sea::design::design_controller(g, cfg->options);
  if (!design) {
    std::fprintf(stderr, "design: %s\n", design.error().message.c_str());
    return 1;
  }
  const Eigen::Vector3d truth(paper::kB0, paper::kA1, paper::kA0);
  std::printf(
      "closed-loop identification, %d runs of %.0f s, recommended design on the virtual SEA (noise 0.02, "
      "random load std 20 held 10 ms)\n",
      runs, duration_s);
  for (const Kind kind : {Kind::kSquare, Kind::kChirp, Kind::kChirpLow, Kind::kSteps}) {
    const char* kind_name = kind == Kind::kSquare     ? "square"
                            : kind == Kind::kChirp    ? "chirp"
                            : kind == Kind::kChirpLow ? "chirp-low"
                                                      : "steps";
    if (which != "all" && which != kind_name) continue;
    Stats closed, exact, two_stage, open;
    double wall = 0.0;
    for (int k = 0; k < runs; ++k) {
      const unsigned seed = static_cast<unsigned>(k + first_seed);
      Log log = record(design->params, kind, seed, duration_s);
      if (!log.ok) {
        ++closed.failed;
        ++exact.failed;
        ++two_stage.failed;
        ++open.failed;
        continue;
      }
      const auto t0 = std::chrono::steady_clock::now();
      sea::identify::IdentifyOptions o;
      auto c = sea::identify::identify(log.signals, nullptr, o);
      wall += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      if (c) {
        add(&closed, *c, truth);
        if (std::getenv("SEA_BENCH_VERBOSE") != nullptr) {
          std::printf("  seed %2u: b0 %+6.2f %% a1 %+6.2f %% a0 %+6.2f %% (1s %5.2f %%) %s\n            %s\n", seed,
                      100 * closed.rel_err.back()(0), 100 * closed.rel_err.back()(1), 100 * closed.rel_err.back()(2),
                      100 * closed.rel_std.back()(0), c->fit.method.c_str(), c->closed_loop.refinement.c_str());
          for (const auto& w : c->warnings) std::printf("            warning: %s\n", w.c_str());
        }
      } else {
        ++closed.failed;
      }
      // The same refinement with the load's true model (held over hold_s): the exact likelihood, so its mean
      // sigma is the Cramer-Rao bound of this experiment (and its RMSE shows whether it is reached).
      {
        sea::identify::IdentifyOptions ox;
        const double dt = log.signals.t.size() > 1 ? log.signals.t[1] - log.signals.t[0] : 1e-3;
        ox.closed_loop.load_hold_samples = static_cast<int>(std::lround(kLoadHoldS / dt));
        if (auto x = sea::identify::identify(log.signals, nullptr, ox)) {
          add(&exact, *x, truth);
        } else {
          ++exact.failed;
        }
      }
      o.closed_loop.refine = false;
      if (auto ts = sea::identify::identify(log.signals, nullptr, o)) {
        add(&two_stage, *ts, truth);
      } else {
        ++two_stage.failed;
      }
      o.closed_loop.mode = sea::identify::ClosedLoop::kNo;
      auto op = sea::identify::identify(log.signals, nullptr, o);
      if (op) {
        add(&open, *op, truth);
      } else {
        ++open.failed;
      }
    }
    const Sweep low = chirp_low();
    char low_name[96];
    std::snprintf(low_name, sizeof low_name, "chirp-low: chirp 0.5 from %.2f to %.1f Hz in %.0f s, repeated",
                  static_cast<double>(low.f0_hz), static_cast<double>(low.f1_hz), static_cast<double>(low.sweep_s));
    std::printf("\n%s reference (%.2f s per closed-loop fit)\n",
                kind == Kind::kSteps      ? "steps (random table)"
                : kind == Kind::kChirp    ? "chirp 0.5 from 0.5 to 5 Hz in 4 s, repeated"
                : kind == Kind::kChirpLow ? low_name
                                          : "square 0.5 at 0.5 Hz",
                wall / std::max(1, runs));
    print("closed loop (default)", closed);
    print("exact load model (CRB)", exact);
    print("two-stage alone (no PEM)", two_stage);
    print("open-loop method, same logs", open);
  }
  return 0;
}
