// sea-design's command line: the flags (CLI11 parses and checks the numbers, lists and complex poles), and
// how they override the design options read from configs/design.json.
#pragma once

#include <CLI/CLI.hpp>
#include <complex>
#include <expected>
#include <optional>
#include <string>
#include <vector>

#include "common/tool.hpp"
#include "sea/design/design.hpp"

namespace sea::design_app {

struct DesignFlags {
  std::string model_path;  // MODEL.json, or empty with num/den
  std::vector<double> num, den;
  std::string config_path, output_path, plot_dir, sim_config_path;
  std::vector<std::complex<double>> poles, observer_poles;  // empty: the config's
  std::string q_cutoff;                                     // "auto", a number of Hz, or empty
  std::string switching, observer;
  std::string friction_compensation;  // auto|on|off, or empty: the config's
  std::optional<double> rate_hz, dmax, dob_ratio, dmax_floor;
  bool tune = false, front = false, accept_high_cutoff = false, force = false, no_dob = false, no_ismc = false;
  // After the parse (design_arguments): the arguments as given but the model and the outputs, for controller.json.
  std::vector<std::string> design_args;
};

// Adds every flag to `app`, storing into `flags` (which must outlive the parse).
void add_design_flags(CLI::App& app, DesignFlags& flags);

// The options the user gave in a parsed `app`, as arguments (--name, then its value; a list joined by ','), but
// the model (MODEL.json, --num, --den) and the outputs (-o, --plot-dir): how to make the same design for another
// model. --force is recorded as --accept-high-cutoff, the files (--config, --sim-config) as absolute paths, numbers and
// poles in one spelling (250, -3+2i), so the CLI and the Python module record the same words.
std::vector<std::string> design_arguments(const CLI::App& app);

// The flags over `o` (the config's options). Fails (usage, exit 2) on flags that exclude each other.
std::expected<void, apps::Failure> apply_flags(const DesignFlags& flags, design::DesignOptions& o);

}  // namespace sea::design_app
