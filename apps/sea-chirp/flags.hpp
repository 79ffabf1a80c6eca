// sea-chirp's command line: the flags, and the chirp they describe (the config file, then the flags over it,
// checked before anything is sent).
#pragma once

#include <CLI/CLI.hpp>
#include <cstdint>
#include <expected>
#include <optional>
#include <string>
#include <vector>

#include "common/flag_groups.hpp"
#include "common/tool.hpp"
#include "sea/device/chirp.hpp"
#include "sea/io/chirp_config_json.hpp"

namespace sea::chirp_app {

struct ChirpFlags {
  apps::DeviceFlags device;  // --port, --baud (over the config's), --sim-config, ... (common/flag_groups.hpp)
  std::string config_path;
  std::string output;
  std::string plot_path;
  bool force = false, list_ports = false, dry_run = false, quiet = false, strict = false;
  std::optional<double> f0, f1, duration, offset, fade, settle;
  // --amplitude: a number (u units) or "auto" (probe for it: auto_amplitude.hpp).
  std::optional<std::string> amplitude;
  // --amplitudes A1,A2[,...]: the same sweep once per amplitude, into one log with a sweep column.
  std::string amplitudes;
  double pause_s = 1.0;  // --pause-s: the device idle between sweeps (and probes), so each starts at rest
  // --amplitude auto: the probe's stopping rules and bursts (auto_amplitude.hpp).
  double auto_target = 0.5;          // share of the device's y_max the largest |y| is aimed at
  double auto_snr = 0.0;             // y response / noise std that is enough (0: no SNR rule)
  std::optional<double> auto_start;  // first probe amplitude (default u_max / 1000)
  double auto_burst_s = 2.0;         // length of each burst (a chirp over the band, then a step hold)
  std::optional<uint32_t> rate;
  std::optional<uint16_t> repeat, decimate;
};

// Adds every flag to `app`, storing into `f` (which must outlive the parse).
void add_chirp_flags(CLI::App& app, ChirpFlags& f);

// The chirp to run: the config file, then the flags over it, checked before anything is sent.
struct Plan {
  sea::io::ChirpConfig cfg;
  std::string decimate_auto;  // why the log is decimated automatically ("" when it is not)
  uint64_t planned = 0;       // samples of the whole excitation (of one sweep with --amplitudes)
  // --amplitudes: one device chirp per amplitude, in this order (empty: one chirp at cfg.chirp.amplitude, the
  // log of today without a sweep column).
  std::vector<float> amplitudes;
  bool amplitude_auto = false;      // --amplitude auto: cfg.chirp.amplitude is chosen by the probe on the device
  std::string amplitude_auto_note;  // the probe's line (the log's `# amplitude_auto:`), once it chose
};

// Reads the config (the default one when none is named), applies the flags, decimates automatically when the
// baud rate cannot carry every sample (and says so on stderr), validates the chirp and checks the output.
// Errors: a bad config or chirp (exit 3), no output or one that exists without --force, a bad --amplitude /
// --amplitudes / --pause-s / --auto-* value (exit 2).
std::expected<Plan, apps::Failure> plan_from(ChirpFlags& f);

// The smallest decimation whose telemetry a serial link of `baud` carries.
uint64_t decimation_for_baud(uint32_t rate_hz, uint32_t baud);

// "%.*g" of v (4 significant digits by default), for messages.
std::string fmt(double v, int precision = 4);

}  // namespace sea::chirp_app
