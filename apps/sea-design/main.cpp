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
#include "design_request.hpp"
#include "flags.hpp"
#include "plots.hpp"
#include "report.hpp"
#include "sea/base/format.hpp"
#include "sea/design/design.hpp"
#include "sea/design/front.hpp"
#include "sea/design/prediction.hpp"
#include "sea/design/tune.hpp"
#include "sea/io/controller_json.hpp"
#include "sea/io/design_config_json.hpp"
#include "sea/version.hpp"

namespace {

using namespace sea;
using apps::Failure;

const apps::Tool kTool("sea-design");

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

// The prediction stored in controller.json (design_request.cpp controller_document: the median and band over the
// noise seeds), printed with the time it took.
void print_stored_prediction(const io::PredictedRun& p, const design::Scenario& stored, double secs) {
  std::cout << "\nStored prediction (controller.json; the selected controller, " << design_app::scenario_title(stored)
            << ", nominal plant"
            << (p.input_delay_s > 0.0 ? sea::strf(" with the input delay %g s", p.input_delay_s) : "")
            << "; e from the measured y, as sea-run computes it; " << p.seeds << " noise seeds " << p.first_seed << ".."
            << p.first_seed + p.seeds - 1 << " in " << sea::strf("%.2f", secs) << " s):\n";
  std::cout << sea::strf("  %-18s %14s   %s\n", "metric", "median", "band (min..max)");
  const auto names = design::metric_names();
  const auto med = design::metric_values(p.metrics);
  const auto lo = design::metric_values(p.low);
  const auto hi = design::metric_values(p.high);
  for (size_t i = 0; i < names.size(); ++i) {
    std::cout << sea::strf("  %-18s %14.6g   %.6g..%.6g\n", names[i].c_str(), med[i], lo[i], hi[i]);
  }
  std::cout << sea::strf("  %-18s %14.6g   %.6g..%.6g\n", "mean_d_e", p.mean_d_e, p.mean_d_e_low, p.mean_d_e_high);
}

// --tune: NLopt over the Q cutoff and the D_max floor, or for the Kalman ESO over its disturbance intensity and
// the fixed D; prints the knobs before/after and the tuned design.
std::expected<void, Failure> tune_and_print(design_app::DesignSetup& s) {
  const design::TuneOptions& t = s.cfg.tune;
  const auto t0 = std::chrono::steady_clock::now();
  auto tuned = design_app::tune(s);
  if (!tuned) return std::unexpected(tuned.error());
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::cout << "\nTune (NLopt, " << tuned->evaluations << " evaluations in " << sea::strf("%.1f", secs)
            << " s; cost = sum of max|e1| + " << t.chatter_weight << " HF rms u over " << s.plants.size() << " plants, "
            << s.stored.name;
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
  std::cout << "\nTuned design:\n" << design_app::design_report(s.design);
  return {};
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
void front(const design_app::ModelInput& m, const design::Design& d, const std::vector<design::PlantCase>& plants,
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
  // ---- options, the design and its prediction: design_request.cpp ----------------------------------------
  auto model = design_app::load_model(flags);
  if (!model) return kTool.fail(model.error());
  auto setup = design_app::prepare_design(std::move(*model), flags);
  if (!setup) return kTool.fail(setup.error());
  design_app::DesignSetup& s = *setup;
  const design::Design* d = &s.design;
  const auto& plants = s.plants;
  const auto& stored = s.stored;
  const io::DesignConfig& cfg = s.cfg;

  std::cout << "sea-design " << sea::kVersion << ": " << s.model.label << "\n\n";
  std::cout << design_app::design_report(*d);
  if (plants.empty()) {
    kTool.warn("the prediction needs a 2nd-order model without zeros (the simulated SEA's form); skipped");
  }
  if (!plants.empty()) {
    if (auto r = design_app::check_delay(s); !r) return kTool.fail(r.error());
    report_delay_cost(*d, plants[0], stored);
  }
  if (flags.tune && !plants.empty()) {
    if (auto r = tune_and_print(s); !r) return kTool.fail(r.error());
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
  if (flags.front && !plants.empty()) front(s.model, *d, plants, stored, flags.plot_dir);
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
    const auto t0 = std::chrono::steady_clock::now();
    const io::ControllerDocument doc = design_app::controller_document(s, flags.model_path, flags.design_args);
    const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (doc.has_prediction) print_stored_prediction(doc.predicted, stored, secs);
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
    flags.design_args = sea::design_app::design_arguments(app);
    if (flags.force) kTool.warn("--force is deprecated here: use --accept-high-cutoff (it accepts the same Q cutoff)");
    return run(flags);
  });
}
