#include "sea/io/design_config_json.hpp"

#include <numbers>

#include "sea/base/format.hpp"
#include "sea/design/names.hpp"
#include "sea/io/atomic_file.hpp"
#include "sea/io/json_reader.hpp"
#include "sea/io/plant_config_json.hpp"

namespace sea::io {
namespace {

design::Scenario read_scenario(JsonNode s) {
  design::Scenario sc;
  s["name"].read(&sc.name);
  s["duration_s"].read(&sc.duration_s, Range::between(0.01, 3600.0));
  read_disturbance(s["disturbance"], &sc.disturbance, DisturbanceKeys::kScenario);
  JsonNode r = s["reference"];
  r["amplitude_y"].read(&sc.reference_amplitude);
  r["start_s"].read(&sc.reference_start_s, Range::at_least(0));
  r.done();
  s["noise_std_y"].read(&sc.noise_std, Range::at_least(0));
  s["measurement"].read(&sc.full_state, {{"full-state", true}, {"y", false}});
  s["seed"].read(&sc.seed, IntRange{0, 1'000'000'000'000'000});
  s.done();
  return sc;
}

void read_nominal(JsonNode n, design::DesignOptions* o) {
  n["poles_rad_s"].read(&o->poles);
  n["sample_rate_hz"].read(&o->sample_rate_hz, Range::between(1.0, 1e6));
  n.done();
}

void read_estimator(JsonNode e, design::DesignOptions* o) {
  e["kind"].read(&o->estimator, design::kChoosableEstimators);
  e["observer_poles_rad_s"].read(&o->observer_poles);
  e["observer_pole_factor"].read(&o->observer_pole_factor, Range::between(1.0, 1000.0));
  e["derivative_cutoff_hz"].read(&o->derivative_cutoff_hz, Range::at_least(1e-3));
  e["disturbance_intensity"].read(&o->eso_intensity, Range::between(1e-12, 1e15));
  e["adc_step_y"].read(&o->adc_step, Range::at_least(0));
  JsonNode j = e["jump_detector"];
  j["enabled"].read(&o->glr);
  j["window"].read(&o->glr_window, IntRange{design::kMinGlrWindow, design::kMaxGlrWindow});
  j["min_onset"].read(&o->glr_min_onset, IntRange{1, design::kMaxGlrWindow - 1});
  j["false_alarms_per_hour"].read(&o->glr_false_alarms_per_hour, Range::between(1e-12, 1e9));
  j["size_precision"].read(&o->glr_size_precision, Range::between(1e-3, 10.0));
  JsonNode min_size = j["min_size_u"];
  std::string word;
  if (min_size.is_string()) {  // only "auto"
    if (min_size.read(&word) && word != "auto")
      min_size.fail("expected \"auto\" or a number >= 0, got " + min_size.shown());
    o->glr_min_size = -1.0;
  } else {
    min_size.read(&o->glr_min_size, Range::at_least(0));
  }
  j.done();
  e.done();
}

void read_ismc(JsonNode s, design::DesignOptions* o) {
  s["enabled"].read(&o->ismc);
  s["switching"].read(&o->switching, design::kSwitchingNames);
  s["boundary_layer"].read(&o->boundary_layer, Range::at_least(0));
  s.done();
}

void read_d_max(JsonNode d, design::DesignOptions* o) {
  d["policy"].read(&o->dmax_policy, design::kDmaxPolicyNames);
  d["fixed_u"].read(&o->d_max, Range::at_least(0));
  d["dob_ratio"].read(&o->dob_ratio, Range::at_least(0));
  d["floor_u"].read(&o->d_floor, Range::at_least(0));
  d.done();
}

void read_dob(JsonNode d, design::DesignOptions* o) {
  d["enabled"].read(&o->dob);
  JsonNode cutoff = d["q_cutoff_hz"];
  std::string text;
  if (cutoff.is_string()) {  // only "auto"
    if (cutoff.read(&text) && text != "auto")
      cutoff.fail("expected \"auto\" or a number >= 1e-06, got " + cutoff.shown());
    o->q_auto = true;
  } else if (cutoff.read(&o->q_cutoff_hz, Range::at_least(1e-6))) {
    o->q_auto = false;
  }
  d["q_order"].read(&o->q_order, IntRange{0, 4});
  d["force"].read(&o->accept_high_cutoff);  // the config's key for --accept-high-cutoff
  d["auto_min_cutoff_hz"].read(&o->auto_q_min_hz, Range::at_least(1e-6));
  d.done();
}

void read_robustness(JsonNode r, DesignConfig* cfg) {
  design::DesignOptions& o = cfg->options;
  r["k_sigma"].read(&o.k_sigma, Range::between(0.0, 10.0));
  r["default_relative_sigma"].read(&cfg->default_relative_sigma, Range::between(0.0, 1.0));
  r["computation_delay_s"].read(&o.computation_delay_s, Range::between(0.0, 1.0));
  r["extra_delay_s"].read(&o.extra_delay_s, Range::between(0.0, 1.0));
  double mode_hz = 0.0;
  double mode_zeta = 0.7;
  r["extra_mode_hz"].read(&mode_hz, Range::at_least(0));
  r["extra_mode_damping"].read(&mode_zeta, Range::between(1e-3, 10.0));
  if (mode_hz > 0.0) {
    const double wn = 2.0 * std::numbers::pi * mode_hz;
    o.extra_dynamics.num = Eigen::VectorXd::Constant(1, wn * wn);
    o.extra_dynamics.den = Eigen::Vector3d(1.0, 2.0 * mode_zeta * wn, wn * wn);
  }
  r["required_margin"].read(&o.required_margin, Range::between(0.0, 0.99));
  r["noise_budget_u"].read(&o.noise_budget, Range::at_least(0));
  r["noise_std_y"].read(&o.noise_std, Range::at_least(0));
  r.done();
}

void read_limits(JsonNode l, DesignConfig* cfg) {
  l["u_max"].read(&cfg->options.u_max, Range::at_least(1e-9));
  l["y_max"].read(&cfg->options.y_max, Range::at_least(1e-9));
  l["watchdog_ms"].read(&cfg->watchdog_ms, IntRange{1, 65535});
  l.done();
}

// A box edge pair lo < hi: the error names the key the file set (the upper one when it set both). t by reference:
// done() knows the keys asked for on that node.
void read_bounds(JsonNode& t, const char* lo_key, const char* hi_key, Range range, double* lo, double* hi) {
  JsonNode lo_node = t[lo_key];
  JsonNode hi_node = t[hi_key];
  const bool lo_read = lo_node.read(lo, range);
  const bool hi_read = hi_node.read(hi, range);
  if (*lo < *hi || !(lo_read || hi_read)) return;
  if (hi_node.present()) {
    hi_node.fail(strf("expected a number above tune.%s = %g, got %g", lo_key, *lo, *hi));
  } else {
    lo_node.fail(strf("expected a number below tune.%s = %g (its default), got %g", hi_key, *hi, *lo));
  }
}

void read_tune(JsonNode t, DesignConfig* cfg) {
  design::TuneOptions& o = cfg->tune;
  t["q_min_hz"].read(&o.q_min_hz, Range::at_least(1e-3));
  t["q_max_hz"].read(&o.q_max_hz, Range::at_least(1e-3));
  t["floor_max_u"].read(&o.floor_max, Range::at_least(0));
  t["chatter_weight"].read(&o.chatter_weight, Range::at_least(0));
  // The Kalman ESO's box: its disturbance intensity (the range estimator.disturbance_intensity takes) and the
  // fixed D.
  read_bounds(t, "eso_intensity_min", "eso_intensity_max", Range::between(1e-12, 1e15), &o.eso_intensity_min,
              &o.eso_intensity_max);
  read_bounds(t, "eso_dmax_min_u", "eso_dmax_max_u", Range::at_least(0), &o.eso_d_min, &o.eso_d_max);
  t.done();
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

Result<DesignConfig> parse_design_config(const std::string& text, const std::string& origin) {
  JsonReader r(text, origin);
  JsonNode top = r.root();
  top["format"].expect(kDesignConfigFormat);
  top["version"].expect_version(kDesignConfigVersion);
  DesignConfig cfg = default_design_config();
  read_nominal(top["nominal"], &cfg.options);
  read_estimator(top["estimator"], &cfg.options);
  read_ismc(top["ismc"], &cfg.options);
  read_d_max(top["d_max"], &cfg.options);
  read_dob(top["dob"], &cfg.options);
  read_robustness(top["robustness"], &cfg);
  read_limits(top["limits"], &cfg);
  top["friction_compensation"].read(&cfg.options.friction_compensation, design::kFrictionCompensationNames);
  JsonNode scenarios = top["scenarios"];
  if (scenarios.present()) {
    const std::size_t n = scenarios.size("scenarios");
    if (n == 0) scenarios.fail("expected a non-empty array of scenarios, got " + scenarios.shown());
    if (r.ok()) cfg.scenarios.clear();
    for (std::size_t i = 0; i < n && r.ok(); ++i) cfg.scenarios.push_back(read_scenario(scenarios[i]));
  }
  JsonNode prediction = top["prediction"];
  prediction["perturbed_plants"].read(&cfg.perturbed_plants);
  prediction.done();
  read_tune(top["tune"], &cfg);
  top.done();
  return r.result(std::move(cfg));
}

Result<DesignConfig> read_design_config(const std::string& path) { return read_and_parse(path, parse_design_config); }

}  // namespace sea::io
