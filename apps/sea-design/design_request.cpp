#include "design_request.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

#include "common/exit_codes.hpp"
#include "common/failure.hpp"
#include "sea/io/atomic_file.hpp"
#include "sea/version.hpp"

namespace sea::design_app {
namespace {

using apps::Failure;
using apps::kExitUsage;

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

// The prediction stored in controller.json: the selected controller, y measured, on the nominal plant (with the
// model's input delay), over design::kPredictionSeeds noise seeds: per metric the median and the band min..max, e
// from the measured y as sea-run computes it (prediction.hpp).
void store_prediction(const design::Design& d, const io::DesignConfig& cfg,
                      const std::vector<design::PlantCase>& plants, const design::Scenario& stored,
                      io::ControllerDocument& doc) {
  const design::PredictionSpread spread = design::predict_spread(d.params, plants[0].config, stored);
  design::Scenario fs = stored;
  fs.full_state = true;
  fs.noise_std = cfg.scenarios.front().noise_std;
  doc.has_prediction = true;
  auto& p = doc.predicted;
  p.scenario = stored.name;
  p.duration_s = stored.duration_s;
  p.disturbance = design::to_string(stored.disturbance.kind);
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
}

}  // namespace

plant::FrictionLaw model_friction(const io::ModelDocument& doc) {
  return doc.friction ? doc.friction->law : plant::FrictionLaw{};
}

std::expected<ModelInput, Failure> model_input(io::ModelDocument doc, std::string bytes, std::string label) {
  ModelInput m;
  m.doc = std::move(doc);
  m.bytes = std::move(bytes);
  m.label = std::move(label);
  if (m.doc.method.name.starts_with("closed-loop(")) {
    // sea-identify --closed-loop-model reference: the loop r -> y, which already holds a controller.
    return std::unexpected(Failure{m.label + ": method.name '" + m.doc.method.name +
                                       "': this model is a closed loop (reference -> output), not the plant; a "
                                       "controller designed for it would close the loop twice (identify the plant: "
                                       "sea-identify --closed-loop-model plant)",
                                   apps::kExitBadInput});
  }
  auto g = lti::make_transfer_function(m.doc.num, m.doc.den);
  if (!g) return std::unexpected(apps::failure(g.error(), m.label + ": "));
  m.g = *g;
  return m;
}

std::expected<ModelInput, Failure> load_model(const DesignFlags& f) {
  if (!f.model_path.empty()) {
    if (!f.num.empty() || !f.den.empty()) {
      return std::unexpected(Failure{"give MODEL.json or --num/--den, not both", kExitUsage});
    }
    auto doc = io::read_model(f.model_path);
    if (!doc) return std::unexpected(apps::failure(doc.error()));
    auto bytes = io::read_file(f.model_path);
    return model_input(std::move(*doc), bytes ? std::move(*bytes) : std::string(), f.model_path);
  }
  if (f.num.empty() || f.den.empty()) {
    return std::unexpected(
        Failure{"no model (usage: sea-design MODEL.json -o controller.json, or --num B --den 1,A1,A0)", kExitUsage});
  }
  io::ModelDocument doc;
  doc.num = f.num;
  doc.den = f.den;
  return model_input(std::move(doc), std::string(), "--num/--den");
}

std::expected<DesignSetup, Failure> prepare_design(ModelInput model, const DesignFlags& flags,
                                                   const std::optional<io::DesignConfig>& config) {
  DesignSetup s;
  s.model = std::move(model);
  s.cfg = io::default_design_config();
  if (config) {
    s.cfg = *config;
  } else if (!flags.config_path.empty()) {
    auto c = io::read_design_config(flags.config_path);
    if (!c) return std::unexpected(apps::failure(c.error()));
    s.cfg = *c;
  }
  design::DesignOptions& o = s.cfg.options;
  if (auto r = apply_flags(flags, o); !r) return std::unexpected(r.error());
  // A -o the output-file policy refuses (a directory, a read-only file, a missing directory) is reported before
  // the design and its simulations, not after them.
  if (!flags.output_path.empty()) {
    if (auto target = io::resolve_output(flags.output_path); !target) {
      return std::unexpected(apps::failure(target.error()));
    }
  }
  add_parameter_sigmas(s.model, s.cfg, o);
  if (!flags.sim_config_path.empty()) {
    auto read = io::read_sim_config(flags.sim_config_path);
    if (!read) return std::unexpected(apps::failure(read.error()));
    s.sim = *read;
    // A model without a noise figure (--num/--den, a hand-written model.json): the design takes the sim's sensor,
    // its noise and its ADC step (step^2 / 12 adds to the measurement variance).
    if (o.noise_std == 0.0 && o.adc_step == 0.0) {
      o.noise_std = s.sim->plant.noise_std;
      if (s.sim->plant.adc_bits > 0) o.adc_step = s.sim->plant.adc_range / std::ldexp(1.0, s.sim->plant.adc_bits);
    }
  }

  o.input_delay_s = s.model.doc.input_delay_s;
  o.friction = model_friction(s.model.doc);

  auto d = design::design_controller(s.model.g, o);
  if (!d) return std::unexpected(apps::failure(d.error(), s.model.label + ": "));
  s.design = std::move(*d);

  s.plants = design::prediction_plants(s.design);
  if (!s.cfg.perturbed_plants && s.plants.size() > 1) s.plants.resize(1);
  s.stored = s.cfg.scenarios.front();
  s.stored.full_state = false;
  s.stored.noise_std = std::max(s.stored.noise_std, s.model.doc.noise_std);
  if (s.sim) {
    // The sim's sensor noise and ADC (model.json's noise_std already holds the quantization). Not its
    // one_sample_delay: the prediction plants keep the model's timing, and the "+1 sample delay" plant is that case.
    s.stored.noise_std = s.sim->plant.noise_std;
    s.stored.adc_bits = s.sim->plant.adc_bits;
    s.stored.adc_range = s.sim->plant.adc_range;
  }
  // How much of the model's friction the device's feed-forward cancels: by the prediction's nominal plant (it has
  // the model's friction) under the stored scenario and a reference step (friction_comp.hpp).
  if (!s.plants.empty()) design::choose_friction_share(&s.design, s.plants.front().config, s.stored);
  return s;
}

std::expected<void, Failure> check_delay(const DesignSetup& s) {
  if (s.plants.empty()) return {};
  if (auto r = design::check_delay_tolerated(s.design, s.plants[0], s.stored); !r) {
    return std::unexpected(apps::failure(r.error(), s.model.label + ": "));
  }
  return {};
}

std::expected<design::TuneResult, Failure> tune(DesignSetup& s) {
  // The tuner's candidates keep the share of F_c chosen for the untuned design (so its before/after costs are of
  // controllers with that feed-forward); the tuned design then chooses its own share.
  s.cfg.options.friction_share = s.design.friction_share;
  auto tuned = design::tune_design(s.model.g, s.cfg.options, s.plants, s.stored, s.cfg.tune);
  if (!tuned) return std::unexpected(apps::failure(tuned.error()));
  s.cfg.options = tuned->design.options;
  s.design = tuned->design;
  design::choose_friction_share(&s.design, s.plants.front().config, s.stored);  // as prepare_design() does
  s.cfg.options = s.design.options;
  return std::move(*tuned);
}

io::ControllerDocument controller_document(const DesignSetup& s, const std::string& model_file,
                                           std::optional<std::vector<std::string>> design_args) {
  io::ControllerDocument doc = io::make_controller_document(s.design, s.cfg.watchdog_ms);
  doc.tool_version = sea::kVersion;
  doc.model_file = model_file;
  doc.design_args = std::move(design_args);
  doc.model_fnv1a64 = s.model.bytes.empty() ? "" : io::fnv1a64_hex(s.model.bytes);
  if (!s.plants.empty()) store_prediction(s.design, s.cfg, s.plants, s.stored, doc);
  return doc;
}

}  // namespace sea::design_app
