#include "design_config.hpp"

#include <cmath>
#include <fstream>
#include <initializer_list>
#include <nlohmann/json.hpp>
#include <sstream>

#include "sea/io/json_text.hpp"

namespace sea::design_app {
namespace {

using nlohmann::json;

struct Ctx {
  std::string origin;
  std::string error;
  bool ok() const { return error.empty(); }
  void bad(const std::string& key, const std::string& what) {
    if (error.empty()) error = origin + ": key '" + key + "': " + what;
  }
};

void only(Ctx& c, const json& obj, const std::string& prefix, std::initializer_list<const char*> known) {
  if (!obj.is_object()) {
    c.bad(prefix.empty() ? "(top)" : prefix.substr(0, prefix.size() - 1), "expected an object");
    return;
  }
  for (const auto& [key, value] : obj.items()) {
    if (!key.empty() && key[0] == '_') continue;
    bool found = false;
    std::string list;
    for (const char* k : known) {
      found = found || key == k;
      list += (list.empty() ? "" : ", ") + std::string(k);
    }
    if (!found) c.bad(prefix + sea::io::json_key_text(key), "unknown key (expected one of: " + list + ")");
  }
}

void number(Ctx& c, const json& obj, const char* key, const std::string& prefix, double* out, double lo = -1e300,
            double hi = 1e300) {
  if (!c.ok() || !obj.contains(key)) return;
  const json& v = obj.at(key);
  if (!v.is_number() || !std::isfinite(v.get<double>())) {
    c.bad(prefix + key, "expected a number, got " + v.dump());
    return;
  }
  const double d = v.get<double>();
  if (d < lo || d > hi) {
    c.bad(prefix + key, "expected a number in [" + json(lo).dump() + ", " + json(hi).dump() + "], got " + v.dump());
    return;
  }
  *out = d;
}

void integer(Ctx& c, const json& obj, const char* key, const std::string& prefix, int* out, int lo, int hi) {
  double d = *out;
  number(c, obj, key, prefix, &d, lo, hi);
  if (c.ok() && d != std::floor(d)) c.bad(prefix + key, "expected an integer");
  *out = static_cast<int>(d);
}

void boolean(Ctx& c, const json& obj, const char* key, const std::string& prefix, bool* out) {
  if (!c.ok() || !obj.contains(key)) return;
  if (!obj.at(key).is_boolean()) {
    c.bad(prefix + key, "expected true or false, got " + obj.at(key).dump());
    return;
  }
  *out = obj.at(key).get<bool>();
}

void text(Ctx& c, const json& obj, const char* key, const std::string& prefix, std::string* out,
          std::initializer_list<const char*> allowed) {
  if (!c.ok() || !obj.contains(key)) return;
  const json& v = obj.at(key);
  std::string list;
  for (const char* a : allowed) list += (list.empty() ? "" : ", ") + std::string("\"") + a + "\"";
  if (!v.is_string()) {
    c.bad(prefix + key, "expected one of " + list + ", got " + v.dump());
    return;
  }
  for (const char* a : allowed) {
    if (v.get<std::string>() == a) {
      *out = a;
      return;
    }
  }
  c.bad(prefix + key, "expected one of " + list + ", got " + v.dump());
}

// Poles as numbers (real) or [re, im] pairs.
void poles(Ctx& c, const json& obj, const char* key, const std::string& prefix,
           std::vector<std::complex<double>>* out) {
  if (!c.ok() || !obj.contains(key)) return;
  const json& v = obj.at(key);
  if (!v.is_array()) {
    c.bad(prefix + key, "expected an array of poles (numbers or [re, im] pairs)");
    return;
  }
  out->clear();
  for (size_t i = 0; i < v.size(); ++i) {
    const json& p = v[i];
    if (p.is_number()) {
      out->emplace_back(p.get<double>(), 0.0);
    } else if (p.is_array() && p.size() == 2 && p[0].is_number() && p[1].is_number()) {
      out->emplace_back(p[0].get<double>(), p[1].get<double>());
    } else {
      c.bad(prefix + key + "[" + std::to_string(i) + "]", "expected a number or [re, im], got " + p.dump());
      return;
    }
  }
}

const json* object(Ctx& c, const json& obj, const char* key, const std::string& prefix) {
  if (!c.ok() || !obj.contains(key)) return nullptr;
  if (!obj.at(key).is_object()) {
    c.bad(prefix + key, "expected an object");
    return nullptr;
  }
  return &obj.at(key);
}

design::Scenario parse_scenario(Ctx& c, const json& s, const std::string& prefix) {
  design::Scenario sc;
  only(c, s, prefix, {"name", "duration_s", "disturbance", "reference", "noise_std_y", "measurement", "seed"});
  if (s.contains("name")) {
    if (!s.at("name").is_string())
      c.bad(prefix + "name", "expected a string");
    else
      sc.name = s.at("name").get<std::string>();
  }
  number(c, s, "duration_s", prefix, &sc.duration_s, 0.01, 3600.0);
  number(c, s, "noise_std_y", prefix, &sc.noise_std, 0.0);
  std::string meas = sc.full_state ? "full-state" : "y";
  text(c, s, "measurement", prefix, &meas, {"full-state", "y"});
  sc.full_state = meas == "full-state";
  double seed = 1.0;
  number(c, s, "seed", prefix, &seed, 0.0, 1e15);
  sc.seed = static_cast<uint64_t>(seed);
  if (const json* d = object(c, s, "disturbance", prefix)) {
    const std::string p = prefix + "disturbance.";
    only(c, *d, p, {"kind", "amplitude", "start_s", "duration_s", "frequency_hz", "hold_s"});
    std::string kind = "step";
    text(c, *d, "kind", p, &kind, {"none", "step", "sine", "random"});
    sc.disturbance.kind = kind == "none"   ? plant::DisturbanceKind::kNone
                          : kind == "step" ? plant::DisturbanceKind::kStep
                          : kind == "sine" ? plant::DisturbanceKind::kSine
                                           : plant::DisturbanceKind::kRandom;
    number(c, *d, "amplitude", p, &sc.disturbance.amplitude);
    number(c, *d, "start_s", p, &sc.disturbance.start_s, 0.0);
    number(c, *d, "duration_s", p, &sc.disturbance.duration_s, 0.0);
    number(c, *d, "frequency_hz", p, &sc.disturbance.frequency_hz, 0.0);
    number(c, *d, "hold_s", p, &sc.disturbance.hold_s, 1e-6);
  }
  if (const json* r = object(c, s, "reference", prefix)) {
    const std::string p = prefix + "reference.";
    only(c, *r, p, {"amplitude_y", "start_s"});
    number(c, *r, "amplitude_y", p, &sc.reference_amplitude);
    number(c, *r, "start_s", p, &sc.reference_start_s, 0.0);
  }
  return sc;
}

}  // namespace

DesignConfig default_design_config() {
  DesignConfig c;
  c.options.u_max = 800.0;
  c.options.y_max = 9.0;
  design::Scenario paper = design::paper_scenario();
  paper.name = "paper";
  design::Scenario y_only = paper;
  y_only.name = "paper, y measured";
  y_only.full_state = false;
  c.scenarios = {paper, y_only};
  return c;
}

std::expected<DesignConfig, std::string> parse_design_config(const std::string& text_in, const std::string& origin) {
  json j;
  if (const auto e = sea::io::parse_json_text(text_in, j)) {  // also a number too large for a double (1e99999)
    return std::unexpected(origin + ": not valid JSON: " + e->what);
  }
  DesignConfig cfg = default_design_config();
  design::DesignOptions& o = cfg.options;
  Ctx c{origin, ""};
  only(c, j, "",
       {"format", "version", "nominal", "estimator", "ismc", "d_max", "dob", "robustness", "limits", "scenarios",
        "prediction", "tune"});
  if (c.ok() && j.contains("format") && j.at("format") != "sea-design") c.bad("format", "expected \"sea-design\"");
  if (c.ok() && j.contains("version") && j.at("version") != 1) c.bad("version", "expected 1");
  if (const json* n = object(c, j, "nominal", "")) {
    only(c, *n, "nominal.", {"poles_rad_s", "sample_rate_hz"});
    poles(c, *n, "poles_rad_s", "nominal.", &o.poles);
    number(c, *n, "sample_rate_hz", "nominal.", &o.sample_rate_hz, 1.0, 1e6);
  }
  if (const json* e = object(c, j, "estimator", "")) {
    const std::string p = "estimator.";
    only(c, *e, p, {"kind", "observer_poles_rad_s", "observer_pole_factor", "derivative_cutoff_hz"});
    std::string kind = "observer";
    text(c, *e, "kind", p, &kind, {"observer", "derivative"});
    o.estimator = kind == "observer" ? device::Estimator::kObserver : device::Estimator::kFilteredDerivative;
    poles(c, *e, "observer_poles_rad_s", p, &o.observer_poles);
    number(c, *e, "observer_pole_factor", p, &o.observer_pole_factor, 1.0, 1000.0);
    number(c, *e, "derivative_cutoff_hz", p, &o.derivative_cutoff_hz, 1e-3);
  }
  if (const json* s = object(c, j, "ismc", "")) {
    const std::string p = "ismc.";
    only(c, *s, p, {"enabled", "switching", "boundary_layer"});
    boolean(c, *s, "enabled", p, &o.ismc);
    std::string sw = "sign";
    text(c, *s, "switching", p, &sw, {"sign", "saturation", "implicit"});
    o.switching = sw == "sign"         ? device::Switching::kSign
                  : sw == "saturation" ? device::Switching::kSaturation
                                       : device::Switching::kImplicit;
    number(c, *s, "boundary_layer", p, &o.boundary_layer, 0.0);
  }
  if (const json* d = object(c, j, "d_max", "")) {
    const std::string p = "d_max.";
    only(c, *d, p, {"policy", "fixed_u", "dob_ratio", "floor_u"});
    std::string pol = "dob-ratio";
    text(c, *d, "policy", p, &pol, {"fixed", "dob-ratio"});
    o.dmax_policy = pol == "fixed" ? device::DmaxPolicy::kFixed : device::DmaxPolicy::kDobRatio;
    number(c, *d, "fixed_u", p, &o.d_max, 0.0);
    number(c, *d, "dob_ratio", p, &o.dob_ratio, 0.0);
    number(c, *d, "floor_u", p, &o.d_floor, 0.0);
  }
  if (const json* d = object(c, j, "dob", "")) {
    const std::string p = "dob.";
    only(c, *d, p, {"enabled", "q_cutoff_hz", "q_order", "force", "auto_min_cutoff_hz"});
    boolean(c, *d, "enabled", p, &o.dob);
    if (c.ok() && d->contains("q_cutoff_hz")) {
      const json& v = d->at("q_cutoff_hz");
      if (v.is_string() && v.get<std::string>() == "auto") {
        o.q_auto = true;
      } else {
        number(c, *d, "q_cutoff_hz", p, &o.q_cutoff_hz, 1e-6);
        o.q_auto = false;
      }
    }
    integer(c, *d, "q_order", p, &o.q_order, 0, 4);
    boolean(c, *d, "force", p, &o.force);
    number(c, *d, "auto_min_cutoff_hz", p, &o.auto_q_min_hz, 1e-6);
  }
  if (const json* r = object(c, j, "robustness", "")) {
    const std::string p = "robustness.";
    only(c, *r, p,
         {"k_sigma", "default_relative_sigma", "computation_delay_s", "extra_delay_s", "extra_mode_hz",
          "extra_mode_damping", "required_margin", "noise_budget_u", "noise_std_y"});
    number(c, *r, "k_sigma", p, &o.k_sigma, 0.0, 10.0);
    number(c, *r, "default_relative_sigma", p, &cfg.default_relative_sigma, 0.0, 1.0);
    number(c, *r, "computation_delay_s", p, &o.computation_delay_s, 0.0, 1.0);
    number(c, *r, "extra_delay_s", p, &o.extra_delay_s, 0.0, 1.0);
    double mode_hz = 0.0;
    double mode_zeta = 0.7;
    number(c, *r, "extra_mode_hz", p, &mode_hz, 0.0);
    number(c, *r, "extra_mode_damping", p, &mode_zeta, 1e-3, 10.0);
    if (mode_hz > 0.0) {
      const double wn = 2.0 * 3.14159265358979323846 * mode_hz;
      o.extra_dynamics.num = Eigen::VectorXd::Constant(1, wn * wn);
      o.extra_dynamics.den = Eigen::Vector3d(1.0, 2.0 * mode_zeta * wn, wn * wn);
    }
    number(c, *r, "required_margin", p, &o.required_margin, 0.0, 0.99);
    number(c, *r, "noise_budget_u", p, &o.noise_budget, 0.0);
    number(c, *r, "noise_std_y", p, &o.noise_std, 0.0);
  }
  if (const json* l = object(c, j, "limits", "")) {
    const std::string p = "limits.";
    only(c, *l, p, {"u_max", "y_max", "watchdog_ms"});
    number(c, *l, "u_max", p, &o.u_max, 1e-9);
    number(c, *l, "y_max", p, &o.y_max, 1e-9);
    integer(c, *l, "watchdog_ms", p, &cfg.watchdog_ms, 1, 65535);
  }
  if (c.ok() && j.contains("scenarios")) {
    const json& s = j.at("scenarios");
    if (!s.is_array() || s.empty()) {
      c.bad("scenarios", "expected a non-empty array of scenarios");
    } else {
      cfg.scenarios.clear();
      for (size_t i = 0; i < s.size() && c.ok(); ++i) {
        cfg.scenarios.push_back(parse_scenario(c, s[i], "scenarios[" + std::to_string(i) + "]."));
      }
    }
  }
  if (const json* p = object(c, j, "prediction", "")) {
    only(c, *p, "prediction.", {"perturbed_plants"});
    boolean(c, *p, "perturbed_plants", "prediction.", &cfg.perturbed_plants);
  }
  if (const json* t = object(c, j, "tune", "")) {
    const std::string p = "tune.";
    only(c, *t, p, {"q_min_hz", "q_max_hz", "floor_max_u", "chatter_weight"});
    number(c, *t, "q_min_hz", p, &cfg.tune_q_min_hz, 1e-3);
    number(c, *t, "q_max_hz", p, &cfg.tune_q_max_hz, 1e-3);
    number(c, *t, "floor_max_u", p, &cfg.tune_floor_max, 0.0);
    number(c, *t, "chatter_weight", p, &cfg.tune_chatter_weight, 0.0);
  }
  if (!c.ok()) return std::unexpected(c.error);
  return cfg;
}

std::expected<DesignConfig, std::string> read_design_config(const std::string& path) {
  std::ifstream in(path);
  if (!in) return std::unexpected(path + ": cannot open");
  std::stringstream ss;
  ss << in.rdbuf();
  return parse_design_config(ss.str(), path);
}

}  // namespace sea::design_app
