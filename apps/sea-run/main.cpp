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
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>
#include <string>

#include "common/default_config.hpp"
#include "common/exit_codes.hpp"
#include "common/link_summary.hpp"
#include "controller_input.hpp"
#include "run_loop.hpp"
#include "run_plots.hpp"
#include "run_summary.hpp"
#include "sea/device/protocol.hpp"
#include "sea/io/csv_reader.hpp"
#include "sea/io/csv_writer.hpp"
#include "sea/io/plant_config_json.hpp"
#include "sea/link/controller_upload.hpp"
#include "sea/link/open_port.hpp"
#include "sea/link/reference_spec.hpp"
#include "sea/link/session.hpp"
#include "sea/link/sim_transport.hpp"
#include "sea/sim/virtual_sea.hpp"
#include "sea/version.hpp"

namespace {

volatile std::sig_atomic_t g_interrupted = 0;
extern "C" void on_sigint(int) { g_interrupted = 1; }

using sea::apps::kExitUsage;
using sea::apps::kExitBadInput;
using sea::apps::kExitLink;
using sea::apps::kExitFault;
using sea::apps::kExitInterrupted;

int error(const std::string& message, int code) {
  std::cerr << "sea-run: error: " << message << "\n";
  return code;
}

std::string hex32(uint32_t v) {
  char buf[16];
  std::snprintf(buf, sizeof buf, "0x%08x", v);
  return buf;
}

std::string utc_now() {
  const std::time_t now = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&now, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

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

sea::device::DeviceConfig sim_device_config(const sea::io::SimConfig& c) {
  // The same mapping as sea-sim, so --port sim and a PTY behave alike.
  sea::device::DeviceConfig d = sea::sim::default_device_config(c.plant);
  if (c.device.u_max > 0) d.u_max = static_cast<float>(c.device.u_max);
  if (c.device.y_max > 0) d.y_max = static_cast<float>(c.device.y_max);
  if (c.device.watchdog_ms > 0) d.watchdog_ms = static_cast<uint16_t>(c.device.watchdog_ms);
  if (c.device.max_sample_rate_hz > 0) d.max_sample_rate_hz = static_cast<uint32_t>(c.device.max_sample_rate_hz);
  return d;
}

std::string disturbance_text(const sea::plant::DisturbanceConfig& d) {
  char buf[160];
  switch (d.kind) {
    case sea::plant::DisturbanceKind::kNone: return "none";
    case sea::plant::DisturbanceKind::kStep:
      std::snprintf(buf, sizeof buf, "step %g at %g s", d.amplitude, d.start_s);
      return buf;
    case sea::plant::DisturbanceKind::kSine:
      std::snprintf(buf, sizeof buf, "sine %g at %g Hz from %g s", d.amplitude, d.frequency_hz, d.start_s);
      return buf;
    case sea::plant::DisturbanceKind::kRandom:
      std::snprintf(buf, sizeof buf, "random std %g held %g s from %g s", d.amplitude, d.hold_s, d.start_s);
      return buf;
  }
  return "unknown";
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "Deploy a controller to the SEA, verify it, run the closed loop and log it.\n"
      "The device validates the parameter set, the host reads it back and compares it byte for "
      "byte before the run may start."};
  std::string port;
  std::string controller_path;
  std::string reference_text = "zero";
  double duration_s = -1.0;
  std::string output;
  std::string plot_dir;
  std::string sim_config_path;
  uint64_t sim_seed = 1;
  uint32_t baud = 921600;
  int decimate = 1;
  double tolerance = 0.25;
  bool quiet = false;
  bool force = false;
  bool version = false;
  app.add_option("--port", port, "serial port or PTY of the device, or 'sim' for the in-process virtual SEA");
  app.add_option("controller", controller_path, "controller.json from sea-design");
  app.add_option("--reference", reference_text,
                 "step:A[@t0] | sine:A,f[@t0] | square:A,f[@t0] | zero | file:REF.csv (columns t, r; at "
                 "most 64 points are sent: a longer file is reduced to the 64 that follow it best)");
  app.add_option("--duration-s", duration_s,
                 "run length in seconds; 0 runs until Ctrl-C (default: the prediction's scenario, else 6)");
  app.add_option("-o,--output", output, "run log CSV (seq,t,r,y,u,u0,u_d,d_e,s2,flags)");
  app.add_option("--plot-dir", plot_dir, "write gnuplot data, script and PNGs here");
  app.add_option("--sim-config", sim_config_path,
                 "--port sim: the virtual SEA's config (default configs/sim.json, else the ideal paper plant)");
  app.add_option("--seed", sim_seed, "--port sim: seed of the sensor noise and random disturbance");
  app.add_option("--baud", baud, "serial baud rate (a PTY and USB CDC ignore it)");
  app.add_option("--decimate", decimate,
                 "log every n-th sample (default 1: every sample, or automatic when --baud cannot carry it)")
      ->check(CLI::Range(1, 1000));
  app.add_option("--tolerance", tolerance,
                 "relative difference from the prediction that triggers a warning (default 0.25)")
      ->check(CLI::Range(0.0, 10.0));
  app.add_flag("--quiet", quiet, "no status line and no notes on stderr (errors still)");
  app.add_flag("--force", force, "overwrite an existing output file");
  app.add_flag("--version", version, "print the version and exit");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return e.get_exit_code() == 0 ? app.exit(e) : (app.exit(e), kExitUsage);
  }
  if (version) {
    std::cout << "sea-run " << sea::kVersion << "\n";
    return 0;
  }
  if (port.empty()) return error("--port is required (a serial port, a PTY path or 'sim')", kExitUsage);
  if (controller_path.empty()) return error("controller.json is required", kExitUsage);
  if (output.empty()) return error("-o run.csv is required", kExitUsage);
  if (duration_s < 0.0 && duration_s != -1.0) return error("--duration-s must be >= 0", kExitUsage);
  if (!std::isfinite(duration_s)) return error("--duration-s must be finite", kExitUsage);
  if (std::filesystem::exists(output) && !force) {
    return error(output + " exists (use --force to overwrite it)", kExitUsage);
  }
  const bool notes = !quiet;

  // ---- inputs ------------------------------------------------------------------------------------------
  auto ctrl = sea::run::load_controller(controller_path);
  if (!ctrl) return error(ctrl.error(), kExitBadInput);
  auto spec = sea::link::parse_reference_spec(reference_text);
  if (!spec) return error(spec.error().message, kExitUsage);
  sea::device::ReferenceTable table{};
  std::string table_note;
  if (spec->params.kind == sea::device::ReferenceKind::kTable) {
    auto csv = sea::io::read_csv(spec->file);
    if (!csv) return error(csv.error().message, kExitBadInput);
    auto t = csv->column("t");
    if (!t) return error(t.error().message, kExitBadInput);
    auto r = csv->column("r");
    if (!r) return error(r.error().message, kExitBadInput);
    auto fit = sea::link::fit_reference_table(**t, **r);
    if (!fit) return error(spec->file + ": " + fit.error().message, kExitBadInput);
    table = fit->table;
    if (fit->resampled) {
      char buf[200];
      std::snprintf(buf, sizeof buf, "%zu points reduced to %u (the device holds %zu); worst deviation %g",
                    fit->source_points, static_cast<unsigned>(table.count), sea::device::kMaxReferencePoints,
                    fit->max_error);
      table_note = buf;
      if (notes) std::cerr << "sea-run: note: " << spec->file << ": " << table_note << "\n";
    }
  }
  if (duration_s < 0.0) duration_s = ctrl->scenario.duration_s > 0.0 ? ctrl->scenario.duration_s : 6.0;
  const auto& params = ctrl->params;

  // ---- the log (created now, so it exists whatever happens next) ---------------------------------------
  RunLog log;
  {
    sea::io::CsvWriterOptions wo;
    wo.overwrite = force;
    auto w = sea::io::CsvWriter::create(output, wo);
    if (!w) return error(w.error().message, kExitBadInput);
    log.writer.emplace(std::move(*w));
  }
  log.meta("tool", std::string("sea-run ") + sea::kVersion);
  log.meta("started_utc", utc_now());
  log.meta("controller", controller_path);
  log.meta("reference", spec->text + " (" + sea::link::describe(spec->params, table) + ")");
  if (!table_note.empty()) log.meta("reference_table", table_note);
  log.meta("duration_s", duration_s > 0.0 ? std::to_string(duration_s) : "until stopped");
  log.meta("sample_rate_hz", std::to_string(params.sample_rate_hz));
  // Automatic decimation (as in sea-chirp): without --decimate, a serial link whose baud rate cannot carry one
  // run frame (47 bytes, 470 bits with start and stop bits, plus 5 % for replies) per sample logs every n-th
  // sample instead of losing frames at random; the metadata says so. 921600 baud carries 1 kHz.
  std::string decimate_auto;
  if (app.count("--decimate") == 0 && port != "sim") {
    const double bits_per_s = 470.0 * 1.05 * params.sample_rate_hz;
    const auto needed = static_cast<int>(std::ceil(bits_per_s / baud));
    if (needed > 1 && needed <= 1000) {
      decimate = needed;
      decimate_auto = std::to_string(needed) + " (" + std::to_string(params.sample_rate_hz) +
                      " Hz of run frames does not fit " + std::to_string(baud) + " baud)";
      if (notes) std::cerr << "sea-run: note: logging 1 sample in " << needed << ": " << decimate_auto << "\n";
    }
  }
  log.meta("decimate", std::to_string(decimate));
  if (!decimate_auto.empty()) log.meta("decimate_auto", decimate_auto);

  // ---- the port ---------------------------------------------------------------------------------------
  std::unique_ptr<sea::link::Transport> transport;
  std::optional<sea::plant::DisturbanceConfig> sim_disturbance;
  if (port == "sim") {
    sea::io::SimConfig sim;
    if (sim_config_path.empty()) sim_config_path = sea::apps::default_config_path("sim.json");
    if (!sim_config_path.empty()) {
      auto c = sea::io::read_sim_config(sim_config_path);
      if (!c) {
        log.close("bad sim config");
        return error(c.error().message, kExitBadInput);
      }
      sim = *c;
    } else if (notes) {
      std::cerr << "sea-run: note: no --sim-config and no configs/sim.json: the ideal paper plant, no disturbance\n";
    }
    log.meta("sim_config", sim_config_path.empty() ? "ideal paper plant" : sim_config_path);
    log.meta("sim_disturbance", disturbance_text(sim.plant.disturbance));
    log.meta("sim_seed", std::to_string(sim_seed));
    sim_disturbance = sim.plant.disturbance;
    transport = std::make_unique<sea::link::SimTransport>(sim.plant, sim_device_config(sim), sim_seed);
  } else {
    sea::link::PortOptions po;
    po.baud = baud;
    auto t = sea::link::open_port(port, po);
    if (!t) {
      log.close("cannot open port");
      return error(t.error().message, kExitLink);
    }
    transport = std::move(*t);
  }
  log.meta("port", port);
  sea::link::Session session(std::move(transport));

  auto info = session.handshake();
  if (!info) {
    log.close("no handshake");
    return error(info.error().message, kExitLink);
  }
  log.meta("device", device_name(*info) + " firmware " + std::to_string(info->fw_major) + "." +
                         std::to_string(info->fw_minor) + "." + std::to_string(info->fw_patch) + ", protocol " +
                         std::to_string(info->protocol_version));
  if (info->state == sea::device::State::kFault) {
    if (notes) {
      std::cerr << "sea-run: note: the device had a latched fault (" << sea::device::to_string(info->fault)
                << "): clearing it for the new run\n";
    }
    if (auto c = session.command(sea::device::ClearFaultCmd{}); !c) {
      log.close("cannot clear the latched fault");
      return error(c.error().message, kExitLink);
    }
  } else if (info->state != sea::device::State::kIdle) {
    if (auto s = session.stop(); !s) {
      log.close("cannot stop the device's activity");
      return error(s.error().message, kExitLink);
    }
  }

  // ---- upload and verify ------------------------------------------------------------------------------
  auto set = sea::link::upload_controller(session, params);
  if (!set) {
    const bool fault = set.error().code == sea::link::ErrorCode::kFault;
    log.close(std::string("refused: ") + set.error().message);
    return error("the controller was not deployed: " + set.error().message, fault ? kExitFault : kExitLink);
  }
  log.meta("controller_hash",
           hex32(set->hash()) + " (CRC-32 of " + std::to_string(set->blob().size()) + " bytes, verified by read-back)");
  if (notes) {
    std::cerr << "sea-run: controller " << hex32(set->hash()) << " verified on " << session.port() << " ("
              << device_name(*info) << ")\n";
  }
  if (spec->params.kind == sea::device::ReferenceKind::kTable) {
    if (auto t = sea::link::upload_reference_table(session, table); !t) {
      log.close("reference table refused: " + t.error().message);
      return error(t.error().message, kExitLink);
    }
  }

  // ---- run ---------------------------------------------------------------------------------------------
  struct sigaction sa {};
  sa.sa_handler = on_sigint;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
  signal(SIGPIPE, SIG_IGN);

  sea::link::RunRequest req;
  req.reference = spec->params;
  req.reference.duration_s = static_cast<float>(duration_s);
  req.decimate = static_cast<uint16_t>(decimate);
  log.ensure_header();
  sea::run::RunLoopOptions lo;
  lo.duration_s = duration_s;
  lo.sample_rate_hz = params.sample_rate_hz;
  lo.param_hash = set->hash();
  lo.status_line = !quiet && isatty(STDERR_FILENO) != 0;
  lo.interrupted = &g_interrupted;
  sea::run::RunWatcher watcher(session, *log.writer, lo);  // before RUN_START: no frame is missed
  if (auto s = sea::link::start_run(session, *set, req); !s) {
    log.close("run refused: " + s.error().message);
    return error(s.error().message, kExitLink);
  }
  const sea::run::RunOutcome outcome = watcher.watch();
  if (outcome.end != sea::run::RunEnd::kLinkLost && !quiet) {
    // The device's own link and timing counters (STATS), whatever the end.
    if (auto st = session.read_stats()) std::cerr << "sea-run: " << sea::link::describe_stats(*st) << "\n";
  }

  // ---- summary -----------------------------------------------------------------------------------------
  const double sample_time_s = static_cast<double>(decimate) / static_cast<double>(params.sample_rate_hz);
  const sea::run::RunMetrics metrics = sea::run::run_metrics(params, outcome.samples, sample_time_s);
  std::optional<sea::run::Prediction> prediction;
  std::string prediction_note;
  if (ctrl->prediction) {
    const std::string diff = sea::run::scenario_difference(ctrl->scenario, spec->params, duration_s,
                                                           sim_disturbance ? &*sim_disturbance : nullptr);
    if (!diff.empty()) {
      prediction_note = "not compared with the prediction: " + diff;
    } else if (outcome.end != sea::run::RunEnd::kCompleted) {
      prediction_note = "not compared with the prediction: the run did not complete";
    } else if (decimate != 1) {
      prediction_note = "not compared with the prediction: a decimated log changes the u metrics";
    } else {
      prediction = ctrl->prediction;
    }
  }
  const sea::run::Comparison cmp = sea::run::compare(metrics, prediction, tolerance);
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
      end = "interrupted (Ctrl-C): STOP " + std::string(outcome.stop_acked ? "acknowledged" : "not acknowledged");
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
  std::cout << "run " << end << "; " << outcome.samples.size() << " samples in " << output << "\n";
  if (cmp.any_disagreement) {
    std::cerr << "sea-run: warning: the run differs from the prediction beyond " << 100.0 * tolerance
              << " % (see the summary)\n";
  }
  if (!plot_dir.empty()) {
    std::vector<double> nominal_y = sea::run::nominal_response(params, outcome.samples, nullptr);
    if (metrics.e_in_x1_units) {
      for (double& v : nominal_y) v *= static_cast<double>(params.c[0]);
    }
    const auto pr = sea::run::write_run_plots(outcome.samples, nominal_y, plot_dir);
    if (!pr.ok) {
      std::cerr << "sea-run: error: " << pr.message << "\n";
    } else if (!pr.message.empty() && notes) {
      std::cerr << "sea-run: warning: " << pr.message << "\n";
    }
  }
  if (outcome.end == sea::run::RunEnd::kFault) {
    return error("the device stopped on a fault: " + std::string(sea::device::to_string(outcome.fault)) + " (" +
                     outcome.message + "); the log is kept in " + output,
                 code);
  }
  if (outcome.end == sea::run::RunEnd::kLinkLost) {
    return error(outcome.message + "; the log is kept in " + output, code);
  }
  return code;
}
