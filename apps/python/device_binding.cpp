// Device: a session with the actuator (a serial port, a sea-sim PTY, or "sim" in-process) that records chirps
// and runs controllers, through the same pieces sea-chirp and sea-run use: open_port, Session, plan_from (the
// chirp flags over configs/chirp.json), ChirpRecorder, load_controller, upload_controller, start_run, RunWatcher,
// run_metrics and the comparison with the prediction. The log goes to a CSV file as the tools write it; the
// Python layer reads it back (read_log). Ctrl-C stops the device (STOP, acknowledged) and raises
// KeyboardInterrupt; the log keeps every sample received.
#include <pybind11/stl.h>

#include <chrono>
#include <cmath>
#include <memory>
#include <mutex>
#include <optional>

#include "common/default_config.hpp"
#include "common/exit_codes.hpp"
#include "common/link_summary.hpp"
#include "common/sim_device.hpp"
#include "module.hpp"
#include "sea-chirp/chirp_recorder.hpp"
#include "sea-chirp/flags.hpp"
#include "sea-run/controller_input.hpp"
#include "sea-run/run_loop.hpp"
#include "sea-run/run_summary.hpp"
#include "sea/device/protocol.hpp"
#include "sea/io/csv_writer.hpp"
#include "sea/io/plant_config_json.hpp"
#include "sea/link/controller_upload.hpp"
#include "sea/link/open_port.hpp"
#include "sea/link/reference_spec.hpp"
#include "sea/link/session.hpp"
#include "sea/lti/strf.hpp"
#include "sea/version.hpp"

namespace sea::python {
namespace {

using apps::kExitBadInput;
using apps::kExitFault;
using apps::kExitInterrupted;
using apps::kExitLink;
using apps::kExitUsage;

double wall_s() { return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count(); }

std::string device_name(const device::InfoMsg& info) {
  std::string s;
  for (const char c : info.name) {
    if (c == '\0') break;
    s += c;
  }
  return s;
}

std::string interrupted_message(bool stop_acked, const std::string& kept) {
  return std::string(stop_acked ? "interrupted: device stopped" : "interrupted, and STOP was not acknowledged") + kept;
}

class Device {
 public:
  Device(const std::string& port, const std::optional<std::string>& sim_config, uint64_t seed, uint32_t baud,
         int retries, double reply_timeout_s, bool clear_fault)
      : port_(port), seed_(seed), clear_fault_(clear_fault) {
    link::PortOptions po;
    po.baud = baud;
    po.sim_seed = seed;
    if (port == "sim") {
      sim_config_ = sim_config ? *sim_config : apps::default_config_path("sim.json");
      io::SimConfig sim;
      if (!sim_config_.empty()) {
        auto c = io::read_sim_config(sim_config_);
        if (!c) raise(c.error().message, kExitBadInput);
        sim = *c;
      }
      po.sim_plant = sim.plant;
      po.sim_device = apps::sim_device_config(sim);
      sim_disturbance_ = sim.plant.disturbance;
    }
    auto transport = link::open_port(port, po);
    if (!transport) {
      raise(transport.error().message, transport.error().code == link::ErrorCode::kInvalid ? kExitUsage : kExitLink);
    }
    link::SessionOptions so;
    so.retries = retries;
    so.reply_timeout_s = reply_timeout_s;
    session_ = std::make_unique<link::Session>(std::move(*transport), so);
    py::gil_scoped_release release;
    make_idle();
  }

  // Handshake; a device left busy is stopped, a latched fault cleared (a watchdog stop, or any with clear_fault),
  // as sea-chirp and sea-run do before an activity.
  void make_idle() {
    auto info = session().handshake();
    if (!info) raise(info.error().message, kExitLink);
    info_ = *info;
    if (info_.state == device::State::kExciting || info_.state == device::State::kRunning) {
      if (auto r = session().stop(); !r) raise(r.error().message, kExitLink);
    }
    if (info_.fault != device::Fault::kNone) {
      if (info_.fault != device::Fault::kWatchdog && !clear_fault_) {
        raise(std::string("the device has a latched fault (") + device::to_string(info_.fault) +
                  "): check the actuator, then use clear_fault=True",
              kExitFault);
      }
      if (auto r = session().command(device::ClearFaultCmd{}); !r) raise(r.error().message, kExitLink);
    }
  }

  py::dict info() {
    const auto lock = claim();
    device::InfoMsg i;
    {
      py::gil_scoped_release release;
      auto h = session().handshake();
      if (!h) raise(h.error().message, kExitLink);
      i = *h;
    }
    py::dict d;
    d["name"] = device_name(i);
    d["firmware"] = std::to_string(i.fw_major) + "." + std::to_string(i.fw_minor) + "." + std::to_string(i.fw_patch);
    d["protocol_version"] = i.protocol_version;
    d["schema_hash"] = i.schema_hash;
    d["max_sample_rate_hz"] = i.max_sample_rate_hz;
    d["u_max"] = i.u_max;
    d["y_max"] = i.y_max;
    d["watchdog_ms"] = i.watchdog_ms;
    d["state"] = std::string(device::to_string(i.state));
    d["fault"] = std::string(device::to_string(i.fault));
    return d;
  }

  py::dict chirp(const std::string& output, bool force, const std::vector<std::string>& args);
  py::dict run(const std::string& controller_path, const std::string& reference, std::optional<double> duration_s,
               const std::string& output, bool force, double tolerance);

  void close() {
    const auto lock = claim();
    if (!session_) return;
    py::gil_scoped_release release;
    if (session_->active()) (void)session_->stop();
    session_.reset();
  }

  const std::string& port() const { return port_; }

  // One call at a time: a second thread's call while one runs (the GIL is released) is refused, not interleaved.
  std::unique_lock<std::mutex> claim() {
    std::unique_lock<std::mutex> lock(busy_, std::try_to_lock);
    if (!lock.owns_lock())
      raise("the device is busy with another call (use a Device from one thread at a time)", kExitUsage);
    return lock;
  }

 private:
  std::mutex busy_;
  link::Session& session() {
    if (!session_) raise("the device is closed", kExitUsage);
    return *session_;
  }

  std::string port_;
  std::string sim_config_;
  uint64_t seed_ = 1;
  bool clear_fault_ = false;
  std::optional<plant::DisturbanceConfig> sim_disturbance_;
  std::unique_ptr<link::Session> session_;
  device::InfoMsg info_{};
};

py::dict Device::chirp(const std::string& output, bool force, const std::vector<std::string>& args) {
  chirp_app::ChirpFlags f;
  CLI::App app;
  chirp_app::add_chirp_flags(app, f);
  parse_flags(app, args);
  f.port = port_;
  f.output = output;
  f.force = force;
  f.quiet = true;
  const auto lock = claim();
  auto planned = chirp_app::plan_from(f);
  if (!planned) raise(planned.error());
  const chirp_app::Plan& plan = *planned;
  const device::ChirpParams& p = plan.cfg.chirp;
  link::Session& s = session();

  std::optional<apps::Failure> failure;
  chirp_app::RecorderStats stats;
  uint64_t missing = 0;
  {
    InterruptScope interrupt;
    py::gil_scoped_release release;
    [&] {
      auto fail = [&](std::string m, int code) { failure = apps::Failure{std::move(m), code}; };
      try {
        make_idle();
      } catch (const FailureError& e) {
        failure = e.failure;
        return;
      }
      if (p.sample_rate_hz > info_.max_sample_rate_hz) {
        return fail("rate_hz " + std::to_string(p.sample_rate_hz) + " is above the device's maximum " +
                        std::to_string(info_.max_sample_rate_hz) + " Hz (nothing was sent)",
                    kExitBadInput);
      }
      auto w = io::CsvWriter::create(f.output, {.overwrite = f.force});
      if (!w) return fail(w.error().message, w.error().code == io::ErrorCode::kInvalid ? kExitUsage : kExitBadInput);
      io::CsvWriter& writer = *w;
      (void)writer.meta("tool", std::string("sea_toolchain ") + sea::kVersion + " (Python) Device.chirp");
      (void)writer.meta("start_time_utc", apps::utc_timestamp());
      (void)writer.meta("port", s.port());
      (void)writer.meta("device", device_name(info_));
      if (port_ == "sim") {
        (void)writer.meta("sim_config", sim_config_);
        (void)writer.meta("sim_seed", std::to_string(seed_));
      }
      (void)writer.meta("sample_rate_hz", std::to_string(p.sample_rate_hz));
      (void)writer.meta("decimate", std::to_string(p.decimate));
      (void)writer.meta("u_name", plan.cfg.u_name);
      (void)writer.meta("y_name", plan.cfg.y_name);
      if (auto r = writer.header({{"seq", io::CsvColumn::kInteger},
                                  {"t", io::CsvColumn::kFloat64},
                                  {"u", io::CsvColumn::kFloat32},
                                  {"y", io::CsvColumn::kFloat32}});
          !r) {
        return fail(r.error().message, kExitBadInput);
      }
      chirp_app::ChirpRecorder recorder(&writer, p);
      std::optional<io::Error> write_error;
      uint64_t last_seq = 0;
      s.on_chirp([&](const device::TelemetryChirpMsg& m) {
        if (write_error) return;
        if (auto r = recorder.add(m); !r) write_error = r.error();
        last_seq = m.seq;
      });
      // The callback refers to this frame: it goes whatever way the frame is left (an exception included).
      struct Uninstall {
        link::Session& session;
        ~Uninstall() { session.on_chirp(nullptr); }
      } uninstall{s};
      const auto kept = [&] {
        return " (log kept: " + std::to_string(recorder.stats().samples) + " samples in " + f.output + ")";
      };
      const auto finish = [&] { stats = recorder.stats(); };
      s.begin_activity(p.decimate);
      if (auto r = s.command(device::ChirpStartCmd{.chirp = p}); !r) {
        const bool refused = r.error().code == link::ErrorCode::kNack;
        finish();
        return fail(r.error().message + (refused ? " (nothing moved)" : ""), refused ? kExitBadInput : kExitLink);
      }
      double last_data_wall = wall_s();
      uint64_t last_count = 0;
      while (!recorder.stats().done) {
        if (InterruptScope::interrupted()) {
          const bool acked = s.stop().has_value();
          (void)writer.close();
          finish();
          return fail(interrupted_message(acked, kept()), kExitInterrupted);
        }
        auto r = s.poll(0.05);
        if (write_error) {
          (void)s.stop();
          finish();
          return fail(write_error->message, kExitBadInput);
        }
        if (!r) {
          (void)writer.comment(apps::link_summary(s.stats()));
          (void)writer.close();
          finish();
          return fail(r.error().message + kept(), r.error().code == link::ErrorCode::kFault ? kExitFault : kExitLink);
        }
        const double now = wall_s();
        if (recorder.stats().samples != last_count) {
          last_count = recorder.stats().samples;
          last_data_wall = now;
        } else if (const auto state = s.reported_state(); now - last_data_wall > 0.3 && state) {
          if (*state == device::State::kIdle) break;
          if (*state == device::State::kFault) {
            (void)writer.close();
            finish();
            return fail(std::string("the device stopped on a fault: ") + device::to_string(s.reported_fault()) + kept(),
                        kExitFault);
          }
        }
        if (now - last_data_wall > 2.0) {
          (void)s.stop();
          (void)writer.close();
          finish();
          return fail("no telemetry from the device on " + s.port() + " for 2 s" + kept(), kExitLink);
        }
      }
      s.end_activity();
      (void)writer.comment(apps::link_summary(s.stats()));
      if (auto r = writer.close(); !r) {
        finish();
        return fail(r.error().message, kExitBadInput);
      }
      finish();
      missing = s.stats().missing_samples;
      if (stats.samples > 0 && last_seq + 1 < plan.planned) {
        missing += (plan.planned - 1 - last_seq + p.decimate - 1) / p.decimate;
      }
    }();
  }
  if (failure) raise(*failure);
  py::dict out;
  out["samples"] = stats.samples;
  out["planned"] = plan.planned;
  out["missing"] = missing;
  out["saturated"] = stats.saturated;
  out["u_min"] = stats.u_min;
  out["u_max"] = stats.u_max;
  out["y_min"] = stats.y_min;
  out["y_max"] = stats.y_max;
  out["max_u_deviation"] = stats.max_u_deviation;
  out["decimate"] = p.decimate;
  return out;
}

py::dict Device::run(const std::string& controller_path, const std::string& reference, std::optional<double> duration_s,
                     const std::string& output, bool force, double tolerance) {
  if (duration_s && (!std::isfinite(*duration_s) || *duration_s < 0.0)) {
    raise("duration_s must be finite and >= 0", kExitUsage);
  }
  auto ctrl = run::load_controller(controller_path);
  if (!ctrl) raise(ctrl.error(), kExitBadInput);
  auto spec = link::parse_reference_spec(reference);
  if (!spec) raise(spec.error().message, kExitUsage);
  if (spec->params.kind == device::ReferenceKind::kTable) {
    raise("reference: file: tables are not supported by Device.run yet (use sea-run)", kExitUsage);
  }
  const double duration = duration_s ? *duration_s : ctrl->scenario.duration_s > 0.0 ? ctrl->scenario.duration_s : 6.0;
  const device::ControllerParams& params = ctrl->params;
  const auto lock = claim();
  link::Session& s = session();

  std::optional<apps::Failure> failure;
  run::RunOutcome outcome;
  run::RunMetrics metrics;
  std::vector<std::string> lines;
  std::string end;
  {
    InterruptScope interrupt;
    py::gil_scoped_release release;
    [&] {
      auto fail = [&](std::string m, int code) { failure = apps::Failure{std::move(m), code}; };
      try {
        make_idle();
      } catch (const FailureError& e) {
        failure = e.failure;
        return;
      }
      auto set = link::upload_controller(s, params);
      if (!set) {
        const bool fault = set.error().code == link::ErrorCode::kFault;
        return fail("the controller was not deployed: " + set.error().message, fault ? kExitFault : kExitLink);
      }
      auto w = io::CsvWriter::create(output, {.overwrite = force});
      if (!w) return fail(w.error().message, w.error().code == io::ErrorCode::kInvalid ? kExitUsage : kExitBadInput);
      io::CsvWriter& writer = *w;
      (void)writer.meta("tool", std::string("sea_toolchain ") + sea::kVersion + " (Python) Device.run");
      (void)writer.meta("started_utc", apps::utc_timestamp());
      (void)writer.meta("controller", controller_path);
      (void)writer.meta("reference", spec->text);
      (void)writer.meta("duration_s", duration > 0.0 ? std::to_string(duration) : "until stopped");
      (void)writer.meta("sample_rate_hz", std::to_string(params.sample_rate_hz));
      (void)writer.meta("port", port_);
      if (port_ == "sim") (void)writer.meta("sim_seed", std::to_string(seed_));
      (void)writer.meta("controller_hash", strf("0x%08x", set->hash()));
      (void)writer.header(run::run_log_columns());
      link::RunRequest req;
      req.reference = spec->params;
      req.reference.duration_s = static_cast<float>(duration);
      req.decimate = 1;
      run::RunLoopOptions lo;
      lo.duration_s = duration;
      lo.sample_rate_hz = params.sample_rate_hz;
      lo.param_hash = set->hash();
      lo.interrupted = InterruptScope::flag();
      run::RunWatcher watcher(s, writer, lo);  // before RUN_START: no frame is missed
      if (auto r = link::start_run(s, *set, req); !r) {
        (void)writer.comment("end: run refused: " + r.error().message);
        (void)writer.close();
        return fail(r.error().message, kExitLink);
      }
      outcome = watcher.watch();
      metrics = run::run_metrics(params, outcome.samples, 1.0 / static_cast<double>(params.sample_rate_hz));
      std::optional<run::Prediction> prediction;
      std::string note;
      if (ctrl->prediction) {
        const std::string diff = run::scenario_difference(ctrl->scenario, spec->params, duration,
                                                          sim_disturbance_ ? &*sim_disturbance_ : nullptr);
        if (!diff.empty()) {
          note = "not compared with the prediction: " + diff;
        } else if (outcome.end != run::RunEnd::kCompleted) {
          note = "not compared with the prediction: the run did not complete";
        } else {
          prediction = ctrl->prediction;
        }
      }
      const run::Comparison cmp = run::compare(metrics, prediction, tolerance);
      lines = run::format_summary(metrics, cmp, prediction);
      if (!note.empty()) lines.push_back("note: " + note);
      if (outcome.missing_samples > 0) {
        lines.push_back("note: " + std::to_string(outcome.missing_samples) +
                        " telemetry samples were lost on the link (the metrics use the samples received)");
      }
      lines.push_back(apps::link_summary(s.stats()));
      if (outcome.wrong_hash_frames > 0) {
        lines.push_back("warning: " + std::to_string(outcome.wrong_hash_frames) +
                        " frames carried another parameter hash than the verified set");
      }
      if (cmp.any_disagreement) {
        lines.push_back(
            "warning: the run differs from sea-design's prediction beyond the tolerance (rows marked "
            "'<- differs'): the plant is not the model, or the scenario differs");
      }
      switch (outcome.end) {
        case run::RunEnd::kCompleted: end = "completed"; break;
        case run::RunEnd::kInterrupted:
          end = "interrupted (Ctrl-C): STOP " + std::string(outcome.stop_acked ? "acknowledged" : "not acknowledged");
          break;
        case run::RunEnd::kFault: end = std::string("fault: ") + device::to_string(outcome.fault); break;
        case run::RunEnd::kLinkLost: end = "link lost: " + outcome.message; break;
      }
      (void)writer.comment("end: " + end);
      for (const auto& l : lines) (void)writer.comment(l);
      (void)writer.close();
      const std::string kept = "; the log is kept in " + output;
      if (outcome.end == run::RunEnd::kInterrupted) {
        return fail(interrupted_message(outcome.stop_acked, " (" + kept.substr(2) + ")"), kExitInterrupted);
      }
      if (outcome.end == run::RunEnd::kFault) {
        return fail("the device stopped on a fault: " + std::string(device::to_string(outcome.fault)) + " (" +
                        outcome.message + ")" + kept,
                    kExitFault);
      }
      if (outcome.end == run::RunEnd::kLinkLost) return fail(outcome.message + kept, kExitLink);
    }();
  }
  if (failure) raise(*failure);
  py::dict out;
  py::dict m;
  const auto names = design::metric_names();
  const auto values = design::metric_values(metrics.metrics);
  for (std::size_t i = 0; i < names.size() && i < values.size(); ++i) m[py::str(names[i])] = values[i];
  m["mean_d_e"] = metrics.mean_d_e;
  m["mean_d_e_steady"] = metrics.mean_d_e_steady;
  out["metrics"] = m;
  out["summary"] = lines;
  out["end"] = end;
  out["samples"] = outcome.samples.size();
  out["missing"] = outcome.missing_samples;
  return out;
}

}  // namespace

void bind_device(py::module_& m) {
  py::class_<Device>(m, "_Device")
      .def(py::init<const std::string&, const std::optional<std::string>&, uint64_t, uint32_t, int, double, bool>(),
           py::arg("port"), py::arg("sim_config"), py::arg("seed"), py::arg("baud"), py::arg("retries"),
           py::arg("reply_timeout_s"), py::arg("clear_fault"))
      .def("info", &Device::info)
      .def("chirp", &Device::chirp, py::arg("output"), py::arg("force"), py::arg("args"))
      .def("run", &Device::run, py::arg("controller_path"), py::arg("reference"), py::arg("duration_s"),
           py::arg("output"), py::arg("force"), py::arg("tolerance"))
      .def("close", &Device::close)
      .def_property_readonly("port", &Device::port);
}

}  // namespace sea::python
