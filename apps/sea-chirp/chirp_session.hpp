// sea-chirp's recording on a session that is open: the device made ready (prepare_device, or sea-chirp's
// apps::open_device and check_chirp_limits), the log's metadata and
// file (open_log), and CHIRP_START with the telemetry loop until the chirp ends (record_chirp: the last sample,
// Ctrl-C, a fault, a device that stopped early or went silent, a lost link, a log write that failed;
// common/activity.hpp), the log closed with its `# end:` line. sea-chirp's main and the Python module's
// Device.chirp (apps/python) both record through these functions: one mechanism, the same log, the same ending
// and the same exit code (chirp_failure) for the same events.
#pragma once

#include <csignal>
#include <cstdint>
#include <expected>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "chirp_recorder.hpp"
#include "common/activity.hpp"
#include "common/device_log.hpp"
#include "common/tool.hpp"
#include "flags.hpp"
#include "sea/device/protocol.hpp"
#include "sea/io/chirp_config_json.hpp"
#include "sea/link/bringup.hpp"
#include "sea/link/session.hpp"

namespace sea::chirp_app {

// The chirp's metadata through `meta(key, value)` (a CsvWriter for the dry run, the DeviceLog for a recording).
// `amplitudes` (--amplitudes): chirp_amplitude lists them, comma-separated, in sweep order.
void write_chirp_meta(const std::function<void(const std::string&, const std::string&)>& meta,
                      const io::ChirpConfig& cfg, const std::vector<float>& amplitudes = {});
// "50,200": the shortest text of each float, comma-separated.
std::string amplitude_list(const std::vector<float>& amplitudes);

// The chirp against the limits the device gave in its INFO: a rate above its maximum refused before anything
// moves (exit 3); |offset| + amplitude above its u_max warned on stderr (the peaks will saturate).
std::expected<void, apps::Failure> check_chirp_limits(const device::InfoMsg& info, const device::ChirpParams& p);

// The bring-up on a session already open (link/bringup.hpp: HELLO, an activity stopped, the latched-fault policy,
// `policy.clear_fault` from --clear-fault), then check_chirp_limits. The note of a cleared fault on stderr
// without --quiet; a bring-up failure's message ends with "; <output> was not touched".
std::expected<device::InfoMsg, apps::Failure> prepare_device(link::Session& session, const ChirpFlags& f,
                                                             const device::ChirpParams& p,
                                                             const link::BringupPolicy& policy);

// The log's metadata (`tool`, device, chirp), then the file itself: the device has answered. With --amplitudes
// (plan.amplitudes) the header ends with the `sweep` column and the metadata say how many sweeps there are.
io::Result<void> open_log(apps::DeviceLog& log, const std::string& tool, const ChirpFlags& f, const Plan& plan,
                          const link::Session& session, const device::InfoMsg& info);

struct ChirpRecording {
  apps::ActivityEnd end;
  std::vector<std::string> closing;  // the log's closing lines after `# end:` (samples, link)
  uint64_t rows = 0;                 // samples in the log
  double wall_elapsed_s = 0.0;
};

// What a caller adds to the recording loop (each may be empty).
struct ChirpHooks {
  // Polled between reads: why to stop now ("Ctrl-C", "stopped from the view"), nullptr to go on.
  std::function<const char*()> stop_requested;
  std::function<void(const device::TelemetryChirpMsg&)> on_sample;     // after the row is written (the view)
  std::function<void(const RecorderStats&, uint32_t seq)> after_poll;  // after each poll (progress, view status)
  // The ending, once the device was sent STOP and before the log is closed, with the last sample's seq.
  std::function<void(const apps::ActivityEnd&, uint32_t last_seq)> on_end;
};

// One chirp activity: CHIRP_START with `p` and the loop until it ends, each sample through `recorder` (whose log,
// when `log` is given, is checked for write errors); whatever the end, the actuator is sent to zero while the link
// works. The log is not closed (record_chirp and the sweeps do it). Errors: CHIRP_START failed or was refused.
struct ChirpActivity {
  apps::ActivityEnd end;
  double wall_elapsed_s = 0.0;
  uint32_t last_seq = 0;
};
std::expected<ChirpActivity, apps::Failure> run_chirp(link::Session& session, apps::DeviceLog* log,
                                                      ChirpRecorder& recorder, const device::ChirpParams& p,
                                                      const ChirpHooks& hooks);

// The device idle for `pause_s` on the transport's clock (simulated for --port sim), the link read meanwhile, so the
// actuator comes to rest before the next activity. nullopt when it rested; else why not (a FAULT frame, a lost link:
// end_from_poll_error; hooks.stop_requested: interrupted).
std::optional<apps::ActivityEnd> rest(link::Session& session, double pause_s, const ChirpHooks& hooks);

// CHIRP_START and the loop until the chirp ends, into `log` (open) through `recorder`; whatever the end, the
// actuator is sent to zero while the link works and the log is closed with `# end: ...` and the closing lines.
// Errors: CHIRP_START failed or was refused (the log closed "not started: ..."); a plan with --amplitudes or
// --amplitude auto (sweeps.hpp, auto_amplitude.hpp run those; exit 2).
std::expected<ChirpRecording, apps::Failure> record_chirp(link::Session& session, apps::DeviceLog& log,
                                                          ChirpRecorder& recorder, const Plan& plan,
                                                          const ChirpHooks& hooks);

// A recording that did not complete as the tools report it: "the chirp did not complete: ...", "the device went
// silent: ...", ... with the log kept, and the exit code of its end (activity.hpp). An interruption's message is
// "interrupted: <reason> (...)", code 130.
apps::Failure chirp_failure(const ChirpRecording& rec, const std::string& output);

}  // namespace sea::chirp_app
