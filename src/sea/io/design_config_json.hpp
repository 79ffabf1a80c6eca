// configs/design.json for sea-design: the design options and the prediction scenarios, as a file a person edits.
//
// Convention (as configs/sim.json): every object documents its keys in a "_doc" object beside them and may have an
// "_about" string; keys starting with '_' are ignored; any other unknown key is an error; every key is optional
// and a missing key keeps the default named in its _doc ({} is the paper's design). Units are in the key names.
// Flags on the command line override the file (sea-design applies them). What it does not do: read the model
// (model_json.hpp) or judge the design (sea::design does).
//
// Errors: kFileNotFound, kParse (line and column), kInvalid (the file and the dotted key, e.g.
// "configs/design.json: key 'dob.q_order': expected an integer 0..4, got 7"; a lower bound of tune's ESO box at or
// above its upper one names the upper key, or the lower one when the file leaves the upper at its default).
#pragma once

#include <string>
#include <vector>

#include "sea/design/design.hpp"
#include "sea/design/prediction.hpp"
#include "sea/design/tune.hpp"
#include "sea/io/error.hpp"

namespace sea::io {

inline constexpr const char* kDesignConfigFormat = "sea-design";
inline constexpr int kDesignConfigVersion = 1;

struct DesignConfig {
  design::DesignOptions options;
  std::vector<design::Scenario> scenarios;  // first = the default (stored in controller.json)
  bool perturbed_plants = true;             // add the +-k sigma corners and the +1 sample delay plant
  double default_relative_sigma = 0.0;      // sigma for every coefficient when the model has none (fraction)
  int watchdog_ms = 100;
  // --tune's bounds and cost (the `tune` object: q_min_hz, q_max_hz, floor_max_u, chatter_weight and the Kalman
  // ESO's box eso_intensity_min / eso_intensity_max (u^2/s) and eso_dmax_min_u / eso_dmax_max_u); the rest of
  // TuneOptions keeps its defaults.
  design::TuneOptions tune;
};

// The paper's design and the default scenarios (full state as in the paper's simulation, then y measured).
DesignConfig default_design_config();

// Reads path over default_design_config(): a missing key keeps its default.
Result<DesignConfig> read_design_config(const std::string& path);
// The same from text in memory; `origin` names it in messages.
Result<DesignConfig> parse_design_config(const std::string& text, const std::string& origin);

}  // namespace sea::io
