// sea-identify: the continuous-time transfer function of an actuator from a chirp log (what MATLAB's
// tfest + compare + resid + present do for this job). Reads LOG.csv, checks and preprocesses the data,
// fits G(s) (SRIVC start, output-error refinement, global search when needed), prints the report, and
// writes model.json (-o), plots (--plot-dir) and a MATLAB / python-control snippet (--export).
// Exit codes (common/failure.hpp): 0 ok, 2 bad usage, 3 bad input file (one line naming file, line and problem;
// also a log whose closing `# end:` line says its recording ended early, unless --accept-incomplete), 6 the data
// were read but no acceptable model was found (not converged, below --min-fit, no stable structure).
#include <CLI/CLI.hpp>
#include <expected>
#include <filesystem>
#include <iostream>
#include <optional>
#include <string>
#include <vector>

#include "common/exit_codes.hpp"
#include "common/failure.hpp"
#include "common/tool.hpp"
#include "flags.hpp"
#include "identify_request.hpp"
#include "model_output.hpp"
#include "plots.hpp"
#include "sea/identify/identify.hpp"
#include "sea/identify/linearity.hpp"
#include "sea/io/atomic_file.hpp"
#include "sea/io/csv_reader.hpp"
#include "sea/io/model_json.hpp"
#include "sea/version.hpp"

namespace {

using sea::apps::Failure;
using sea::apps::kExitBadInput;

const sea::apps::Tool kTool("sea-identify");

// A log whose `# end:` says it ended early: refused, or a warning with --accept-incomplete (identify_request.hpp).
std::expected<void, Failure> check_complete(const sea::io::LogSignals& log, bool accept_incomplete) {
  auto checked = sea::identify_app::check_complete(log.path, log.metadata, accept_incomplete);
  if (!checked) return std::unexpected(checked.error());
  if (!checked->empty()) kTool.warn(*checked);
  return {};
}

struct Fitted {
  sea::identify::IdentifyResult result;
  std::optional<sea::identify::LinearityResult> linearity;  // a log of several sweeps (sea-chirp --amplitudes)
};

// The fit: reads the logs and identifies; the library's error codes mapped onto the exit codes. A log with a
// sweep column of several sweeps: the main fit is the largest-amplitude sweep, then the linearity check.
std::expected<Fitted, Failure> fit(const sea::identify_app::IdentifyFlags& f,
                                   const sea::identify::IdentifyOptions& options) {
  auto log = sea::io::read_log(f.log_path, f.cols);
  if (!log) return std::unexpected(sea::apps::failure(log.error()));
  if (auto ok = check_complete(*log, f.accept_incomplete); !ok) return std::unexpected(ok.error());
  std::vector<double> sweep_column = std::move(log->sweep);
  sea::identify::Signals est = sea::identify_app::to_signals(std::move(*log));
  std::vector<sea::identify::Signals> sweeps;
  if (!sweep_column.empty()) {
    auto split = sea::identify::split_sweeps(est, sweep_column);
    if (!split) return std::unexpected(sea::apps::failure(split.error()));
    if (split->size() > 1) {
      sweeps = std::move(*split);
      est = sweeps[static_cast<std::size_t>(sea::identify::largest_sweep(sweeps))];
    }
  }
  std::optional<sea::identify::Signals> val;
  if (!f.validate_path.empty()) {
    auto vlog = sea::io::read_log(f.validate_path, f.cols);
    if (!vlog) return std::unexpected(sea::apps::failure(vlog.error()));
    if (auto ok = check_complete(*vlog, f.accept_incomplete); !ok) return std::unexpected(ok.error());
    val = sea::identify_app::to_signals(std::move(*vlog));
  }
  auto result = sea::identify_app::identify_signals(est, val ? &*val : nullptr, options);
  if (!result) return std::unexpected(result.error());
  Fitted out{std::move(*result), std::nullopt};
  if (!sweeps.empty()) {
    // Every sweep with the main fit's structure and delay, so their parameters compare.
    sea::identify::IdentifyOptions per_sweep = options;
    per_sweep.orders.reset();
    per_sweep.fit.poles = out.result.fit.structure.poles;
    per_sweep.fit.zeros = out.result.fit.structure.zeros;
    per_sweep.fit.delay_samples = out.result.fit.delay_samples;
    per_sweep.min_fit_percent.reset();
    // The sweeps compare as linear models (check_linearity); then, when the gain changes, with friction.
    sea::identify::LinearityOptions lo;
    const sea::identify::FrictionChoice choice = options.friction;
    const sea::identify::FrictionSymmetry symmetry = options.friction_symmetry;
    lo.friction_check = [choice, symmetry](const std::vector<sea::identify::SweepFit>& fits) {
      return sea::identify::friction_accounts_for(fits, choice, symmetry);
    };
    const bool main_is_linear = !out.result.friction.fit;
    auto lin = sea::identify::check_linearity(sweeps, per_sweep, lo, val || !main_is_linear ? nullptr : &out.result);
    if (lin) {
      out.linearity = std::move(*lin);
    } else {
      kTool.warn("no linearity check: " + lin.error().message);
    }
  }
  return out;
}

// The report on stdout, then model.json, the exported code and the plots.
int report(const sea::identify_app::IdentifyFlags& f, const Fitted& fitted) {
  const sea::identify::IdentifyResult& result = fitted.result;
  std::cout << result.report() << std::flush;
  if (fitted.linearity) std::cout << fitted.linearity->report() << std::flush;
  const sea::io::ModelDocument model = sea::apps::to_model_document(result, f.log_path, f.offset, f.trim_s);
  if (!f.output_path.empty()) {
    if (auto w = sea::io::write_model(model, f.output_path); !w) return kTool.fail(sea::apps::failure(w.error()));
    std::cout << "model:       written to " << f.output_path << "\n";
  }
  if (!f.export_lang.empty()) {
    const std::string code = sea::apps::export_snippet(model, f.export_lang);
    if (f.output_path.empty()) {
      std::cout << "\n" << code;
    } else {
      const std::string path = sea::apps::export_path(f.output_path, f.export_lang);
      if (auto w = sea::io::write_file_atomic(path, code); !w) return kTool.fail(sea::apps::failure(w.error()));
      std::cout << "export:      " << f.export_lang << " code written to " << path << "\n";
    }
  }
  if (!f.plot_dir.empty()) {
    const sea::apps::PlotOutcome p = sea::apps::write_plots(result, f.plot_dir);
    if (!p.ok) return kTool.fail(p.message, kExitBadInput);
    if (!p.message.empty()) kTool.warn(p.message);
    if (p.gnuplot_ran) {
      std::cout << "plots:       " << f.plot_dir << "/{fit,bode,residuals"
                << (result.fit.delay_costs.empty() ? "" : ",delay") << "}.png\n";
    }
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  sea::identify_app::IdentifyFlags flags;
  const char* what =
      "Identify the continuous-time transfer function G(s) of an actuator from a logged chirp.\n"
      "Prints G(s) with +-1 sigma per coefficient, poles, damping, DC gain, fit and residual tests.";
  auto add_flags = [&](CLI::App& app) { sea::identify_app::add_identify_flags(app, flags); };
  return kTool.run(argc, argv, what, add_flags, [&] {
    const auto options = sea::identify_app::options_from(flags);
    if (!options) return kTool.fail(options.error());
    const auto result = fit(flags, *options);
    if (!result) return kTool.fail(result.error());
    return report(flags, *result);
  });
}
