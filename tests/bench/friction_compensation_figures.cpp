// Issue 20's figures for friction in the design: the recommended design (configs/design-recommended.json) on the
// virtual SEA of configs/sim.json (its sensor noise and ADC) with Coulomb friction 0 / 5 / 15 / 30 on the screw,
// designed from the true linear model (no compensation) and from the true model with its friction (compensation on
// with the share of F_c sea-design chooses, design::choose_friction_share; the whole F_c as design_controller alone
// puts it; off; and for 15 also F_c 15 % low and high), each run as `sea-run --port sim` runs it: the link's verified
// upload to the in-process virtual SEA (Session over SimTransport), the d = 200 step at 1 s, 6 s, e from the measured y
// as sea-run computes it, and judged against the prediction sea-design stores in controller.json (median and band of
// design::kPredictionSeeds seeds on the nominal plant, which has the model's friction) by sea-run's rule for
// max|e1| (apps/sea-run/run_summary.hpp: the band widened by its width plus 0.005 on each side).
// max|e1| is in true units: (y - y_nominal) / b0_true (the models here have the true b0, so it is sea-run's e); it
// moves in steps of the ADC's (20 / 4096 / b0 = 0.007), so the table also gives the true state's max|e1| of the same
// loop in-process (design::simulate_loop, the same device code and plant) and, where friction compensation is
// meant to help, the tracking error of a reference step r = 1 at 0.5 s without a load.
// Last, a feed-forward the device does not have: from the nominal loop's velocity instead of the estimate's,
// emulated outside the device (nominal_velocity_ff_max_e), the next step the figures point to.
//   build/ci/tests/bench/friction_compensation_figures [RUN_SEEDS]   (default 5 noise seeds per run)
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>
#include <vector>

#include "sea/base/format.hpp"
#include "sea/design/design.hpp"
#include "sea/design/prediction.hpp"
#include "sea/io/design_config_json.hpp"
#include "sea/io/plant_config_json.hpp"
#include "sea/link/controller_upload.hpp"
#include "sea/link/session.hpp"
#include "sea/link/sim_transport.hpp"
#include "sea/plant/plant.hpp"
#include "sea/sim/virtual_sea.hpp"

namespace {

using namespace sea;

[[noreturn]] void die(const std::string& what) {
  std::fprintf(stderr, "friction_compensation_figures: %s\n", what.c_str());
  std::exit(1);
}

// max|e| of one run through the link (as sea-run --port sim), in true x1 units.
double run_max_e(const device::ControllerParams& p, const plant::PlantConfig& plant, uint64_t seed, double b0_true) {
  link::Session session(std::make_unique<link::SimTransport>(plant, sim::default_device_config(plant), seed));
  if (!session.handshake()) die("handshake failed");
  auto set = link::upload_controller(session, p);
  if (!set) die(set.error().message);
  std::vector<double> r;
  std::vector<double> y;
  bool done = false;
  session.on_run([&](const device::TelemetryRunMsg& m) {
    r.push_back(static_cast<double>(m.r));
    y.push_back(static_cast<double>(m.y));
    done = (m.flags & device::kFlagLast) != 0;
  });
  link::RunRequest req;
  req.reference.duration_s = 6.0f;
  if (!link::start_run(session, *set, req)) die("run refused");
  while (!done) {
    if (!session.poll(0.05)) die("link error");
  }
  const std::vector<double> e = design::measured_error(p, r, y);
  double worst = 0.0;
  for (const double v : e) worst = std::max(worst, std::fabs(v));
  return worst * std::fabs(static_cast<double>(p.c[0])) / std::fabs(b0_true);
}

struct Row {
  double run_median = 0.0, run_worst = 0.0, pred_median = 0.0, pred_low = 0.0, pred_high = 0.0;
  int outside = 0;            // runs outside sea-run's allowed band for max|e1|
  double true_median = 0.0;   // the same loop in-process (simulate_loop), max|x1 - x1_nominal| of the true state
  double track_median = 0.0;  // ... tracking r = 1 (y units) from 0.5 s, no load
};

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

Row evaluate(const design::Design& d, const design::Scenario& stored, const plant::PlantConfig& plant, int seeds,
             double b0_true) {
  const auto plants = design::prediction_plants(d);
  const design::PredictionSpread spread = design::predict_spread(d.params, plants.at(0).config, stored);
  Row row;
  row.pred_median = spread.median.max_abs_e;
  row.pred_low = spread.low.max_abs_e;
  row.pred_high = spread.high.max_abs_e;
  const double m = (row.pred_high - row.pred_low) + 0.005;  // run_summary.hpp: kBandMargin 1 x width + floor
  std::vector<double> runs;
  for (int k = 0; k < seeds; ++k) {
    const double e = run_max_e(d.params, plant, 1000 + static_cast<uint64_t>(k), b0_true);
    runs.push_back(e);
    if (e < row.pred_low - m || e > row.pred_high + m) ++row.outside;
  }
  row.run_median = median(runs);
  row.run_worst = *std::max_element(runs.begin(), runs.end());
  // The true state's error (no sensor noise or ADC in it), the same seeds: what friction does to the mass.
  std::vector<double> true_e;
  std::vector<double> track_e;
  design::Scenario track = stored;
  track.disturbance = {};
  track.reference_amplitude = 1.0;
  track.reference_start_s = 0.5;
  track.duration_s = 3.0;
  for (int k = 0; k < seeds; ++k) {
    design::Scenario sc = stored;
    sc.seed = 1000 + static_cast<uint64_t>(k);
    true_e.push_back(design::trace_metrics(design::simulate_loop(d.params, plant, sc)).max_abs_e);
    track.seed = sc.seed;
    track_e.push_back(design::trace_metrics(design::simulate_loop(d.params, plant, track)).max_abs_e);
  }
  row.true_median = median(true_e);
  row.track_median = median(track_e);
  return row;
}

// Not a device law (yet): the feed-forward from the nominal loop's velocity instead of the estimate's, emulated
// outside the device. The controller is the linear design (no compensation of its own); the plant gets its u plus
// u_f = F_c sign(v_nom) ramp(|v_nom| / band - 1), v_nom = |c0| x2 of the nominal loop x+ = (A_d + B_d K) x + B_d N r
// (NominalLoop, started at the plant's state), and the estimator sees u without u_f as on the device. Under the
// load step (r = 0) v_nom is 0, so it leaves the friction that damps the excursion alone; tracking r, it cancels
// the friction the reference asks the mass to cross, without the estimate's lag. True-state max|e1|.
double nominal_velocity_ff_max_e(const device::ControllerParams& p, const plant::PlantConfig& plant_in,
                                 const design::Scenario& sc, double f_c, double band) {
  plant::PlantConfig cfg = plant_in;
  cfg.disturbance = sc.disturbance;
  cfg.noise_std = sc.noise_std;
  cfg.adc_bits = sc.adc_bits;
  cfg.adc_range = sc.adc_range;
  plant::Plant plant(cfg, sc.seed);
  const double t_s = 1.0 / static_cast<double>(p.sample_rate_hz);
  const auto steps = static_cast<size_t>(std::llround(sc.duration_s / t_s));
  design::NominalLoop nominal(p);
  device::ControllerState st;
  double worst = 0.0;
  for (size_t k = 0; k < steps; ++k) {
    const double r = static_cast<double>(k) * t_s >= sc.reference_start_s - 1e-12 ? sc.reference_amplitude : 0.0;
    const double y = plant.measure();
    const Eigen::Vector2d x = plant.canonical_state();
    if (k == 0) {
      device::controller_reset(p, &st, static_cast<float>(y), 0.0f);
      const std::array<double, 2> x0{x(0), x(1)};
      nominal.start(x0);
    }
    const device::ControllerOutput out = device::controller_step(p, &st, static_cast<float>(r), static_cast<float>(y));
    const auto& xn = nominal.state();
    worst = std::max(worst, std::fabs(x(0) - xn[0]));
    const double v = std::fabs(static_cast<double>(p.c[0])) * xn[1];
    const double u_f = f_c * std::clamp(std::fabs(v) / band - 1.0, 0.0, 1.0) * (v > 0.0 ? 1.0 : -1.0);
    plant.apply(static_cast<double>(out.u) + u_f);
    plant.advance(t_s);
    nominal.advance(r);
  }
  return worst;
}

}  // namespace

int main(int argc, char** argv) {
  const int seeds = argc > 1 ? std::max(1, std::atoi(argv[1])) : 5;
  auto sim = io::read_plant_config(std::string(SEA_SOURCE_DIR) + "/configs/sim.json");
  if (!sim) die(sim.error().message);
  auto cfg = io::read_design_config(std::string(SEA_SOURCE_DIR) + "/configs/design-recommended.json");
  if (!cfg) die(cfg.error().message);
  const lti::TransferFunction g = plant::Plant(*sim).ideal_transfer_function();
  const double b0 = sim->b0();
  // The model's noise as sea-design takes it with --sim-config: the sensor's noise and ADC step.
  design::DesignOptions base = cfg->options;
  base.noise_std = sim->noise_std;
  if (sim->adc_bits > 0) base.adc_step = sim->adc_range / std::ldexp(1.0, sim->adc_bits);
  design::Scenario stored = cfg->scenarios.front();
  stored.full_state = false;
  stored.noise_std = sim->noise_std;
  stored.adc_bits = sim->adc_bits;
  stored.adc_range = sim->adc_range;

  std::printf(
      "recommended design on configs/sim.json's virtual SEA with Coulomb friction F on the screw; d = 200 step at 1 s, "
      "6 s,\ny measured, run through the link as sea-run --port sim (%d noise seeds); max|e1| in true units\n",
      seeds);
  std::printf("  %-4s %-34s %5s %8s %8s %8s %25s %7s %7s %8s %8s\n", "F", "design", "share", "band y/s", "run med",
              "run max", "predicted med (band)", "outside", "x0.056", "true e1", "track e1");
  for (const double f : {0.0, 5.0, 15.0, 30.0}) {
    plant::PlantConfig plant = *sim;
    plant.friction = plant::FrictionLaw::coulomb(f);
    struct Case {
      std::string name;
      design::DesignOptions options;
      bool choose_share;  // as sea-design does (choose_friction_share); false: the whole F_c
    };
    std::vector<Case> designs;
    designs.push_back({"linear model (no compensation)", base, false});
    if (f > 0.0) {
      const std::vector<double> scales = f == 15.0 ? std::vector<double>{1.0, 0.85, 1.15} : std::vector<double>{1.0};
      for (const double s : scales) {
        design::DesignOptions o = base;
        o.friction = plant::FrictionLaw::coulomb(f * s);
        designs.push_back({sea::strf("model F_c %g, compensated", f * s), o, true});
        if (s == 1.0) {
          designs.push_back({sea::strf("model F_c %g, whole F_c compensated", f), o, false});
          design::DesignOptions off = o;
          off.friction_compensation = design::FrictionCompensation::kOff;
          designs.push_back({sea::strf("model F_c %g, compensation off", f), off, false});
        }
      }
    }
    for (const auto& c : designs) {
      auto d = design::design_controller(g, c.options);
      if (!d) die(c.name + ": " + d.error().message);
      // sea-design's choice on its own nominal prediction plant (the model's friction) under the stored scenario.
      if (c.choose_share) design::choose_friction_share(&*d, design::prediction_plants(*d).at(0).config, stored);
      const Row row = evaluate(*d, stored, plant, seeds, b0);
      const double share = d->friction_compensated ? d->friction_share : 0.0;
      std::printf("  %-4g %-34s %5.2f %8.4f %8.4f %8.4f %8.4f (%.4f..%.4f) %5d/%d %7.2f %8.4f %8.4f\n", f,
                  c.name.c_str(), share, d->friction_band, row.run_median, row.run_worst, row.pred_median, row.pred_low,
                  row.pred_high, row.outside, seeds, row.run_median / 0.056, row.true_median, row.track_median);
    }
  }
  // The nominal-velocity feed-forward (emulated, above), the linear design, band 0.001 y/s, F_c of the model 1x
  // and +-15 %.
  std::printf(
      "\nfeed-forward from the NOMINAL loop's velocity (host emulation, not on the device): true-state max|e1|\n");
  std::printf("  %-4s %-10s %8s %8s\n", "F", "model F_c", "true e1", "track e1");
  auto linear = design::design_controller(g, base);
  if (!linear) die(linear.error().message);
  design::Scenario track = stored;
  track.disturbance = {};
  track.reference_amplitude = 1.0;
  track.reference_start_s = 0.5;
  track.duration_s = 3.0;
  for (const double f : {15.0, 30.0}) {
    plant::PlantConfig plant = *sim;
    plant.friction = plant::FrictionLaw::coulomb(f);
    for (const double s : {0.85, 1.0, 1.15}) {
      std::vector<double> load_e;
      std::vector<double> track_e;
      for (int k = 0; k < seeds; ++k) {
        design::Scenario sc = stored;
        sc.seed = 1000 + static_cast<uint64_t>(k);
        track.seed = sc.seed;
        load_e.push_back(nominal_velocity_ff_max_e(linear->params, plant, sc, s * f, 0.001));
        track_e.push_back(nominal_velocity_ff_max_e(linear->params, plant, track, s * f, 0.001));
      }
      std::printf("  %-4g %-10g %8.4f %8.4f\n", f, s * f, median(load_e), median(track_e));
    }
  }
  return 0;
}
