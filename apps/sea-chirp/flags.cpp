#include "flags.hpp"

#include <charconv>
#include <cmath>
#include <filesystem>
#include <iostream>

#include "common/default_config.hpp"
#include "common/exit_codes.hpp"
#include "common/failure.hpp"
#include "sea/base/format.hpp"
#include "sea/io/atomic_file.hpp"

namespace sea::chirp_app {
namespace {

using apps::Failure;
using apps::kExitBadInput;
using apps::kExitUsage;

// What a user should read for a refused chirp, in the config's words.
std::string chirp_problem(const device::ChirpParams& p, device::ChirpError e) {
  using device::ChirpError;
  const std::string nyquist = fmt(p.sample_rate_hz / 2.0);
  switch (e) {
    case ChirpError::kOk: return "ok";
    case ChirpError::kNonFinite: return "a chirp parameter is not a finite number";
    case ChirpError::kBadSampleRate: return "rate_hz must be positive";
    case ChirpError::kBadFrequency:
      return "f0_hz " + fmt(p.f0_hz) + " and f1_hz " + fmt(p.f1_hz) +
             " must be >= 0 and below Nyquist (rate_hz / 2 = " + nyquist + " Hz)";
    case ChirpError::kBadDuration: return "duration_s " + fmt(p.duration_s) + " must be positive";
    case ChirpError::kBadAmplitude: return "amplitude " + fmt(p.amplitude) + " must be >= 0";
    case ChirpError::kBadFade: return "fade_s " + fmt(p.fade_s) + " must be between 0 and duration_s / 2";
    case ChirpError::kBadSettle: return "settle_s " + fmt(p.settle_s) + " must be >= 0";
    case ChirpError::kBadDecimate: return "decimate must be >= 1";
    case ChirpError::kBadRepeat: return "repeat must be >= 1";
    case ChirpError::kTooLong: return "the excitation is too long (more than 2^31 samples)";
  }
  return device::to_string(e);
}

// A number >= 0 (u units), finite.
std::expected<float, std::string> parse_amplitude(const std::string& text) {
  double v = 0.0;
  const char* end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), end, v);
  if (ec != std::errc() || ptr != end || !std::isfinite(v) || v < 0.0 || v > 1e30) {
    return std::unexpected("expected a number >= 0 or 'auto', got '" + text + "'");
  }
  return static_cast<float>(v);
}

// "50,200[,...]": 1 to kMaxSweeps amplitudes, each > 0.
constexpr std::size_t kMaxSweeps = 16;
std::expected<std::vector<float>, std::string> parse_amplitudes(const std::string& text) {
  std::vector<float> out;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = text.find(',', start);
    const std::string item = text.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    auto a = parse_amplitude(item);
    if (!a || *a <= 0.0f) return std::unexpected("expected amplitudes > 0 separated by commas, got '" + text + "'");
    out.push_back(*a);
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  if (out.size() > kMaxSweeps) {
    return std::unexpected("at most " + std::to_string(kMaxSweeps) + " amplitudes, got " + std::to_string(out.size()));
  }
  return out;
}

}  // namespace

// A chirp frame is at most 23 bytes, 230 bits with start and stop bits, plus 5 % for replies and heartbeats.
uint64_t decimation_for_baud(uint32_t rate_hz, uint32_t baud) {
  const double bits_per_s = 230.0 * 1.05 * rate_hz;
  return static_cast<uint64_t>(std::ceil(bits_per_s / baud));
}

std::string fmt(double v, int precision) { return sea::strf("%.*g", precision, v); }

void add_chirp_flags(CLI::App& app, ChirpFlags& f) {
  apps::add_device_flags(app, f.device);
  app.add_option("--config", f.config_path,
                 "chirp config (default configs/chirp.json if present, else built-in defaults)");
  apps::add_output_flags(app, f.output, f.force, "log file to write (CSV)");
  app.add_flag("--list-ports", f.list_ports, "list serial ports (USB vendor/product/serial) and exit");
  app.add_flag("--dry-run", f.dry_run, "write the planned excitation t,u to the output; no device");
  app.add_option("--f0-hz", f.f0, "start frequency (Hz)");
  app.add_option("--f1-hz", f.f1, "end frequency (Hz, below rate/2)");
  app.add_option("--duration-s", f.duration, "length of one sweep (s)");
  auto* amplitude = app.add_option("--amplitude", f.amplitude,
                                   "chirp amplitude (u units), or 'auto': probe with short bursts from a small "
                                   "amplitude up until |y| reaches --auto-target of the device's y_max");
  app.add_option("--amplitudes", f.amplitudes,
                 "A1,A2[,...]: record the same sweep at each amplitude into one log (a 'sweep' column, 0-based), "
                 "for sea-identify's linearity check")
      ->excludes(amplitude)
      ->type_name("A1,A2");
  app.add_option("--pause-s", f.pause_s,
                 "device idle between sweeps and probe bursts, so each starts at rest (s, "
                 "default 1)");
  app.add_option("--auto-target", f.auto_target,
                 "--amplitude auto: aim the largest |y| at this share of the device's y_max (default 0.5)");
  app.add_option("--auto-snr", f.auto_snr,
                 "--amplitude auto: also stop once y's response is this many times its noise std (default 0: off)");
  app.add_option("--auto-start", f.auto_start, "--amplitude auto: first probe amplitude (default u_max / 1000)");
  app.add_option(
      "--auto-burst-s", f.auto_burst_s,
      "--amplitude auto: length of each probe burst: a chirp over the sweep's band, then a step held "
      "as long (s, default 2: the paper's plant settles to 99.8 % of its static gain in 2 s, to 93 % in 1 s)");
  app.add_option("--offset", f.offset, "constant added to u (u units)");
  app.add_option("--rate-hz", f.rate, "device sample rate (Hz)");
  app.add_option("--fade-s", f.fade, "raised-cosine fade at both ends of each sweep (s)");
  app.add_option("--settle-s", f.settle, "time at offset before the sweep (s)");
  app.add_option("--repeat", f.repeat, "number of sweeps");
  app.add_option("--decimate", f.decimate,
                 "log every N-th sample (slow links; without it, chosen automatically when --baud cannot "
                 "carry every sample)");
  apps::add_quiet_flag(app, f.quiet);
  app.add_flag("--strict", f.strict, "exit non-zero when samples are missing (4) or saturated (3)");
  app.add_option("--plot", f.plot_path, "also draw u and y over t into this PNG (gnuplot)");
}

std::expected<Plan, Failure> plan_from(ChirpFlags& f) {
  Plan plan;
  auto fail = [](std::string m, int code) { return std::unexpected(Failure{std::move(m), code}); };
  io::ChirpConfig& cfg = plan.cfg;
  if (f.config_path.empty()) f.config_path = apps::default_config_path("chirp.json");
  if (!f.config_path.empty()) {
    auto c = io::read_chirp_config(f.config_path);
    if (!c) return fail(c.error().message, kExitBadInput);
    cfg = *c;
  }
  auto& p = cfg.chirp;
  if (f.f0) p.f0_hz = static_cast<float>(*f.f0);
  if (f.f1) p.f1_hz = static_cast<float>(*f.f1);
  if (f.duration) p.duration_s = static_cast<float>(*f.duration);
  if (f.amplitude) {
    if (*f.amplitude == "auto") {
      plan.amplitude_auto = true;
    } else {
      auto a = parse_amplitude(*f.amplitude);
      if (!a) return fail("--amplitude: " + a.error(), kExitUsage);
      p.amplitude = *a;
    }
  }
  if (!f.amplitudes.empty()) {
    auto list = parse_amplitudes(f.amplitudes);
    if (!list) return fail("--amplitudes: " + list.error(), kExitUsage);
    if (list->size() > 1) plan.amplitudes = *list;
    p.amplitude = list->front();  // one amplitude: today's log, as --amplitude A
  }
  if (!(f.pause_s >= 0.0 && f.pause_s <= 600.0)) {
    return fail("--pause-s: expected 0..600 s, got " + fmt(f.pause_s), kExitUsage);
  }
  if (plan.amplitude_auto) {
    if (!(f.auto_target > 0.0 && f.auto_target < 1.0)) {
      return fail("--auto-target: expected a share of y_max in (0, 1), got " + fmt(f.auto_target), kExitUsage);
    }
    if (!(f.auto_snr >= 0.0 && std::isfinite(f.auto_snr))) {
      return fail("--auto-snr: expected a ratio >= 0 (0: off), got " + fmt(f.auto_snr), kExitUsage);
    }
    if (f.auto_start && !(*f.auto_start > 0.0 && std::isfinite(*f.auto_start))) {
      return fail("--auto-start: expected an amplitude > 0, got " + fmt(*f.auto_start), kExitUsage);
    }
    if (!(f.auto_burst_s >= 0.05 && f.auto_burst_s <= 60.0)) {
      return fail("--auto-burst-s: expected 0.05..60 s, got " + fmt(f.auto_burst_s), kExitUsage);
    }
  }
  if (f.offset) p.offset = static_cast<float>(*f.offset);
  if (f.fade) p.fade_s = static_cast<float>(*f.fade);
  if (f.settle) p.settle_s = static_cast<float>(*f.settle);
  if (f.rate) p.sample_rate_hz = *f.rate;
  if (f.repeat) p.repeat = *f.repeat;
  if (f.decimate) p.decimate = *f.decimate;
  if (f.device.baud) cfg.baud = *f.device.baud;
  // Automatic decimation: without --decimate, a serial link whose baud rate cannot carry one frame per sample
  // gets the smallest decimation that fits instead of losing samples at random; the log's metadata says so.
  // (At the default 921600 baud a 1 kHz chirp fits: sea-sim and the emulated board are not decimated.)
  std::string& decimate_auto = plan.decimate_auto;
  if (!f.decimate && p.decimate == 1 && f.device.port != "sim") {
    if (const uint64_t needed = decimation_for_baud(p.sample_rate_hz, cfg.baud); needed > 1 && needed <= 65535) {
      p.decimate = static_cast<uint16_t>(needed);
      decimate_auto = std::to_string(needed) + " (" + std::to_string(p.sample_rate_hz) +
                      " Hz of chirp frames does not fit " + std::to_string(cfg.baud) + " baud)";
      std::cerr << "sea-chirp: logging 1 sample in " << needed << ": " << decimate_auto << "; --decimate overrides\n";
    }
  }
  if (const auto e = device::validate(p); e != device::ChirpError::kOk) {
    return fail("invalid chirp: " + chirp_problem(p, e) + " (nothing was sent)", kExitBadInput);
  }
  if (f.output.empty()) return fail("no output file: give -o LOG.csv", kExitUsage);
  if (auto c = io::check_output_stream(f.output, f.force); !c)
    return fail(c.error().message, apps::exit_code(c.error().code));
  plan.planned = device::chirp_sample_count(p);
  return plan;
}

}  // namespace sea::chirp_app
