// sea-design: from model.json (or --num/--den) and configs/design.json to controller.json.
// Designs the paper's ISMC + DOB controller (or the variant the flags ask for), prints the design report and a
// closed-loop prediction table that runs the device's own controller code against the simulated plant (state
// feedback alone, ISMC per law, DOB alone, ISMC+DOB per law; nominal and perturbed plants), and writes
// controller.json (-o, whole or not at all) and plots (--plot-dir). Also: the selected design's margins on the plants
// that are not the model, and with --front the trade-off front of each design family (front.hpp).
// Exit codes: 0 ok, 2 bad usage, 3 bad input file, config or design request (one line naming what and where),
// 6 a model input delay the loop does not tolerate (design.hpp: kMaxDesignDelaySamples, the delayed loop, the
// prediction with the delay).
//
// main reads as the three steps: options from the flags (flags.cpp, over the config), the design, the report.
#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <expected>
#include <iostream>
#include <optional>
#include <string>
#include <vector>

#include "common/exit_codes.hpp"
#include "common/failure.hpp"
#include "common/tool.hpp"
#include "flags.hpp"
#include "plots.hpp"
#include "report.hpp"
#include "sea/design/design.hpp"
#include "sea/design/front.hpp"
#include "sea/design/prediction.hpp"
#include "sea/design/tune.hpp"
#include "sea/io/atomic_file.hpp"
#include "sea/io/controller_json.hpp"
#include "sea/io/design_config_json.hpp"
#include "sea/io/model_json.hpp"
#include "sea/io/plant_config_json.hpp"
#include "sea/lti/strf.hpp"
#include "sea/lti/transfer_function.hpp"
#include "sea/version.hpp"

namespace {

using namespace sea;
using apps::Failure;
using apps::kExitUsage;

const apps::Tool kTool("sea-design");

// The plant to design for: MODEL.json, or --num/--den.
struct ModelInput {
  io::ModelDocument doc;
  std::string bytes;  // the file as read (its hash goes into controller.json)
  std::string label;  // what messages call it
  lti::TransferFunction g;
};

std::expected<ModelInput, Failure> load_model(const design_app::DesignFlags& f) {
  ModelInput m;
  if (!f.model_path.empty()) {
    if (!f.num.empty() || !f.den.empty()) {
      return std::unexpected(Failure{"give MODEL.json or --num/--den, not both", kExitUsage});
    }
    auto doc = io::read_model(f.model_path);
    if (!doc) return std::unexpected(apps::failure(doc.error()));
    m.doc = *doc;
    if (auto bytes = io::read_file(f.model_path)) m.bytes = *bytes;
    m.label = f.model_path;
  } else {
    if (f.num.empty() || f.den.empty()) {
      return std::unexpected(
          Failure{"no model (usage: sea-design MODEL.json -o controller.json, or --num B --den 1,A1,A0)", kExitUsage});
    }
    m.doc.num = f.num;
    m.doc.den = f.den;
    m.label = "--num/--den";
  }
  auto g = lti::make_transfer_function(m.doc.num, m.doc.den);
  if (!g) return std::unexpected(apps::failure(g.error(), m.label + ": "));
  m.g = *g;
  return m;
}

// Parameter uncertainty for the perturbed plants: model.json's standard deviations, else the configured
// relative one.
void add_parameter_sigmas(const ModelInput& m, const io::DesignConfig& cfg, design::DesignOptions& o) {
  if (o.noise_std == 0.0) o.noise_std = m.doc.noise_std;
  for (const auto& p : m.doc.parameters) {
    if (p.std > 0.0) o.sigmas.push_back({p.name, p.std});
  }
  if (o.sigmas.empty() && cfg.default_relative_sigma > 0.0) {
    const lti::TransferFunction gn = m.g.normalized();
    for (Eigen::Index i = 0; i < gn.num.size(); ++i) {
      o.sigmas.push_back(
          {"b" + std::to_string(gn.num.size() - 1 - i), cfg.default_relative_sigma * std::fabs(gn.num(i))});
    }
    for (Eigen::Index i = 1; i < gn.den.size(); ++i) {
      o.sigmas.push_back(
          {"a" + std::to_string(gn.den.size() - 1 - i), cfg.default_relative_sigma * std::fabs(gn.den(i))});
    }
  }
}

// What the model's input delay costs the selected design (the device does not compensate it): the nominal
// prediction with and without it, y measured; a warning when it more than doubles max|e1|.
void report_delay_cost(const design::Design& d, const design::PlantCase& nominal, const design::Scenario& stored) {
  if (!(d.options.input_delay_s > 0.0)) return;
  plant::PlantConfig undelayed = nominal.config;
  undelayed.input_delay_s = 0.0;
  const double with = design::trace_metrics(design::simulate_loop(d.params, nominal.config, stored)).max_abs_e;
  const double without = design::trace_metrics(design::simulate_loop(d.params, undelayed, stored)).max_abs_e;
  std::cout << sea::strf(
      "\nInput delay %g s: the selected design's predicted max|e1| is %.4g with it, %.4g without it "
      "(nominal plant, %s)\n",
      d.options.input_delay_s, with, without, stored.name.c_str());
  if (with > 2.0 * without) {
    kTool.warn(
        sea::strf("the model's input delay of %g s more than doubles the predicted max|e1| (%.4g -> %.4g): the "
                  "device does not compensate it; slower poles or a slower estimator tolerate it better",
                  d.options.input_delay_s, without, with));
  }
}

// --tune: NLopt over the Q cutoff and the D_max floor, or for the Kalman ESO over its disturbance intensity and
// the fixed D; prints the knobs before/after and the tuned design.
std::expected<void, Failure> tune(const ModelInput& m, const io::DesignConfig& cfg,
                                  const std::vector<design::PlantCase>& plants, const design::Scenario& stored,
                                  design::DesignOptions& o, design::Design& d) {
  const design::TuneOptions& t = cfg.tune;
  const auto t0 = std::chrono::steady_clock::now();
  auto tuned = design::tune_design(m.g, o, plants, stored, t);
  if (!tuned) return std::unexpected(apps::failure(tuned.error()));
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::cout << "\nTune (NLopt, " << tuned->evaluations << " evaluations in " << sea::strf("%.1f", secs)
            << " s; cost = sum of max|e1| + " << t.chatter_weight << " HF rms u over " << plants.size() << " plants, "
            << stored.name;
  if (tuned->eso) {
    std::cout << sea::strf(
        ", mean of %d noise seeds; knobs: ESO disturbance intensity %g..%g u^2/s (log), fixed D "
        "%g..%g; every plant bounded, unsaturated and within %gx the nominal's max|e1|; a %dx%d grid "
        "then BOBYQA):\n",
        std::max(1, t.eso_seeds), t.eso_intensity_min, t.eso_intensity_max, t.eso_d_min, t.eso_d_max, t.eso_spread,
        t.eso_grid, t.eso_grid);
    std::cout << sea::strf(
        "  before: intensity %.4g u^2/s, D %.4g -> cost %.5g\n  after:  intensity %.4g u^2/s, D %.4g -> cost %.5g\n",
        tuned->before_intensity, tuned->before_d, tuned->before_cost, tuned->intensity, tuned->d, tuned->cost);
  } else {
    std::cout << "; knobs: Q cutoff and D_max floor):\n";
    std::cout << sea::strf(
        "  before: Q %.4g Hz, floor %.4g -> cost %.5g\n  after:  Q %.4g Hz, floor %.4g -> cost %.5g\n",
        tuned->before_q_hz, tuned->before_floor, tuned->before_cost, tuned->q_hz, tuned->floor, tuned->cost);
  }
  o = tuned->design.options;
  d = tuned->design;
  std::cout << "\nTuned design:\n" << design_app::design_report(d);
  return {};
}

// The prediction stored in controller.json: the selected controller, y measured, on the nominal plant (with the
// model's input delay), over design::kPredictionSeeds noise seeds: per metric the median and the band min..max, e
// from the measured y as sea-run computes it (prediction.hpp). Prints it, with the time it took.
void store_prediction(const design::Design& d, const io::DesignConfig& cfg,
                      const std::vector<design::PlantCase>& plants, const design::Scenario& stored,
                      io::ControllerDocument& doc) {
  const auto t0 = std::chrono::steady_clock::now();
  const design::PredictionSpread spread = design::predict_spread(d.params, plants[0].config, stored);
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  design::Scenario fs = stored;
  fs.full_state = true;
  fs.noise_std = cfg.scenarios.front().noise_std;
  doc.has_prediction = true;
  auto& p = doc.predicted;
  p.scenario = stored.name;
  p.duration_s = stored.duration_s;
  const auto kind = stored.disturbance.kind;
  p.disturbance = kind == plant::DisturbanceKind::kNone   ? "none"
                  : kind == plant::DisturbanceKind::kStep ? "step"
                  : kind == plant::DisturbanceKind::kSine ? "sine"
                                                          : "random";
  p.disturbance_amplitude = stored.disturbance.amplitude;
  p.disturbance_start_s = stored.disturbance.start_s;
  p.disturbance_frequency_hz = stored.disturbance.frequency_hz;
  p.reference_amplitude = stored.reference_amplitude;
  p.reference_start_s = stored.reference_start_s;
  p.plant = "nominal";
  p.measurement = "y";
  p.input_delay_s = d.options.input_delay_s;
  p.e_from = "measured y";
  p.metrics = spread.median;
  p.seeds = spread.seeds;
  p.first_seed = static_cast<int>(spread.first_seed);
  p.low = spread.low;
  p.high = spread.high;
  p.mean_d_e = spread.mean_d_e_median;
  p.mean_d_e_low = spread.mean_d_e_low;
  p.mean_d_e_high = spread.mean_d_e_high;
  p.mean_d_e_steady = spread.mean_d_e_steady_median;
  p.full_state_metrics = design::trace_metrics(design::simulate_loop(d.params, plants[0].config, fs));
  std::cout << "\nStored prediction (controller.json; the selected controller, " << design_app::scenario_title(stored)
            << ", nominal plant"
            << (p.input_delay_s > 0.0 ? sea::strf(" with the input delay %g s", p.input_delay_s) : "")
            << "; e from the measured y, as sea-run computes it; " << spread.seeds << " noise seeds "
            << spread.first_seed << ".." << spread.first_seed + static_cast<uint64_t>(spread.seeds) - 1 << " in "
            << sea::strf("%.2f", secs) << " s):\n";
  std::cout << sea::strf("  %-18s %14s   %s\n", "metric", "median", "band (min..max)");
  const auto names = design::metric_names();
  const auto med = design::metric_values(spread.median);
  const auto lo = design::metric_values(spread.low);
  const auto hi = design::metric_values(spread.high);
  for (size_t i = 0; i < names.size(); ++i) {
    std::cout << sea::strf("  %-18s %14.6g   %.6g..%.6g\n", names[i].c_str(), med[i], lo[i], hi[i]);
  }
  std::cout << sea::strf("  %-18s %14.6g   %.6g..%.6g\n", "mean_d_e", spread.mean_d_e_median, spread.mean_d_e_low,
                         spread.mean_d_e_high);
}

// The implicit family's D floor when the selected design has none: a round value near what
// `--tune --switching implicit` chooses for the paper's model (57, configs/design-recommended.json's d_floor).
constexpr double kImplicitFamilyFloor = 60.0;
// The Q cutoffs each family is swept over (log-spaced).
constexpr double kFrontQMinHz = 0.5;
constexpr double kFrontQMaxHz = 30.0;
constexpr int kFrontPoints = 16;
// The Kalman ESO families' disturbance-rate intensities (u^2/s, log-spaced; the recommended design's is 10).
constexpr double kFrontEsoMin = 0.1;
constexpr double kFrontEsoMax = 1e5;

// --front: every family over its knob on the stored scenario, the axes on the nominal plant (the Kalman ESO
// points also judged on every prediction plant, front.hpp); the table, and the plot with --plot-dir.
void front(const ModelInput& m, const design::Design& d, const std::vector<design::PlantCase>& plants,
           const design::Scenario& stored, const std::string& plot_dir) {
  const auto t0 = std::chrono::steady_clock::now();
  const design::DesignOptions& base = d.options;
  const auto qs = design::log_spaced(kFrontQMinHz, std::min(kFrontQMaxHz, 0.0999 * base.sample_rate_hz), kFrontPoints);
  const bool implicit_floor = base.switching == device::Switching::kImplicit && base.d_floor > 0.0;
  // One entry per family: a DesignOptions base and one swept knob (front.hpp).
  std::vector<design::FrontFamily> families{
      design::paper_family(base, qs),
      design::implicit_family(base, implicit_floor ? base.d_floor : kImplicitFamilyFloor, qs),
      design::eso_family(base, true, design::log_spaced(kFrontEsoMin, kFrontEsoMax, kFrontPoints)),
      design::eso_family(base, false, design::log_spaced(kFrontEsoMin, kFrontEsoMax, kFrontPoints))};
  const design::Front f = design::compute_front(m.g, families, plants, stored);
  design::FrontPoint paper;
  const auto& pf = f.families.front();
  const double paper_q_hz = design::DesignOptions{}.q_cutoff_hz;
  if (auto pd = design::design_controller(m.g, pf.apply(pf.base, paper_q_hz))) {
    paper = design::evaluate_design(*pd, plants, stored);
  } else {
    paper.error = pd.error().message;
  }
  paper.value = paper_q_hz;
  const design::FrontPoint selected = design::evaluate_design(d, plants, stored);
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::cout << "\nFront (" << design_app::scenario_title(stored) << "; " << plants.front().name
            << " plant, ESO points on all " << plants.size() << " prediction plants; " << f.points.size() + 2
            << " designs in " << sea::strf("%.2f", secs) << " s):\n"
            << design_app::front_table_text(f, paper, selected);
  if (plot_dir.empty()) return;
  const auto pr = design_app::write_front_plot(plot_dir, f, paper, selected, design_app::scenario_title(stored));
  if (!pr.ok) kTool.warn(pr.message);
}

int run(const design_app::DesignFlags& flags) {
  // ---- options: the model, the config, the flags over it ----------------------------------------------
  auto model = load_model(flags);
  if (!model) return kTool.fail(model.error());
  io::DesignConfig cfg = io::default_design_config();
  if (!flags.config_path.empty()) {
    auto c = io::read_design_config(flags.config_path);
    if (!c) return kTool.fail(apps::failure(c.error()));
    cfg = *c;
  }
  design::DesignOptions& o = cfg.options;
  if (auto r = design_app::apply_flags(flags, o); !r) return kTool.fail(r.error());
  // A -o the output-file policy refuses (a directory, a read-only file, a missing directory) is reported before
  // the design and its simulations, not after them.
  if (!flags.output_path.empty()) {
    if (auto target = io::resolve_output(flags.output_path); !target) {
      return kTool.fail(apps::failure(target.error()));
    }
  }
  add_parameter_sigmas(*model, cfg, o);
  std::optional<io::SimConfig> sim;
  if (!flags.sim_config_path.empty()) {
    auto read = io::read_sim_config(flags.sim_config_path);
    if (!read) return kTool.fail(apps::failure(read.error()));
    sim = *read;
    // A model without a noise figure (--num/--den, a hand-written model.json): the design takes the sim's sensor,
    // its noise and its ADC step (step^2 / 12 adds to the measurement variance).
    if (o.noise_std == 0.0 && o.adc_step == 0.0) {
      o.noise_std = sim->plant.noise_std;
      if (sim->plant.adc_bits > 0) o.adc_step = sim->plant.adc_range / std::ldexp(1.0, sim->plant.adc_bits);
    }
  }

  o.input_delay_s = model->doc.input_delay_s;

  // ---- the design and its prediction -----------------------------------------------------------------
  auto d = design::design_controller(model->g, o);
  if (!d) return kTool.fail(apps::failure(d.error(), model->label + ": "));

  std::cout << "sea-design " << sea::kVersion << ": " << model->label << "\n\n";
  std::cout << design_app::design_report(*d);

  std::vector<design::PlantCase> plants = design::prediction_plants(*d);
  if (!cfg.perturbed_plants && plants.size() > 1) plants.resize(1);
  if (plants.empty()) {
    kTool.warn("the prediction needs a 2nd-order model without zeros (the simulated SEA's form); skipped");
  }
  design::Scenario stored = cfg.scenarios.front();
  stored.full_state = false;
  stored.noise_std = std::max(stored.noise_std, model->doc.noise_std);
  if (sim) {
    // The sim's sensor noise and ADC (model.json's noise_std already holds the quantization). Not its
    // one_sample_delay: the prediction plants keep the model's timing, and the "+1 sample delay" plant is that case.
    stored.noise_std = sim->plant.noise_std;
    stored.adc_bits = sim->plant.adc_bits;
    stored.adc_range = sim->plant.adc_range;
  }
  if (!plants.empty()) {
    if (auto r = design::check_delay_tolerated(*d, plants[0], stored); !r) {
      return kTool.fail(apps::failure(r.error(), model->label + ": "));
    }
    report_delay_cost(*d, plants[0], stored);
  }
  if (flags.tune && !plants.empty()) {
    if (auto r = tune(*model, cfg, plants, stored, o, *d); !r) return kTool.fail(r.error());
  }

  // ---- report: prediction tables, warnings, plots, controller.json -----------------------------------
  for (const auto& sc : cfg.scenarios) {
    if (plants.empty()) break;
    std::cout << "\nPrediction (" << design_app::scenario_title(sc) << "; e1 = x1 - nominal x1):\n";
    std::cout << design_app::prediction_table_text(design::prediction_table(*d, plants, sc));
  }
  if (plants.size() > 1) {
    std::cout << "\nSelected design on every prediction plant: the nominal, the +-k sigma corners and the plants "
                 "that are not the model ("
              << design_app::scenario_title(stored) << "; 1-|dQ|pk: robust-stability margin of Q on that plant):\n"
              << design_app::plant_margins_text(design::plant_margins(*d, plants, stored));
  }
  if (flags.front && !plants.empty()) front(*model, *d, plants, stored, flags.plot_dir);
  for (const auto& w : d->warnings) kTool.warn(w);

  if (!flags.plot_dir.empty() && !plants.empty()) {
    std::vector<std::pair<std::string, design::Trace>> plot_traces;
    for (const auto& v : design::comparison_variants(*d)) {
      plot_traces.emplace_back(
          v.name, design::simulate_loop(design::variant_params(*d, v), plants[0].config, cfg.scenarios.front()));
    }
    plot_traces.emplace_back("selected, y measured", design::simulate_loop(d->params, plants[0].config, stored));
    const auto pr = design_app::write_plots(flags.plot_dir, *d, plot_traces);
    if (!pr.ok) {
      kTool.warn(pr.message);
    } else {
      std::cout << "\nPlots: " << pr.files.size() << " PNG files in " << flags.plot_dir << "\n";
    }
  }

  if (!flags.output_path.empty()) {
    io::ControllerDocument doc = io::make_controller_document(*d, cfg.watchdog_ms);
    doc.tool_version = sea::kVersion;
    doc.model_file = flags.model_path;
    doc.model_fnv1a64 = model->bytes.empty() ? "" : io::fnv1a64_hex(model->bytes);
    if (!plants.empty()) store_prediction(*d, cfg, plants, stored, doc);
    if (auto w = io::write_controller(doc, flags.output_path); !w) return kTool.fail(apps::failure(w.error()));
    std::cout << "\nWrote " << flags.output_path << "\n";
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  return kTool.guard([&] {
    CLI::App app{
        "Design the ISMC + DOB force controller of an SEA from its model and predict the closed loop.\n"
        "Prints K, poles, observer, Z dynamics, D_max policy, Q(s) with its robust-stability and noise\n"
        "margins, the discrete device coefficients and a prediction table; writes controller.json."};
    sea::design_app::DesignFlags flags;
    sea::design_app::add_design_flags(app, flags);
    kTool.add_version_flag(app);
    if (const auto code = kTool.parse(app, argc, argv)) return *code;
    return run(flags);
  });
}
