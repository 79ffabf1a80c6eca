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

#include "common/exit_codes.hpp"
#include "common/failure.hpp"
#include "common/tool.hpp"
#include "flags.hpp"
#include "model_output.hpp"
#include "plots.hpp"
#include "sea/identify/identify.hpp"
#include "sea/io/atomic_file.hpp"
#include "sea/io/csv_reader.hpp"
#include "sea/io/model_json.hpp"
#include "sea/version.hpp"

namespace {

using sea::apps::kExitBadInput;
using sea::apps::Failure;

const sea::apps::Tool kTool("sea-identify");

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

// A log recorded by sea-chirp or sea-run closes with `# end: ...`: "completed", or why the recording ended early
// (common/activity.hpp). Such a log is refused (exit 3, naming the file and its reason) unless
// --accept-incomplete, which only warns: a chirp cut short does not sweep the band it was planned for. A log
// without the line (other recorders, older logs) says nothing and is taken as it is.
std::expected<void, Failure> check_complete(const sea::io::LogSignals& log, bool accept_incomplete) {
  const auto end = log.metadata.find("end");
  if (end == log.metadata.end() || end->second.starts_with("completed")) return {};
  const std::string what = log.path + ": the recording ended early (# end: " + end->second + ")";
  if (!accept_incomplete) {
    return std::unexpected(
        Failure{what + "; record it again, or pass --accept-incomplete to identify from what it holds", kExitBadInput});
  }
  kTool.warn(what + "; identifying from what it holds (--accept-incomplete): the excitation is not the one planned");
  return {};
}

// The fit: reads the logs and identifies; the library's error codes mapped onto the exit codes.
std::expected<sea::identify::IdentifyResult, Failure> fit(const sea::identify_app::IdentifyFlags& f,
                                                          const sea::identify::IdentifyOptions& options) {
  auto log = sea::io::read_log(f.log_path, f.cols);
  if (!log) return std::unexpected(sea::apps::failure(log.error()));
  if (auto ok = check_complete(*log, f.accept_incomplete); !ok) return std::unexpected(ok.error());
  sea::identify::Signals est = to_signals(std::move(*log));
  std::optional<sea::identify::Signals> val;
  if (!f.validate_path.empty()) {
    auto vlog = sea::io::read_log(f.validate_path, f.cols);
    if (!vlog) return std::unexpected(sea::apps::failure(vlog.error()));
    if (auto ok = check_complete(*vlog, f.accept_incomplete); !ok) return std::unexpected(ok.error());
    val = to_signals(std::move(*vlog));
  }
  auto result = sea::identify::identify(est, val ? &*val : nullptr, options);
  if (!result) return std::unexpected(sea::apps::failure(result.error()));
  return std::move(*result);
}

// The report on stdout, then model.json, the exported code and the plots.
int report(const sea::identify_app::IdentifyFlags& f, const sea::identify::IdentifyResult& result) {
  std::cout << result.report() << std::flush;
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
  return kTool.guard([&] {
    CLI::App app{
        "Identify the continuous-time transfer function G(s) of an actuator from a logged chirp.\n"
        "Prints G(s) with +-1 sigma per coefficient, poles, damping, DC gain, fit and residual tests."};
    sea::identify_app::IdentifyFlags flags;
    sea::identify_app::add_identify_flags(app, flags);
    kTool.add_version_flag(app);
    if (const auto code = kTool.parse(app, argc, argv)) return *code;
    const auto options = sea::identify_app::options_from(flags);
    if (!options) return kTool.fail(options.error());
    const auto result = fit(flags, *options);
    if (!result) return kTool.fail(result.error());
    return report(flags, *result);
  });
}
