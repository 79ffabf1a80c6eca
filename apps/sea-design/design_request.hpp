// sea-design's computation without its printing: the model (MODEL.json, --num/--den, or a document in memory),
// the config with the flags over it, the design, its prediction plants and stored scenario, --tune, and the
// controller.json document. sea-design's main prints what these return; the Python module (apps/python) calls
// the same functions, so `sea.design(...)` and `sea-design` give the same controller.json byte for byte.
#pragma once

#include <expected>
#include <optional>
#include <string>
#include <vector>

#include "common/tool.hpp"
#include "flags.hpp"
#include "sea/design/design.hpp"
#include "sea/design/prediction.hpp"
#include "sea/design/tune.hpp"
#include "sea/io/controller_json.hpp"
#include "sea/io/design_config_json.hpp"
#include "sea/io/model_json.hpp"
#include "sea/io/plant_config_json.hpp"
#include "sea/lti/transfer_function.hpp"

namespace sea::design_app {

// The plant to design for.
struct ModelInput {
  io::ModelDocument doc;
  std::string bytes;  // the file as read (its hash goes into controller.json); empty for --num/--den
  std::string label;  // what messages call it
  lti::TransferFunction g;
};

// MODEL.json (flags.model_path) or --num/--den. Errors: both or neither given (exit 2), a bad file (exit 3).
std::expected<ModelInput, apps::Failure> load_model(const DesignFlags& flags);

// A model document already in memory, `bytes` being its file's text, `label` its name in messages.
std::expected<ModelInput, apps::Failure> model_input(io::ModelDocument doc, std::string bytes, std::string label);

// The model's friction as the design takes it (DesignOptions::friction): model.json's friction law (u units, v =
// y' sign(b0)), all zero for a linear model (no friction object).
plant::FrictionLaw model_friction(const io::ModelDocument& doc);

// Everything the report, the plots and controller.json are made of.
struct DesignSetup {
  ModelInput model;
  io::DesignConfig cfg;  // the config with the flags over it (cfg.options: what was designed)
  std::optional<io::SimConfig> sim;
  design::Design design;
  std::vector<design::PlantCase> plants;  // empty: the model is not the simulated SEA's form (no prediction)
  design::Scenario stored;                // the prediction stored in controller.json
};

// The config (flags.config_path over the defaults, or `config` when given), the flags over it, -o checked by the
// output-file policy, the model's sigmas and input delay, the --sim-config sensor, the design, its prediction plants
// and stored scenario. Errors: a bad config or sim config, a design the model cannot have (exit 3), flags that exclude
// each other (exit 2).
std::expected<DesignSetup, apps::Failure> prepare_design(ModelInput model, const DesignFlags& flags,
                                                         const std::optional<io::DesignConfig>& config = std::nullopt);

// The model's input delay on the selected design (design::check_delay_tolerated on the nominal prediction plant;
// nothing without prediction plants). Errors: a delay the loop does not take (exit 6), named with the model.
std::expected<void, apps::Failure> check_delay(const DesignSetup& setup);

// --tune (needs prediction plants): NLopt over the knobs; setup.design and setup.cfg.options become the tuned
// ones. Errors: those of design::tune_design (exit 3).
std::expected<design::TuneResult, apps::Failure> tune(DesignSetup& setup);

// controller.json's document: the design, the tool version, the model file and its hash, the stored prediction
// (version 2: the median and band over design::kPredictionSeeds noise seeds, the model's input delay) and the
// design's own arguments (design_arguments; nullopt when they cannot name the design, e.g. a config not in a file).
io::ControllerDocument controller_document(const DesignSetup& setup, const std::string& model_file,
                                           std::optional<std::vector<std::string>> design_args);

}  // namespace sea::design_app
