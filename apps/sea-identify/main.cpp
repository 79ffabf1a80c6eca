// sea-identify: the continuous-time transfer function of an actuator from a chirp log (what MATLAB's
// tfest + compare + resid + present do for this job). Reads LOG.csv, checks and preprocesses the data,
// fits G(s) (SRIVC start, output-error refinement, global search when needed), prints the report, and
// writes model.json (-o), plots (--plot-dir) and a MATLAB / python-control snippet (--export).
// Exit codes: 0 ok, 2 bad usage, 3 bad input file (one line naming file, line and problem), 6 the data
// were read but no acceptable model was found (not converged, below --min-fit, no stable structure).
#include <CLI/CLI.hpp>
#include <charconv>
#include <filesystem>
#include <iostream>
#include <optional>
#include <string>

#include "common/exit_codes.hpp"
#include "model_output.hpp"
#include "plots.hpp"
#include "sea/identify/identify.hpp"
#include "sea/io/atomic_file.hpp"
#include "sea/io/csv_reader.hpp"
#include "sea/io/model_json.hpp"
#include "sea/version.hpp"

namespace {

using sea::apps::kExitUsage;
using sea::apps::kExitBadInput;
using sea::apps::kExitNoResult;

int error(const std::string& message, int code) {
  std::cerr << "sea-identify: error: " << message << "\n";
  return code;
}

void warn(const std::string& message) { std::cerr << "sea-identify: warning: " << message << "\n"; }

bool parse_int(const std::string& s, int* out) {
  const auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), *out);
  return ec == std::errc() && p == s.data() + s.size();
}

sea::identify::Signals to_signals(sea::io::LogSignals&& log) {
  sea::identify::Signals s;
  s.t = std::move(log.t);
  s.u = std::move(log.u);
  s.y = std::move(log.y);
  s.seq = std::move(log.seq);
  s.lines = std::move(log.lines);
  s.source = std::move(log.path);
  return s;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "Identify the continuous-time transfer function G(s) of an actuator from a logged chirp.\n"
      "Prints G(s) with +-1 sigma per coefficient, poles, damping, DC gain, fit and residual tests."};
  std::string log_path, output_path, validate_path, plot_dir, delay = "auto", offset = "estimate", orders, export_lang;
  int poles = 2, zeros = 0, max_delay = 50, max_iterations = 100;
  double trim_s = 0.0, time_tolerance = 0.01, sample_time_s = 0.0;
  std::optional<double> min_fit;
  std::string initial_state = "auto";
  bool estimate_x0 = false, no_global = false, version = false;
  sea::io::LogColumns cols;
  app.add_option("LOG.csv", log_path, "log with columns t, u, y (and seq) after `#` comment lines");
  app.add_option("-o,--output", output_path, "write the model here (model.json; written whole or not at all)");
  app.add_option("--poles", poles, "number of poles n (1-8, default 2)")->check(CLI::Range(1, 8));
  app.add_option("--zeros", zeros, "number of zeros m (0..n; m = n is a direct feedthrough, default 0)")
      ->check(CLI::Range(0, 4));
  app.add_option("--delay", delay, "input delay: 'auto' (search 0..--max-delay samples) or N samples (default auto)");
  app.add_option("--max-delay", max_delay, "largest delay searched by --delay auto, in samples (default 50)")
      ->check(CLI::Range(0, 10000));
  app.add_option("--validate", validate_path, "a second log to validate the model on (fit %, and ranks --orders)");
  app.add_option("--plot-dir", plot_dir, "write fit/bode/residual plots (PNG via gnuplot) and their data here");
  app.add_option("--time-col", cols.time, "time column (s): a name or a 1-based column number, default t");
  app.add_option("--input-col", cols.input, "input column: a name or a 1-based column number, default u");
  app.add_option("--output-col", cols.output, "output column: a name or a 1-based column number, default y");
  app.add_option("--sample-time-s", sample_time_s,
                 "sample time for a log without a time column (t = k T; the time column is not read)")
      ->check(CLI::PositiveNumber);
  app.add_option("--seq-col", cols.seq, "sequence column checked for gaps when present, default seq");
  app.add_option("--offset", offset,
                 "levels: estimate (output level, and the rest input when the log has no rest period, are "
                 "parameters of the fit with their sigma), mean, initial (subtract the rest level before the "
                 "input moves) or none (default estimate)")
      ->check(CLI::IsMember({"estimate", "mean", "initial", "none"}));
  app.add_option("--initial-state", initial_state,
                 "auto (estimated when the log does not start at rest, decided by BIC and reported), zero or "
                 "estimate (default auto)")
      ->check(CLI::IsMember({"auto", "zero", "estimate"}));
  app.add_option("--min-fit", min_fit, "exit 6 when the estimation fit is below PCT % (default: no threshold)")
      ->check(CLI::Range(-1e9, 100.0));
  app.add_option("--trim-s", trim_s, "drop this many seconds from the start (default 0)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--time-tol", time_tolerance, "relative tolerance of the time step (default 0.01 = 1 %)")
      ->check(CLI::Range(1e-9, 0.5));
  app.add_option("--orders", orders,
                 "fit n = A..B poles with 0..n-1 zeros each; rank the converged, stable ones by BIC (of the "
                 "--validate log's residuals when given, with its own level and x0), e.g. 1:4");
  app.add_option("--export", export_lang, "also give the model as code: matlab or python (next to -o, else stdout)")
      ->check(CLI::IsMember({"matlab", "python"}));
  app.add_flag("--estimate-initial-state", estimate_x0, "same as --initial-state estimate");
  app.add_flag("--no-global", no_global, "never run the global search over pole locations");
  app.add_option("--max-iterations", max_iterations, "solver iterations per refinement (default 100)")
      ->check(CLI::PositiveNumber);
  app.add_flag("--version", version, "print the version and exit");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return e.get_exit_code() == 0 ? app.exit(e) : (app.exit(e), kExitUsage);
  }
  if (version) {
    std::cout << "sea-identify " << sea::kVersion << "\n";
    return 0;
  }
  if (log_path.empty()) return error("no log given (usage: sea-identify LOG.csv [-o model.json] ...)", kExitUsage);
  // Refuse an output nobody can write before the fit, not after it.
  if (!output_path.empty()) {
    const std::filesystem::path dir = std::filesystem::path(output_path).parent_path();
    std::error_code ec;
    if (!dir.empty() && !std::filesystem::is_directory(dir, ec)) {
      return error(output_path + ": the directory '" + dir.string() + "' does not exist", kExitBadInput);
    }
  }

  sea::identify::IdentifyOptions options;
  options.preprocess.offset = offset == "estimate"  ? sea::identify::OffsetRemoval::kEstimate
                              : offset == "mean"    ? sea::identify::OffsetRemoval::kMean
                              : offset == "initial" ? sea::identify::OffsetRemoval::kInitial
                                                    : sea::identify::OffsetRemoval::kNone;
  options.preprocess.trim_s = trim_s;
  options.preprocess.time_tolerance = time_tolerance;
  options.fit.poles = poles;
  options.fit.zeros = zeros;
  options.fit.max_delay_samples = max_delay;
  options.fit.estimate_initial_state = estimate_x0 || initial_state == "estimate";
  options.auto_initial_state = initial_state == "auto" && !estimate_x0;
  options.min_fit_percent = min_fit;
  cols.sample_time_s = sample_time_s;
  options.fit.allow_global = !no_global;
  options.fit.max_iterations = max_iterations;
  if (delay != "auto") {
    int d = 0;
    if (!parse_int(delay, &d) || d < 0)
      return error("--delay: expected 'auto' or samples >= 0, got '" + delay + "'", kExitUsage);
    options.fit.delay_samples = d;
  }
  if (!orders.empty()) {
    const auto colon = orders.find(':');
    sea::identify::OrderRange range;
    if (colon == std::string::npos || !parse_int(orders.substr(0, colon), &range.min_poles) ||
        !parse_int(orders.substr(colon + 1), &range.max_poles)) {
      return error("--orders: expected A:B (e.g. 1:4), got '" + orders + "'", kExitUsage);
    }
    options.orders = range;
  }
  if (auto bad = options.validate()) return error(*bad, kExitUsage);

  auto log = sea::io::read_log(log_path, cols);
  if (!log) return error(log.error().message, kExitBadInput);
  sea::identify::Signals est = to_signals(std::move(*log));
  std::optional<sea::identify::Signals> val;
  if (!validate_path.empty()) {
    auto vlog = sea::io::read_log(validate_path, cols);
    if (!vlog) return error(vlog.error().message, kExitBadInput);
    val = to_signals(std::move(*vlog));
  }
  auto result = sea::identify::identify(est, val ? &*val : nullptr, options);
  if (!result) {
    using sea::identify::ErrorCode;
    const ErrorCode code = result.error().code;
    if (code == ErrorCode::kInvalidOptions) return error(result.error().message, kExitUsage);
    if (code == ErrorCode::kNoAcceptableModel || code == ErrorCode::kDidNotConverge) {
      return error(result.error().message, kExitNoResult);
    }
    return error(result.error().message, kExitBadInput);
  }
  std::cout << result->report() << std::flush;

  const sea::io::ModelDocument model = sea::apps::to_model_document(*result, log_path, offset, trim_s);
  if (!output_path.empty()) {
    if (auto w = sea::io::write_model(model, output_path); !w) return error(w.error().message, kExitBadInput);
    std::cout << "model:       written to " << output_path << "\n";
  }
  if (!export_lang.empty()) {
    const std::string code = sea::apps::export_snippet(model, export_lang);
    if (output_path.empty()) {
      std::cout << "\n" << code;
    } else {
      const std::string path = sea::apps::export_path(output_path, export_lang);
      if (auto w = sea::io::write_file_atomic(path, code); !w) return error(w.error().message, kExitBadInput);
      std::cout << "export:      " << export_lang << " code written to " << path << "\n";
    }
  }
  if (!plot_dir.empty()) {
    const sea::apps::PlotOutcome p = sea::apps::write_plots(*result, plot_dir);
    if (!p.ok) return error(p.message, kExitBadInput);
    if (!p.message.empty()) warn(p.message);
    if (p.gnuplot_ran) {
      std::cout << "plots:       " << plot_dir << "/{fit,bode,residuals"
                << (result->fit.delay_costs.empty() ? "" : ",delay") << "}.png\n";
    }
  }
  return 0;
}
