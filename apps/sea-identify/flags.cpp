#include "flags.hpp"

#include <charconv>

#include "common/exit_codes.hpp"
#include "sea/base/enum_names.hpp"
#include "sea/base/enum_table.hpp"
#include "sea/io/atomic_file.hpp"

namespace sea::identify_app {
namespace {

using apps::Failure;
using apps::kExitBadInput;
using apps::kExitUsage;

bool parse_int(const std::string& s, int* out) {
  const auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), *out);
  return ec == std::errc() && p == s.data() + s.size();
}

}  // namespace

void add_identify_flags(CLI::App& app, IdentifyFlags& f) {
  app.add_option("LOG.csv", f.log_path, "log with columns t, u, y (and seq) after `#` comment lines");
  app.add_option("-o,--output", f.output_path, "write the model here (model.json; written whole or not at all)");
  app.add_option("--poles", f.poles, "number of poles n (1-8, default 2)")->check(CLI::Range(1, 8));
  app.add_option("--zeros", f.zeros, "number of zeros m (0..n; m = n is a direct feedthrough, default 0)")
      ->check(CLI::Range(0, 8));
  app.add_option("--delay", f.delay, "input delay: 'auto' (search 0..--max-delay samples) or N samples (default auto)");
  app.add_option("--max-delay", f.max_delay, "largest delay searched by --delay auto, in samples (default 50)")
      ->check(CLI::Range(0, 10000));
  app.add_option("--validate", f.validate_path, "a second log to validate the model on (fit %, and ranks --orders)");
  app.add_option("--plot-dir", f.plot_dir, "write fit/bode/residual plots (PNG via gnuplot) and their data here");
  app.add_option("--time-col", f.cols.time, "time column (s): a name or a 1-based column number, default t");
  app.add_option("--input-col", f.cols.input, "input column: a name or a 1-based column number, default u");
  app.add_option("--output-col", f.cols.output, "output column: a name or a 1-based column number, default y");
  app.add_option("--sample-time-s", f.sample_time_s,
                 "sample time for a log without a time column (t = k T; the time column is not read)")
      ->check(CLI::PositiveNumber);
  app.add_option("--seq-col", f.cols.seq, "sequence column checked for gaps when present, default seq");
  app.add_option("--sweep-col", f.cols.sweep,
                 "sweep column when present (sea-chirp --amplitudes): the main fit is the largest-amplitude sweep, "
                 "then a per-amplitude linearity check; default sweep");
  app.add_option("--offset", f.offset,
                 "levels: estimate (output level, and the rest input when the log has no rest period, are "
                 "parameters of the fit with their sigma), mean, initial (subtract the rest level before the "
                 "input moves) or none (default estimate)")
      ->check(CLI::IsMember({"estimate", "mean", "initial", "none"}));
  app.add_option("--initial-state", f.initial_state,
                 "auto (estimated when the log does not start at rest, decided by BIC and reported), zero or "
                 "estimate (default auto)")
      ->check(CLI::IsMember({"auto", "zero", "estimate"}));
  app.add_option("--friction", f.friction,
                 "friction at the plant input, fitted with G (2 poles, 0 zeros, at most 1 integrator): auto (when "
                 "BIC with a margin asks for it, decided and reported), none, coulomb (one level F_c) or stribeck "
                 "(F_c, stiction, Stribeck velocity); F_c+ != F_c- when the data resolve it (default auto)")
      ->check(CLI::IsMember({"auto", "none", "coulomb", "stribeck"}));
  app.add_option("--friction-symmetry", f.friction_symmetry,
                 "F_c+ != F_c-: auto (when BIC with the margin asks for it), symmetric (one level both ways: a "
                 "drive whose static curve is symmetric) or asymmetric (default auto)")
      ->check(CLI::IsMember(base::names(identify::kFrictionSymmetryNames)));
  app.add_option("--min-fit", f.min_fit, "exit 6 when the estimation fit is below PCT % (default: no threshold)")
      ->check(CLI::Range(-1e9, 100.0));
  app.add_option("--trim-s", f.trim_s, "drop this many seconds from the start (default 0)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--time-tol", f.time_tolerance, "relative tolerance of the time step (default 0.01 = 1 %)")
      ->check(CLI::Range(1e-9, 0.5));
  app.add_option("--orders", f.orders,
                 "fit n = A..B poles with 0..n-1 zeros each; rank the converged, stable ones by BIC (of the "
                 "--validate log's residuals when given, with its own level and x0), e.g. 1:4")
      ->delimiter(':')
      ->allow_extra_args(false)  // one argument A:B: `--orders 2 log.csv` is refused, log.csv is not taken
      ->type_name("A:B");
  app.add_option("--export", f.export_lang, "also give the model as code: matlab or python (next to -o, else stdout)")
      ->check(CLI::IsMember({"matlab", "python"}));
  app.add_flag("--estimate-initial-state", f.estimate_x0, "same as --initial-state estimate");
  app.add_flag("--no-global", f.no_global, "never run the global search over pole locations");
  app.add_flag("--accept-incomplete", f.accept_incomplete,
               "identify from a log whose '# end:' line says the recording ended early (with a warning)");
  app.add_option("--integrators", f.integrators,
                 "K poles fixed at s = 0, the rest fitted (0-2, default 0; --poles counts them: --poles 2 "
                 "--integrators 1 is b0/(s (s + a1)), a motor's force -> position)")
      ->check(CLI::Range(0, 2));
  app.add_option(
         "--noise-model", f.noise_model,
         "output noise: auto, white or drift (a random-walk sensor level: the fit on increments, MATLAB's "
         "IntegrateNoise). auto (default): the drift model is fitted too when the white model's residuals show a "
         "level step, and kept when its BIC is lower by more than 10 and its own residual confirms the drift (a "
         "step that persists, or a walk whose variogram keeps growing); decided and reported. The residuals are "
         "searched for level steps and drift unless white; with --orders, or --friction coulomb|stribeck, auto "
         "is white")
      ->check(CLI::IsMember({"auto", "white", "drift"}));
  app.add_option("--reference-col", f.cols.reference,
                 "the closed loop's reference column: a name or a 1-based column number (default r, used when "
                 "present)")
      ->each([&f](const std::string&) { f.cols.reference_required = true; });
  app.add_option("--closed-loop", f.closed_loop,
                 "auto (closed loop when the log has a reference column that varies; reported), yes or no "
                 "(default auto). Closed loop: the plant is fitted by the two-stage method (u's part explained by "
                 "r, then its output-error fit), consistent when the loop feeds the noise and the load back into u")
      ->check(CLI::IsMember(base::names(identify::kClosedLoopNames)));
  app.add_option("--closed-loop-model", f.closed_loop_model,
                 "with a closed loop: plant (u -> y, r as the instrument) or reference (the loop r -> y), default "
                 "plant")
      ->check(CLI::IsMember(base::names(identify::kClosedLoopModelNames)));
  app.add_option("--closed-loop-refine", f.closed_loop_refine,
                 "with a closed loop's plant: yes (default) refines the two-stage fit by the direct prediction-error "
                 "method (the measured u, a Kalman predictor of a load at the plant input; kept when it lowers its "
                 "criterion and agrees with the start within their sigmas, reported) or no (the two-stage fit)")
      ->check(CLI::IsMember({"yes", "no"}));
  app.add_option("--max-iterations", f.max_iterations, "solver iterations per refinement (default 100)")
      ->check(CLI::PositiveNumber);
}

std::expected<identify::IdentifyOptions, Failure> options_from(IdentifyFlags& f) {
  if (f.log_path.empty()) {
    return std::unexpected(Failure{"no log given (usage: sea-identify LOG.csv [-o model.json] ...)", kExitUsage});
  }
  if (!f.output_path.empty()) {
    // Before the fit, not after it: a -o that the output-file policy refuses (a directory, a read-only file,
    // a missing directory) is reported at once.
    if (auto target = io::resolve_output(f.output_path); !target) {
      return std::unexpected(Failure{target.error().message, kExitBadInput});
    }
  }
  identify::IdentifyOptions options;
  options.preprocess.offset = f.offset == "estimate"  ? identify::OffsetRemoval::kEstimate
                              : f.offset == "mean"    ? identify::OffsetRemoval::kMean
                              : f.offset == "initial" ? identify::OffsetRemoval::kInitial
                                                      : identify::OffsetRemoval::kNone;
  options.preprocess.trim_s = f.trim_s;
  options.preprocess.time_tolerance = f.time_tolerance;
  options.fit.poles = f.poles;
  options.fit.zeros = f.zeros;
  options.fit.max_delay_samples = f.max_delay;
  options.fit.estimate_initial_state = f.estimate_x0 || f.initial_state == "estimate";
  options.auto_initial_state = f.initial_state == "auto" && !f.estimate_x0;
  options.min_fit_percent = f.min_fit;
  (void)base::parse_name(identify::kFrictionChoiceNames, f.friction, &options.friction);  // checked by IsMember
  (void)base::parse_name(identify::kFrictionSymmetryNames, f.friction_symmetry, &options.friction_symmetry);
  f.cols.sample_time_s = f.sample_time_s;
  options.fit.allow_global = !f.no_global;
  options.fit.max_iterations = f.max_iterations;
  options.fit.integrators = f.integrators;
  options.noise_model = f.noise_model == "white"   ? identify::NoiseModel::kWhite
                        : f.noise_model == "drift" ? identify::NoiseModel::kDrift
                                                   : identify::NoiseModel::kAuto;
  (void)base::parse_name(identify::kClosedLoopNames, f.closed_loop, &options.closed_loop.mode);  // IsMember checked
  (void)base::parse_name(identify::kClosedLoopModelNames, f.closed_loop_model, &options.closed_loop.model);
  options.closed_loop.reference_name = f.cols.reference;
  options.closed_loop.refine = f.closed_loop_refine == "yes";
  if (f.delay != "auto") {
    int d = 0;
    if (!parse_int(f.delay, &d) || d < 0) {
      return std::unexpected(Failure{"--delay: expected 'auto' or samples >= 0, got '" + f.delay + "'", kExitUsage});
    }
    options.fit.delay_samples = d;
  }
  if (f.orders) {
    identify::OrderRange range;
    range.min_poles = f.orders->first;
    range.max_poles = f.orders->second;
    options.orders = range;
  }
  if (auto bad = options.validate()) return std::unexpected(Failure{*bad, kExitUsage});
  return options;
}

}  // namespace sea::identify_app
