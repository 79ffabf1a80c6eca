#include "sea/io/plant_config_json.hpp"

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <initializer_list>
#include <limits>
#include <nlohmann/json.hpp>
#include <string_view>
#include <vector>

#include "sea/device/device.hpp"
#include "sea/io/atomic_file.hpp"
#include "sea/io/json_text.hpp"
#include "sea/lti/transfer_function.hpp"

namespace sea::io {
namespace {

using nlohmann::json;

// Parses one JSON object, remembering the file and the dotted key path for messages.
class Reader {
 public:
  Reader(const json& obj, std::string origin, std::string prefix)
      : obj_(obj), origin_(std::move(origin)), prefix_(std::move(prefix)) {}

  std::unexpected<Error> bad(std::string_view key, const std::string& what) const {
    return fail(ErrorCode::kInvalid, origin_ + ": key '" + prefix_ + std::string(key) + "': " + what);
  }

  // Every key that does not start with '_' must be one of `known`.
  Result<void> only(std::initializer_list<const char*> known) const {
    for (auto it = obj_.begin(); it != obj_.end(); ++it) {
      const std::string& key = it.key();
      if (!key.empty() && key[0] == '_') continue;
      bool found = false;
      for (const char* k : known) found = found || key == k;
      if (!found) {
        std::string list;
        for (const char* k : known) list += (list.empty() ? "" : ", ") + std::string(k);
        return bad(json_key_text(key), "unknown key (expected one of: " + list + ")");
      }
    }
    return {};
  }

  bool has(const char* key) const { return obj_.contains(key); }

  // A finite number >= lo (or > lo when strict). Absent: *out unchanged.
  Result<void> number(const char* key, double lo, bool strict, double* out) const {
    if (!obj_.contains(key)) return {};
    const json& v = obj_.at(key);
    const std::string expect = std::string("expected a number ") + (strict ? "> " : ">= ") + text(lo);
    if (!v.is_number()) return bad(key, expect + ", got " + v.dump());
    const double x = v.get<double>();
    if (!std::isfinite(x) || (strict ? !(x > lo) : !(x >= lo))) return bad(key, expect + ", got " + v.dump());
    *out = x;
    return {};
  }

  Result<void> any_number(const char* key, double* out) const {
    return number(key, -std::numeric_limits<double>::infinity(), true, out);
  }

  Result<void> integer(const char* key, int64_t lo, int64_t hi, int* out) const {
    if (!obj_.contains(key)) return {};
    const json& v = obj_.at(key);
    const std::string expect =
        "expected an integer " + std::to_string(lo) + ".." + std::to_string(hi) + ", got " + v.dump();
    if (!v.is_number_integer()) return bad(key, expect);
    const auto x = v.get<int64_t>();
    if (x < lo || x > hi) return bad(key, expect);
    *out = static_cast<int>(x);
    return {};
  }

  Result<void> boolean(const char* key, bool* out) const {
    if (!obj_.contains(key)) return {};
    const json& v = obj_.at(key);
    if (!v.is_boolean()) return bad(key, "expected true or false, got " + v.dump());
    *out = v.get<bool>();
    return {};
  }

  Result<void> numbers(const char* key, std::vector<double>* out) const {
    const json& v = obj_.at(key);
    if (!v.is_array()) return bad(key, "expected an array of numbers, got " + v.dump());
    out->clear();
    for (size_t i = 0; i < v.size(); ++i) {
      if (!v[i].is_number()) {
        return bad(std::string(key) + "[" + std::to_string(i) + "]", "expected a number, got " + v[i].dump());
      }
      out->push_back(v[i].get<double>());
    }
    return {};
  }

  // A nested object; absent gives an empty one.
  Result<Reader> object(const char* key) const {
    static const json kEmpty = json::object();
    if (!obj_.contains(key)) return Reader(kEmpty, origin_, prefix_ + key + ".");
    const json& v = obj_.at(key);
    if (!v.is_object()) return bad(key, "expected an object {...}, got " + v.dump());
    return Reader(v, origin_, prefix_ + key + ".");
  }

  const json& raw(const char* key) const { return obj_.at(key); }

 private:
  static std::string text(double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%g", v);
    return buf;
  }

  const json& obj_;
  std::string origin_;
  std::string prefix_;
};

#define SEA_TRY(expr)                                              \
  do {                                                             \
    if (auto r_ = (expr); !r_) return std::unexpected(r_.error()); \
  } while (false)

Result<void> read_model(const Reader& r, plant::PlantConfig* c) {
  SEA_TRY(r.only({"num", "den", "mass_kg", "damping_n_s_per_m", "stiffness_n_per_m", "input_gain_n_per_u",
                  "output_gain_y_per_m"}));
  const bool tf = r.has("num") || r.has("den");
  const bool physical = r.has("mass_kg") || r.has("damping_n_s_per_m") || r.has("stiffness_n_per_m") ||
                        r.has("input_gain_n_per_u") || r.has("output_gain_y_per_m");
  if (tf && physical) {
    return r.bad(r.has("num") ? "num" : "den",
                 "give the model either as num/den or as physical parameters (mass_kg, ...), not both");
  }
  if (tf) {
    if (!r.has("num")) return r.bad("num", "missing (den is given; expected num too, e.g. [0.6945])");
    if (!r.has("den")) return r.bad("den", "missing (num is given; expected den too, e.g. [1, 21.57, 49.95])");
    std::vector<double> num, den;
    SEA_TRY(r.numbers("num", &num));
    SEA_TRY(r.numbers("den", &den));
    auto g = lti::make_transfer_function(num, den);
    if (!g) return r.bad("num", g.error().message);
    const lti::TransferFunction h = g->normalized();
    if (h.order() != 2 || h.num.size() != 1) {
      return r.bad("den",
                   "the simulated SEA is b0 / (s^2 + a1 s + a0): expected num with one coefficient "
                   "and den with three, got a model of order " +
                       std::to_string(h.order()) + " with " + std::to_string(h.num.size() - 1) + " zeros");
    }
    if (h.num(0) == 0.0) return r.bad("num", "b0 is 0: the plant would not respond to u");
    if (h.den(1) < 0.0 || h.den(2) < 0.0) {
      return r.bad("den", "a1 and a0 must be >= 0 (a passive spring-mass-damper), got a1 = " +
                              std::to_string(h.den(1)) + ", a0 = " + std::to_string(h.den(2)));
    }
    const plant::PlantConfig m = plant::PlantConfig::from_transfer_function(h.num(0), h.den(1), h.den(2));
    c->mass_kg = m.mass_kg;
    c->damping_n_s_per_m = m.damping_n_s_per_m;
    c->stiffness_n_per_m = m.stiffness_n_per_m;
    c->input_gain = m.input_gain;
    c->output_gain = m.output_gain;
    return {};
  }
  if (physical) {
    // Unspecified physical parameters keep the paper plant's values.
    SEA_TRY(r.number("mass_kg", 0.0, true, &c->mass_kg));
    SEA_TRY(r.number("damping_n_s_per_m", 0.0, false, &c->damping_n_s_per_m));
    SEA_TRY(r.number("stiffness_n_per_m", 0.0, false, &c->stiffness_n_per_m));
    SEA_TRY(r.any_number("input_gain_n_per_u", &c->input_gain));
    SEA_TRY(r.any_number("output_gain_y_per_m", &c->output_gain));
    if (c->input_gain == 0.0) return r.bad("input_gain_n_per_u", "expected a non-zero number, got 0");
    if (c->output_gain == 0.0) return r.bad("output_gain_y_per_m", "expected a non-zero number, got 0");
  }
  return {};
}

Result<void> read_actuator(const Reader& r, plant::PlantConfig* c) {
  SEA_TRY(r.only({"u_max", "coulomb_friction_n", "friction_substep_s", "fast_mode_hz", "fast_mode_damping"}));
  SEA_TRY(r.number("u_max", 0.0, false, &c->u_max));
  SEA_TRY(r.number("coulomb_friction_n", 0.0, false, &c->coulomb_friction_n));
  SEA_TRY(r.number("friction_substep_s", 0.0, true, &c->friction_substep_s));
  SEA_TRY(r.number("fast_mode_hz", 0.0, false, &c->fast_mode_hz));
  SEA_TRY(r.number("fast_mode_damping", 0.0, true, &c->fast_mode_damping));
  return {};
}

Result<void> read_sensor(const Reader& r, plant::PlantConfig* c) {
  SEA_TRY(r.only({"noise_std_y", "adc_bits", "adc_range_y", "one_sample_delay"}));
  SEA_TRY(r.number("noise_std_y", 0.0, false, &c->noise_std));
  SEA_TRY(r.integer("adc_bits", 0, 24, &c->adc_bits));
  SEA_TRY(r.number("adc_range_y", 0.0, false, &c->adc_range));
  SEA_TRY(r.boolean("one_sample_delay", &c->one_sample_delay));
  if (c->adc_bits > 0 && !(c->adc_range > 0.0)) {
    return r.bad("adc_range_y", "expected a number > 0 when adc_bits > 0 (the ADC's full span in y units)");
  }
  return {};
}

Result<void> read_disturbance(const Reader& r, plant::DisturbanceConfig* d) {
  SEA_TRY(r.only({"kind", "amplitude", "start_s", "duration_s", "frequency_hz", "hold_s", "during_chirp"}));
  if (r.has("kind")) {
    const json& v = r.raw("kind");
    const std::string expect = "expected \"none\", \"step\", \"sine\" or \"random\", got " + v.dump();
    if (!v.is_string()) return r.bad("kind", expect);
    const std::string kind = v.get<std::string>();
    if (kind == "none") {
      d->kind = plant::DisturbanceKind::kNone;
    } else if (kind == "step") {
      d->kind = plant::DisturbanceKind::kStep;
    } else if (kind == "sine") {
      d->kind = plant::DisturbanceKind::kSine;
    } else if (kind == "random") {
      d->kind = plant::DisturbanceKind::kRandom;
    } else {
      return r.bad("kind", expect);
    }
  }
  SEA_TRY(r.any_number("amplitude", &d->amplitude));
  SEA_TRY(r.number("start_s", 0.0, false, &d->start_s));
  SEA_TRY(r.number("duration_s", 0.0, false, &d->duration_s));
  SEA_TRY(r.number("frequency_hz", 0.0, false, &d->frequency_hz));
  SEA_TRY(r.number("hold_s", 0.0, true, &d->hold_s));
  SEA_TRY(r.boolean("during_chirp", &d->during_chirp));
  if (d->kind == plant::DisturbanceKind::kSine && !(d->frequency_hz > 0.0)) {
    return r.bad("frequency_hz", "expected a number > 0 for a \"sine\" disturbance");
  }
  return {};
}

Result<void> read_device(const Reader& r, SimDeviceLimits* dev) {
  SEA_TRY(r.only({"u_max", "y_max", "watchdog_ms", "max_sample_rate_hz"}));
  SEA_TRY(r.number("u_max", 0.0, true, &dev->u_max));
  SEA_TRY(r.number("y_max", 0.0, true, &dev->y_max));
  // The range SET_LIMITS accepts, so a config can always be restored over the wire.
  SEA_TRY(r.integer("watchdog_ms", device::kMinWatchdogMs, device::kMaxWatchdogMs, &dev->watchdog_ms));
  SEA_TRY(r.integer("max_sample_rate_hz", 1, 1000000, &dev->max_sample_rate_hz));
  return {};
}

std::string line_column(const std::string& text, size_t byte) {
  size_t line = 1, col = 1;
  for (size_t i = 0; i < byte && i < text.size(); ++i) {
    if (text[i] == '\n') {
      ++line;
      col = 1;
    } else {
      ++col;
    }
  }
  return "line " + std::to_string(line) + ", column " + std::to_string(col);
}

}  // namespace

Result<SimConfig> parse_sim_config(const std::string& text, const std::string& origin) {
  json doc;
  if (const auto e = parse_json_text(text, doc)) {
    if (!e->syntax) return fail(ErrorCode::kParse, origin + ": not valid JSON: " + e->what);  // e.g. 1e99999
    // e->byte is 1-based and points just past the offending character.
    const size_t at = e->byte > 0 ? e->byte - 1 : 0;
    return fail(ErrorCode::kParse, origin + ": not valid JSON at " + line_column(text, at));
  }
  if (!doc.is_object()) {
    return fail(ErrorCode::kInvalid, origin + ": expected a JSON object {...} at the top level");
  }
  const Reader top(doc, origin, "");
  SEA_TRY(top.only({"format", "version", "model", "actuator", "sensor", "disturbance", "device"}));
  if (top.has("format")) {
    const json& f = top.raw("format");
    if (!f.is_string() || f.get<std::string>() != kSimConfigFormat) {
      return top.bad("format", std::string("expected \"") + kSimConfigFormat + "\", got " + f.dump());
    }
  }
  if (top.has("version")) {
    int version = 0;
    SEA_TRY(top.integer("version", 1, 1000000, &version));
    if (version != kSimConfigVersion) {
      return top.bad("version", "this tool reads version " + std::to_string(kSimConfigVersion) + ", got " +
                                    std::to_string(version));
    }
  }
  SimConfig cfg;
  auto model = top.object("model");
  if (!model) return std::unexpected(model.error());
  SEA_TRY(read_model(*model, &cfg.plant));
  auto actuator = top.object("actuator");
  if (!actuator) return std::unexpected(actuator.error());
  SEA_TRY(read_actuator(*actuator, &cfg.plant));
  auto sensor = top.object("sensor");
  if (!sensor) return std::unexpected(sensor.error());
  SEA_TRY(read_sensor(*sensor, &cfg.plant));
  auto disturbance = top.object("disturbance");
  if (!disturbance) return std::unexpected(disturbance.error());
  SEA_TRY(read_disturbance(*disturbance, &cfg.plant.disturbance));
  auto device = top.object("device");
  if (!device) return std::unexpected(device.error());
  SEA_TRY(read_device(*device, &cfg.device));
  // The per-key checks above should leave nothing for validate() to find; it is the safety net that
  // keeps the reader and PlantConfig's rules from drifting apart.
  if (auto v = cfg.plant.validate(); !v) {
    return fail(ErrorCode::kInvalid, origin + ": " + v.error().message);
  }
  return cfg;
}

Result<SimConfig> read_sim_config(const std::string& path) {
  auto text = read_file(path);
  if (!text) return std::unexpected(text.error());
  return parse_sim_config(*text, path);
}

Result<plant::PlantConfig> read_plant_config(const std::string& path) {
  auto cfg = read_sim_config(path);
  if (!cfg) return std::unexpected(cfg.error());
  return cfg->plant;
}

}  // namespace sea::io
