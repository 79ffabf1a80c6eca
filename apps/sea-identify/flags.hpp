// sea-identify's command line: the flags, and the identification request they describe (checked before any
// file is read).
#pragma once

#include <CLI/CLI.hpp>
#include <expected>
#include <optional>
#include <string>
#include <utility>

#include "common/tool.hpp"
#include "sea/identify/identify.hpp"
#include "sea/io/csv_reader.hpp"

namespace sea::identify_app {

struct IdentifyFlags {
  std::string log_path, output_path, validate_path, plot_dir, delay = "auto", offset = "estimate", export_lang;
  std::optional<std::pair<int, int>> orders;  // --orders A:B
  int poles = 2, zeros = 0, max_delay = 50, max_iterations = 100;
  double trim_s = 0.0, time_tolerance = 0.01, sample_time_s = 0.0;
  std::optional<double> min_fit;
  std::string initial_state = "auto";
  std::string friction = "auto";           // --friction auto|none|coulomb|stribeck
  std::string friction_symmetry = "auto";  // --friction-symmetry auto|symmetric|asymmetric
  bool estimate_x0 = false, no_global = false;
  bool accept_incomplete = false;  // identify from a log whose `# end:` says the recording ended early
  std::string closed_loop = "auto", closed_loop_model = "plant";  // --closed-loop, --closed-loop-model
  std::string closed_loop_refine = "yes";                         // --closed-loop-refine
  io::LogColumns cols;
  int integrators = 0;               // --integrators K: poles fixed at s = 0
  std::string noise_model = "auto";  // --noise-model auto|white|drift
};

// Adds every flag to `app`, storing into `f` (which must outlive the parse).
void add_identify_flags(CLI::App& app, IdentifyFlags& f);

// The identification request the flags describe. Usage errors: exit 2; an output directory that does not
// exist: exit 3, refused before the fit rather than after it. Sets f.cols.sample_time_s for the log reader.
std::expected<identify::IdentifyOptions, apps::Failure> options_from(IdentifyFlags& f);

}  // namespace sea::identify_app
