// sea-run: deploy controller.json to the actuator (or the virtual SEA), verify it, run the loop, log it.
//
//   sea-run --port PORT controller.json [--reference SPEC] [--duration-s T] -o run.csv [--plot-dir DIR]
//
// Exit codes: 0 done, 2 bad usage, 3 bad input file, 4 link or device failure, 5 the device stopped on a
// fault (or refused the set: invalid parameters, readback mismatch), 130 Ctrl-C. The log is always kept.
#include <signal.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <cmath>
#include <csignal>
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>
#include <string>

#include "common/default_config.hpp"
#include "common/exit_codes.hpp"
#include "common/link_summary.hpp"
#include "common/sim_device.hpp"
#include "common/tool.hpp"
#include "controller_input.hpp"
#include "run_loop.hpp"
#include "run_plots.hpp"
#include "run_summary.hpp"
#include "run_view.hpp"
#include "sea/device/protocol.hpp"
#include "sea/io/csv_reader.hpp"
#include "sea/io/csv_writer.hpp"
#include "sea/io/plant_config_json.hpp"
#include "sea/link/controller_upload.hpp"
#include "sea/link/open_port.hpp"
#include "sea/link/reference_spec.hpp"
#include "sea/link/session.hpp"
#include "sea/link/sim_transport.hpp"
#include "sea/lti/strf.hpp"
#include "sea/version.hpp"

namespace {

volatile std::sig_atomic_t g_interrupted = 0;
extern "C" void on_sigint(int) { g_interrupted = 1; }

using sea::apps::Failure;
using sea::apps::kExitUsage;
using sea::apps::kExitBadInput;
using sea::apps::kExitLink;
using sea::apps::kExitFault;
using sea::apps::kExitInterrupted;

using sea::strf;

const sea::apps::Tool kTool("sea-run");

std::string device_name(const sea::device::InfoMsg& info) {
  std::string s;
  for (const char c : info.name) {
    if (c == '\0') break;
    s += c;
  }
  return s;
}

// The log is kept whatever happens: the header is written even when the run never started, and the
// ending is a closing comment.
struct RunLog {
  std::optional<sea::io::CsvWriter> writer;
  bool header = false;

  void meta(const std::string& k, const std::string& v) {
    if (writer && !header) (void)writer->meta(k, v);
  }
  void ensure_header() {
    if (writer && !header) {
      (void)writer->header(sea::run::run_log_columns());
      header = true;
    }
  }
  void close(const std::string& end, const std::vector<std::string>& summary = {}) {
    if (!writer) return;
    ensure_header();
    (void)writer->comment("end: " + end);
    for (const auto& line : summary) (void)writer->comment(line);
    (void)writer->close();
  }
};

std::string disturbance_text(const sea::plant::DisturbanceConfig& d) {
  switch (d.kind) {
    case sea::plant::DisturbanceKind::kNone: return "none";
    case sea::plant::DisturbanceKind::kStep: return strf("step %g at %g s", d.amplitude, d.start_s);
    case sea::plant::DisturbanceKind::kSine:
      return strf("sine %g at %g Hz from %g s", d.amplitude, d.frequency_hz, d.start_s);
    case sea::plant::DisturbanceKind::kRandom:
      return strf("random std %g held %g s from %g s", d.amplitude, d.hold_s, d.start_s);
  }
  return "unknown";
}

struct RunFlags {
  std::string port;
  std::string controller_path;
  std::string reference_text = "zero";
  double duration_s = -1.0;  // -1: the prediction's scenario, else 6
  std::string output;
  std::string plot_dir;
  std::string sim_config_path;
  uint64_t sim_seed = 1;
  uint32_t baud = 921600;
  int decimate = 1;
  bool decimate_given = false;  // --decimate on the command line (else automatic for a slow link)
  double tolerance = 0.25;
  bool quiet = false;
  bool force = false;
  sea::apps::view::ViewFlags view;
};

void add_run_flags(CLI::App& app, RunFlags& f) {
  app.add_option("--port", f.port, "serial port or PTY of the device, or 'sim' for the in-process virtual SEA");
  app.add_option("controller", f.controller_path, "controller.json from sea-design");
  app.add_option("--reference", f.reference_text,
                 "step:A[@t0] | sine:A,f[@t0] | square:A,f[@t0] | zero | file:REF.csv (columns t, r; at "
                 "most 64 points are sent: a longer file is reduced to the 64 that follow it best)");
  app.add_option("--duration-s", f.duration_s,
                 "run length in seconds; 0 runs until Ctrl-C (default: the prediction's scenario, else 6)");
  app.add_option("-o,--output", f.output, "run log CSV (seq,t,r,y,u,u0,u_d,d_e,s2,flags)");
  app.add_option("--plot-dir", f.plot_dir, "write gnuplot data, script and PNGs here");
  app.add_option("--sim-config", f.sim_config_path,
                 "--port sim: the virtual SEA's config (default configs/sim.json, else the ideal paper plant)");
  app.add_option("--seed", f.sim_seed, "--port sim: seed of the sensor noise and random disturbance");
  app.add_option("--baud", f.baud, "serial baud rate (a PTY and USB CDC ignore it)")->check(CLI::Range(1u, 100000000u));
  app.add_option("--decimate", f.decimate,
                 "log every n-th sample (default 1: every sample, or automatic when --baud cannot carry it)")
      ->check(CLI::Range(1, 1000))
      ->each([&f](const std::string&) { f.decimate_given = true; });
  app.add_option("--tolerance", f.tolerance,
                 "relative difference from the prediction that triggers a warning (default 0.25)")
      ->check(CLI::Range(0.0, 10.0));
  app.add_flag("--quiet", f.quiet, "no status line and no notes on stderr (errors still)");
  app.add_flag("--force", f.force, "overwrite an existing output file");
  sea::apps::view::add_view_flags(app, f.view);
}

std::expected<void, Failure> check_flags(const RunFlags& f) {
  auto usage = [](std::string m) { return std::unexpected(Failure{std::move(m), kExitUsage}); };
  if (f.port.empty()) return usage("--port is required (a serial port, a PTY path or 'sim')");
  if (f.controller_path.empty()) return usage("controller.json is required");
  if (f.output.empty()) return usage("-o run.csv is required");
  if (f.duration_s < 0.0 && f.duration_s != -1.0) return usage("--duration-s must be >= 0");
  if (!std::isfinite(f.duration_s)) return usage("--duration-s must be finite");
  if (std::filesystem::exists(f.output) && !f.force) return usage(f.output + " exists (use --force to overwrite it)");
  return {};
}

// What the run deploys and follows: controller.json, the reference (with its table for file:) and the length.
struct RunInputs {
  sea::run::LoadedController ctrl;
  sea::link::ReferenceSpec spec;
  sea::device::ReferenceTable table{};
  std::string table_note;  // how a long reference file was reduced to the device's table
  double duration_s = 0.0;
};

std::expected<RunInputs, Failure> load_inputs(const RunFlags& f) {
  auto bad = [](std::string m) { return std::unexpected(Failure{std::move(m), kExitBadInput}); };
  RunInputs in;
  auto ctrl = sea::run::load_controller(f.controller_path);
  if (!ctrl) return bad(ctrl.error());
  in.ctrl = std::move(*ctrl);
  auto spec = sea::link::parse_reference_spec(f.reference_text);
  if (!spec) return std::unexpected(Failure{spec.error().message, kExitUsage});
  in.spec = std::move(*spec);
  if (in.spec.params.kind == sea::device::ReferenceKind::kTable) {
    auto csv = sea::io::read_csv(in.spec.file);
    if (!csv) return bad(csv.error().message);
    auto t = csv->column("t");
    if (!t) return bad(t.error().message);
    auto r = csv->column("r");
    if (!r) return bad(r.error().message);
    auto fit = sea::link::fit_reference_table(**t, **r);
    if (!fit) return bad(in.spec.file + ": " + fit.error().message);
    in.table = fit->table;
    if (fit->resampled) {
      in.table_note = strf("%zu points reduced to %u (the device holds %zu); worst deviation %g", fit->source_points,
                           static_cast<unsigned>(in.table.count), sea::device::kMaxReferencePoints, fit->max_error);
      if (!f.quiet) kTool.note(in.spec.file + ": " + in.table_note);
    }
  }
  in.duration_s = f.duration_s >= 0.0                 ? f.duration_s
                  : in.ctrl.scenario.duration_s > 0.0 ? in.ctrl.scenario.duration_s
                                                      : 6.0;
  return in;
}

// Automatic decimation (as in sea-chirp): without --decimate, a serial link whose baud rate cannot carry one
// run frame (47 bytes, 470 bits with start and stop bits, plus 5 % for replies) per sample logs every n-th
// sample instead of losing frames at random. 921600 baud carries 1 kHz. Returns why, "" when not decimated.
std::string auto_decimate(RunFlags& f, uint32_t sample_rate_hz) {
  if (f.decimate_given || f.port == "sim") return {};
  const double bits_per_s = 470.0 * 1.05 * sample_rate_hz;
  const auto needed = static_cast<int>(std::ceil(bits_per_s / f.baud));
  if (needed <= 1 || needed > 1000) return {};
  f.decimate = needed;
  std::string why = std::to_string(needed) + " (" + std::to_string(sample_rate_hz) + " Hz of run frames does not fit " +
                    std::to_string(f.baud) + " baud)";
  if (!f.quiet) kTool.note("logging 1 sample in " + std::to_string(needed) + ": " + why);
  return why;
}

// The device's transport: the in-process virtual SEA for --port sim (its config in the log), else the port.
struct DevicePort {
  std::unique_ptr<sea::link::Transport> transport;
  std::optional<sea::plant::DisturbanceConfig> sim_disturbance;  // --port sim: what acts on the plant
};

std::expected<DevicePort, Failure> open_device_port(RunFlags& f, RunLog& log) {
  DevicePort p;
  if (f.port == "sim") {
    sea::io::SimConfig sim;
    if (f.sim_config_path.empty()) f.sim_config_path = sea::apps::default_config_path("sim.json");
    if (!f.sim_config_path.empty()) {
      auto c = sea::io::read_sim_config(f.sim_config_path);
      if (!c) {
        log.close("bad sim config");
        return std::unexpected(Failure{c.error().message, kExitBadInput});
      }
      sim = *c;
    } else if (!f.quiet) {
      kTool.note("no --sim-config and no configs/sim.json: the ideal paper plant, no disturbance");
    }
    log.meta("sim_config", f.sim_config_path.empty() ? "ideal paper plant" : f.sim_config_path);
    log.meta("sim_disturbance", disturbance_text(sim.plant.disturbance));
    log.meta("sim_seed", std::to_string(f.sim_seed));
    p.sim_disturbance = sim.plant.disturbance;
    p.transport = std::make_unique<sea::link::SimTransport>(sim.plant, sea::apps::sim_device_config(sim), f.sim_seed);
  } else {
    sea::link::PortOptions po;
    po.baud = f.baud;
    auto t = sea::link::open_port(f.port, po);
    if (!t) {
      log.close("cannot open port");
      return std::unexpected(Failure{t.error().message, kExitLink});
    }
    p.transport = std::move(*t);
  }
  log.meta("port", f.port);
  return p;
}

// Handshake, a device left busy or faulted made idle, the controller uploaded and verified by read-back, and
// the reference table sent. Each failure closes the log with why.
std::expected<sea::link::VerifiedSet, Failure> deploy(sea::link::Session& session, const RunInputs& in, RunLog& log,
                                                      bool notes) {
  auto link_failure = [&log](const std::string& end, const std::string& message) {
    log.close(end);
    return std::unexpected(Failure{message, kExitLink});
  };
  auto info = session.handshake();
  if (!info) return link_failure("no handshake", info.error().message);
  log.meta("device", device_name(*info) + " firmware " + std::to_string(info->fw_major) + "." +
                         std::to_string(info->fw_minor) + "." + std::to_string(info->fw_patch) + ", protocol " +
                         std::to_string(info->protocol_version));
  if (info->state == sea::device::State::kFault) {
    if (notes) {
      kTool.note(std::string("the device had a latched fault (") + sea::device::to_string(info->fault) +
                 "): clearing it for the new run");
    }
    if (auto c = session.command(sea::device::ClearFaultCmd{}); !c) {
      return link_failure("cannot clear the latched fault", c.error().message);
    }
  } else if (info->state != sea::device::State::kIdle) {
    if (auto s = session.stop(); !s) return link_failure("cannot stop the device's activity", s.error().message);
  }
  auto set = sea::link::upload_controller(session, in.ctrl.params);
  if (!set) {
    const bool fault = set.error().code == sea::link::ErrorCode::kFault;
    log.close(std::string("refused: ") + set.error().message);
    return std::unexpected(
        Failure{"the controller was not deployed: " + set.error().message, fault ? kExitFault : kExitLink});
  }
  log.meta("controller_hash", strf("0x%08x", set->hash()) + " (CRC-32 of " + std::to_string(set->blob().size()) +
                                  " bytes, verified by read-back)");
  if (notes) {
    kTool.say("controller " + strf("0x%08x", set->hash()) + " verified on " + session.port() + " (" +
              device_name(*info) + ")");
  }
  if (in.spec.params.kind == sea::device::ReferenceKind::kTable) {
    if (auto t = sea::link::upload_reference_table(session, in.table); !t) {
      return link_failure("reference table refused: " + t.error().message, t.error().message);
    }
  }
  return std::move(*set);
}

// The run's summary (against the prediction when the scenario is the predicted one), closing the log, the
// plots, and the exit code of the run's end.
int report(const RunFlags& f, const RunInputs& in, const DevicePort& port, const sea::link::Session& session,
           const sea::run::RunOutcome& outcome, RunLog& log) {
  const auto& params = in.ctrl.params;
  const double sample_time_s = static_cast<double>(f.decimate) / static_cast<double>(params.sample_rate_hz);
  const sea::run::RunMetrics metrics = sea::run::run_metrics(params, outcome.samples, sample_time_s);
  std::optional<sea::run::Prediction> prediction;
  std::string prediction_note;
  if (in.ctrl.prediction) {
    const std::string diff = sea::run::scenario_difference(in.ctrl.scenario, in.spec.params, in.duration_s,
                                                           port.sim_disturbance ? &*port.sim_disturbance : nullptr);
    if (!diff.empty()) {
      prediction_note = "not compared with the prediction: " + diff;
    } else if (outcome.end != sea::run::RunEnd::kCompleted) {
      prediction_note = "not compared with the prediction: the run did not complete";
    } else if (f.decimate != 1) {
      prediction_note = "not compared with the prediction: a decimated log changes the u metrics";
    } else {
      prediction = in.ctrl.prediction;
    }
  }
  const sea::run::Comparison cmp = sea::run::compare(metrics, prediction, f.tolerance);
  std::vector<std::string> lines = sea::run::format_summary(metrics, cmp, prediction);
  if (!prediction_note.empty()) lines.push_back("note: " + prediction_note);
  if (outcome.missing_samples > 0) {
    lines.push_back("note: " + std::to_string(outcome.missing_samples) +
                    " telemetry samples were lost on the link (the metrics use the samples received)");
  }
  lines.push_back(sea::apps::link_summary(session.stats()));
  if (outcome.wrong_hash_frames > 0) {
    lines.push_back("warning: " + std::to_string(outcome.wrong_hash_frames) +
                    " frames carried another parameter hash than the verified set");
  }
  if (cmp.any_disagreement) {
    lines.push_back(
        "warning: the run differs from sea-design's prediction beyond the tolerance (rows marked "
        "'<- differs'): the plant is not the model, or the scenario differs");
  }
  std::string end;
  int code = 0;
  switch (outcome.end) {
    case sea::run::RunEnd::kCompleted: end = "completed"; break;
    case sea::run::RunEnd::kInterrupted:
      end = std::string(outcome.message == "stopped from the view" ? "stopped from the view" : "interrupted (Ctrl-C)") +
            ": STOP " + (outcome.stop_acked ? "acknowledged" : "not acknowledged");
      code = kExitInterrupted;
      break;
    case sea::run::RunEnd::kFault:
      end = std::string("fault: ") + sea::device::to_string(outcome.fault);
      code = kExitFault;
      break;
    case sea::run::RunEnd::kLinkLost:
      end = "link lost: " + outcome.message;
      code = kExitLink;
      break;
  }
  log.close(end, lines);
  for (const auto& l : lines) std::cout << l << "\n";
  std::cout << "run " << end << "; " << outcome.samples.size() << " samples in " << f.output << "\n";
  if (cmp.any_disagreement) {
    kTool.warn(strf("the run differs from the prediction beyond %g %% (see the summary)", 100.0 * f.tolerance));
  }
  if (!f.plot_dir.empty()) {
    std::vector<double> nominal_y = sea::run::nominal_response(params, outcome.samples, nullptr);
    if (metrics.e_in_x1_units) {
      for (double& v : nominal_y) v *= static_cast<double>(params.c[0]);
    }
    const auto pr = sea::run::write_run_plots(outcome.samples, nominal_y, f.plot_dir);
    if (!pr.ok) {
      kTool.error(pr.message);
    } else if (!pr.message.empty() && !f.quiet) {
      kTool.warn(pr.message);
    }
  }
  if (outcome.end == sea::run::RunEnd::kFault) {
    return kTool.fail("the device stopped on a fault: " + std::string(sea::device::to_string(outcome.fault)) + " (" +
                          outcome.message + "); the log is kept in " + f.output,
                      code);
  }
  if (outcome.end == sea::run::RunEnd::kLinkLost) {
    return kTool.fail(outcome.message + "; the log is kept in " + f.output, code);
  }
  return code;
}

int run(RunFlags f) {
  if (auto ok = check_flags(f); !ok) return kTool.fail(ok.error());
  const bool notes = !f.quiet;
  auto in = load_inputs(f);
  if (!in) return kTool.fail(in.error());
  const auto& params = in->ctrl.params;

  // The log, created now so that it exists whatever happens next.
  RunLog log;
  {
    sea::io::CsvWriterOptions wo;
    wo.overwrite = f.force;
    auto w = sea::io::CsvWriter::create(f.output, wo);
    if (!w) return kTool.fail(w.error().message, kExitBadInput);
    log.writer.emplace(std::move(*w));
  }
  log.meta("tool", std::string("sea-run ") + sea::kVersion);
  log.meta("started_utc", sea::apps::utc_timestamp());
  log.meta("controller", f.controller_path);
  log.meta("reference", in->spec.text + " (" + sea::link::describe(in->spec.params, in->table) + ")");
  if (!in->table_note.empty()) log.meta("reference_table", in->table_note);
  log.meta("duration_s", in->duration_s > 0.0 ? std::to_string(in->duration_s) : "until stopped");
  log.meta("sample_rate_hz", std::to_string(params.sample_rate_hz));
  const std::string decimate_auto = auto_decimate(f, params.sample_rate_hz);
  log.meta("decimate", std::to_string(f.decimate));
  if (!decimate_auto.empty()) log.meta("decimate_auto", decimate_auto);

  std::unique_ptr<sea::apps::view::LiveView> view;  // --view: the page, up before anything moves
  if (f.view.enabled) {
    auto v = sea::run::start_run_view(kTool, f.view, in->ctrl, in->spec.params, in->table, in->duration_s);
    if (!v) {
      log.close("the view did not start");
      return kTool.fail(v.error());
    }
    view = std::move(*v);
  }
  auto port = open_device_port(f, log);
  if (!port) return kTool.fail(port.error());
  sea::link::Session session(std::move(port->transport));
  auto set = deploy(session, *in, log, notes);
  if (!set) return kTool.fail(set.error());

  struct sigaction sa {};
  sa.sa_handler = on_sigint;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
  signal(SIGPIPE, SIG_IGN);

  sea::link::RunRequest req;
  req.reference = in->spec.params;
  req.reference.duration_s = static_cast<float>(in->duration_s);
  req.decimate = static_cast<uint16_t>(f.decimate);
  log.ensure_header();
  sea::run::RunLoopOptions lo;
  lo.duration_s = in->duration_s;
  lo.sample_rate_hz = params.sample_rate_hz;
  lo.param_hash = set->hash();
  lo.status_line = !f.quiet && isatty(STDERR_FILENO) != 0;
  lo.interrupted = &g_interrupted;
  lo.view = view.get();
  sea::run::RunWatcher watcher(session, *log.writer, lo);  // before RUN_START: no frame is missed
  if (auto s = sea::link::start_run(session, *set, req); !s) {
    log.close("run refused: " + s.error().message);
    return kTool.fail(s.error().message, kExitLink);
  }
  const sea::run::RunOutcome outcome = watcher.watch();
  std::string device_stats;
  if (outcome.end != sea::run::RunEnd::kLinkLost && (!f.quiet || view)) {
    // The device's own link and timing counters (STATS), whatever the end.
    if (auto st = session.read_stats()) device_stats = sea::link::describe_stats(*st);
    if (!device_stats.empty() && !f.quiet) kTool.say(device_stats);
  }
  if (view) view->finish(sea::run::final_status(outcome, session.stats(), device_stats, in->duration_s));
  return report(f, *in, *port, session, outcome, log);
}

}  // namespace

int main(int argc, char** argv) {
  return kTool.guard([&] {
    CLI::App app{
        "Deploy a controller to the SEA, verify it, run the closed loop and log it.\n"
        "The device validates the parameter set, the host reads it back and compares it byte for "
        "byte before the run may start."};
    RunFlags flags;
    add_run_flags(app, flags);
    kTool.add_version_flag(app);
    if (const auto code = kTool.parse(app, argc, argv)) return *code;
    return run(flags);
  });
}
