#include "sea/io/controller_json.hpp"

#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <optional>

#include "sea/device/device.hpp"
#include "sea/io/atomic_file.hpp"
#include "sea/io/json_text.hpp"

namespace sea::io {
namespace {

using nlohmann::json;

const char* switching_name(device::Switching s) {
  switch (s) {
    case device::Switching::kSign: return "sign";
    case device::Switching::kSaturation: return "saturation";
    case device::Switching::kImplicit: return "implicit";
  }
  return "?";
}

const char* estimator_name(device::Estimator e) {
  switch (e) {
    case device::Estimator::kObserver: return "observer";
    case device::Estimator::kFilteredDerivative: return "derivative";
    case device::Estimator::kFullState: return "full-state";
  }
  return "?";
}

const char* policy_name(device::DmaxPolicy p) { return p == device::DmaxPolicy::kFixed ? "fixed" : "dob-ratio"; }

json pairs(const std::vector<ComplexPair>& v) {
  json a = json::array();
  for (const auto& p : v) a.push_back({p[0], p[1]});
  return a;
}

template <size_t N>
json floats(const std::array<float, N>& a) {
  json out = json::array();
  for (float v : a) out.push_back(static_cast<double>(v));
  return out;
}

json filter_json(const device::SosFilter& f) {
  json sections = json::array();
  for (const auto& s : f.sections) {
    sections.push_back({static_cast<double>(s.b0), static_cast<double>(s.b1), static_cast<double>(s.b2),
                        static_cast<double>(s.a1), static_cast<double>(s.a2)});
  }
  return {{"n_sections", f.n_sections}, {"sections_b0_b1_b2_a1_a2", sections}};
}

json metrics_json(const design::Metrics& m) {
  json j = json::object();
  const auto names = design::metric_names();
  const auto values = design::metric_values(m);
  for (size_t i = 0; i < names.size(); ++i) j[names[i]] = values[i];
  return j;
}

json params_json(const device::ControllerParams& p) {
  json a_d = json::array();
  for (const auto& row : p.a_d) a_d.push_back(floats(row));
  return {{"schema_version", device::kParamSchemaVersion},
          {"order", p.order},
          {"sample_rate_hz", p.sample_rate_hz},
          {"a_d", a_d},
          {"b_d", floats(p.b_d)},
          {"c", floats(p.c)},
          {"k", floats(p.k)},
          {"feedforward", static_cast<double>(p.feedforward)},
          {"estimator", estimator_name(p.estimator)},
          {"observer_l", floats(p.observer_l)},
          {"deriv_pole", static_cast<double>(p.deriv_pole)},
          {"ismc_enabled", p.ismc_enabled},
          {"switching", switching_name(p.switching)},
          {"s_weight", floats(p.s_weight)},
          {"boundary_layer", static_cast<double>(p.boundary_layer)},
          {"dmax_policy", policy_name(p.dmax_policy)},
          {"d_max", static_cast<double>(p.d_max)},
          {"dob_ratio", static_cast<double>(p.dob_ratio)},
          {"d_floor", static_cast<double>(p.d_floor)},
          {"dob_enabled", p.dob_enabled},
          {"q_u", filter_json(p.q_u)},
          {"q_over_pn", filter_json(p.q_over_pn)},
          {"u_max", static_cast<double>(p.u_max)},
          {"y_max", static_cast<double>(p.y_max)}};
}

// Reading: the first problem is kept (with its field) and every later read is a no-op.
class Reader {
 public:
  explicit Reader(std::string path) : path_(std::move(path)) {}
  bool ok() const { return !error_; }
  Error error() const { return *error_; }
  void fail_field(const std::string& field, const std::string& what) {
    if (!error_) error_ = Error{ErrorCode::kInvalid, path_ + ": field '" + field + "': " + what};
  }
  const json* child(const json& obj, const std::string& key, const std::string& field, bool required) {
    if (!ok()) return nullptr;
    if (!obj.is_object() || !obj.contains(key)) {
      if (required) fail_field(field, "missing");
      return nullptr;
    }
    return &obj.at(key);
  }
  double number(const json& obj, const std::string& key, const std::string& prefix, bool required,
                double fallback = 0.0) {
    const json* v = child(obj, key, prefix + key, required);
    if (v == nullptr) return fallback;
    return number_value(*v, prefix + key);
  }
  double number_value(const json& v, const std::string& field) {
    if (!v.is_number()) {
      fail_field(field, "expected a number, got " + v.dump());
      return 0.0;
    }
    const double d = v.get<double>();
    if (!std::isfinite(d)) fail_field(field, "not finite");
    return d;
  }
  bool boolean(const json& obj, const std::string& key, const std::string& prefix, bool required,
               bool fallback = false) {
    const json* v = child(obj, key, prefix + key, required);
    if (v == nullptr) return fallback;
    if (!v->is_boolean()) {
      fail_field(prefix + key, "expected true or false, got " + v->dump());
      return fallback;
    }
    return v->get<bool>();
  }
  std::string text(const json& obj, const std::string& key, const std::string& prefix, bool required,
                   const std::string& fallback = "") {
    const json* v = child(obj, key, prefix + key, required);
    if (v == nullptr) return fallback;
    if (!v->is_string()) {
      fail_field(prefix + key, "expected a string, got " + v->dump());
      return fallback;
    }
    return v->get<std::string>();
  }
  std::vector<double> numbers(const json& obj, const std::string& key, const std::string& prefix, bool required,
                              size_t exact_size = 0) {
    std::vector<double> out;
    const json* v = child(obj, key, prefix + key, required);
    if (v == nullptr) return out;
    if (!v->is_array()) {
      fail_field(prefix + key, "expected an array of numbers");
      return out;
    }
    if (exact_size != 0 && v->size() != exact_size) {
      fail_field(prefix + key, "expected " + std::to_string(exact_size) + " numbers, got " + std::to_string(v->size()));
      return out;
    }
    for (size_t i = 0; i < v->size(); ++i) {
      out.push_back(number_value((*v)[i], prefix + key + "[" + std::to_string(i) + "]"));
    }
    return out;
  }
  std::vector<ComplexPair> complex_pairs(const json& obj, const std::string& key, const std::string& prefix) {
    std::vector<ComplexPair> out;
    const json* v = child(obj, key, prefix + key, false);
    if (v == nullptr) return out;
    if (!v->is_array()) {
      fail_field(prefix + key, "expected an array of [re, im] pairs");
      return out;
    }
    for (size_t i = 0; i < v->size(); ++i) {
      const std::string f = prefix + key + "[" + std::to_string(i) + "]";
      const json& p = (*v)[i];
      if (!p.is_array() || p.size() != 2) {
        fail_field(f, "expected [re, im]");
        return out;
      }
      out.push_back({number_value(p[0], f + "[0]"), number_value(p[1], f + "[1]")});
    }
    return out;
  }
  template <size_t N>
  void float_array(const json& obj, const std::string& key, const std::string& prefix, std::array<float, N>* out) {
    const auto v = numbers(obj, key, prefix, true, N);
    for (size_t i = 0; i < v.size() && i < N; ++i) (*out)[i] = static_cast<float>(v[i]);
  }
  float f32(const json& obj, const std::string& key, const std::string& prefix) {
    return static_cast<float>(number(obj, key, prefix, true));
  }

 private:
  std::string path_;
  std::optional<Error> error_;
};

void read_filter(Reader& r, const json& obj, const std::string& key, const std::string& prefix, device::SosFilter* f) {
  const json* j = r.child(obj, key, prefix + key, true);
  if (j == nullptr) return;
  const std::string pre = prefix + key + ".";
  const double n = r.number(*j, "n_sections", pre, true);
  if (r.ok() && (n < 0 || n > device::kMaxSections || n != std::floor(n))) {
    r.fail_field(pre + "n_sections", "expected an integer 0.." + std::to_string(device::kMaxSections));
  }
  f->n_sections = static_cast<uint8_t>(n);
  const json* secs = r.child(*j, "sections_b0_b1_b2_a1_a2", pre + "sections_b0_b1_b2_a1_a2", true);
  if (secs == nullptr) return;
  if (!secs->is_array() || secs->size() != static_cast<size_t>(device::kMaxSections)) {
    r.fail_field(pre + "sections_b0_b1_b2_a1_a2",
                 "expected " + std::to_string(device::kMaxSections) + " sections of 5 numbers");
    return;
  }
  for (size_t i = 0; i < secs->size(); ++i) {
    const std::string fld = pre + "sections_b0_b1_b2_a1_a2[" + std::to_string(i) + "]";
    const json& s = (*secs)[i];
    if (!s.is_array() || s.size() != 5) {
      r.fail_field(fld, "expected [b0, b1, b2, a1, a2]");
      return;
    }
    auto& sec = f->sections[i];
    sec.b0 = static_cast<float>(r.number_value(s[0], fld + "[0]"));
    sec.b1 = static_cast<float>(r.number_value(s[1], fld + "[1]"));
    sec.b2 = static_cast<float>(r.number_value(s[2], fld + "[2]"));
    sec.a1 = static_cast<float>(r.number_value(s[3], fld + "[3]"));
    sec.a2 = static_cast<float>(r.number_value(s[4], fld + "[4]"));
  }
}

design::Metrics read_metrics(Reader& r, const json& obj, const std::string& key, const std::string& prefix) {
  design::Metrics m;
  const json* j = r.child(obj, key, prefix + key, false);
  if (j == nullptr) return m;
  const std::string pre = prefix + key + ".";
  m.max_abs_e = r.number(*j, "max_abs_e", pre, true);
  m.rms_e = r.number(*j, "rms_e", pre, true);
  m.steady_state_e = r.number(*j, "steady_state_e", pre, true);
  m.tv_u_per_s = r.number(*j, "tv_u_per_s", pre, true);
  m.hf_rms_u = r.number(*j, "hf_rms_u", pre, true);
  m.p2p_u = r.number(*j, "p2p_u", pre, true);
  m.s2_band = r.number(*j, "s2_band", pre, true);
  m.saturation_time_s = r.number(*j, "saturation_time_s", pre, true);
  return m;
}

device::ControllerParams read_params(Reader& r, const json& j) {
  device::ControllerParams p;
  const std::string pre = "device_params.";
  const double version = r.number(j, "schema_version", pre, true);
  if (r.ok() && version != device::kParamSchemaVersion) {
    r.fail_field(pre + "schema_version", "expected " + std::to_string(device::kParamSchemaVersion));
  }
  const double order = r.number(j, "order", pre, true);
  if (r.ok() && (order < 1 || order > device::kMaxOrder || order != std::floor(order))) {
    r.fail_field(pre + "order", "expected an integer 1.." + std::to_string(device::kMaxOrder));
  }
  if (r.ok()) p.order = static_cast<uint8_t>(order);  // only once in range (800 does not fit a byte)
  const double rate = r.number(j, "sample_rate_hz", pre, true);
  if (r.ok() && (rate < 1 || rate > 1e7 || rate != std::floor(rate))) {
    r.fail_field(pre + "sample_rate_hz", "expected a whole number of Hz");
  }
  if (r.ok()) p.sample_rate_hz = static_cast<uint32_t>(rate);
  const json* a = r.child(j, "a_d", pre + "a_d", true);
  if (a != nullptr) {
    if (!a->is_array() || a->size() != static_cast<size_t>(device::kMaxOrder)) {
      r.fail_field(pre + "a_d", "expected " + std::to_string(device::kMaxOrder) + " rows");
    } else {
      for (size_t i = 0; i < a->size(); ++i) {
        json holder = {{"row", (*a)[i]}};
        r.float_array(holder, "row", pre + "a_d[" + std::to_string(i) + "].", &p.a_d[i]);
      }
    }
  }
  r.float_array(j, "b_d", pre, &p.b_d);
  r.float_array(j, "c", pre, &p.c);
  r.float_array(j, "k", pre, &p.k);
  p.feedforward = r.f32(j, "feedforward", pre);
  const std::string est = r.text(j, "estimator", pre, true);
  if (est == "observer") {
    p.estimator = device::Estimator::kObserver;
  } else if (est == "derivative") {
    p.estimator = device::Estimator::kFilteredDerivative;
  } else if (r.ok()) {
    r.fail_field(pre + "estimator", "expected \"observer\" or \"derivative\", got \"" + est + "\"");
  }
  r.float_array(j, "observer_l", pre, &p.observer_l);
  p.deriv_pole = r.f32(j, "deriv_pole", pre);
  p.ismc_enabled = r.boolean(j, "ismc_enabled", pre, true);
  const std::string sw = r.text(j, "switching", pre, true);
  if (sw == "sign") {
    p.switching = device::Switching::kSign;
  } else if (sw == "saturation") {
    p.switching = device::Switching::kSaturation;
  } else if (sw == "implicit") {
    p.switching = device::Switching::kImplicit;
  } else if (r.ok()) {
    r.fail_field(pre + "switching", "expected \"sign\", \"saturation\" or \"implicit\", got \"" + sw + "\"");
  }
  r.float_array(j, "s_weight", pre, &p.s_weight);
  p.boundary_layer = r.f32(j, "boundary_layer", pre);
  const std::string pol = r.text(j, "dmax_policy", pre, true);
  if (pol == "fixed") {
    p.dmax_policy = device::DmaxPolicy::kFixed;
  } else if (pol == "dob-ratio") {
    p.dmax_policy = device::DmaxPolicy::kDobRatio;
  } else if (r.ok()) {
    r.fail_field(pre + "dmax_policy", "expected \"fixed\" or \"dob-ratio\", got \"" + pol + "\"");
  }
  p.d_max = r.f32(j, "d_max", pre);
  p.dob_ratio = r.f32(j, "dob_ratio", pre);
  p.d_floor = r.f32(j, "d_floor", pre);
  p.dob_enabled = r.boolean(j, "dob_enabled", pre, true);
  read_filter(r, j, "q_u", pre, &p.q_u);
  read_filter(r, j, "q_over_pn", pre, &p.q_over_pn);
  p.u_max = r.f32(j, "u_max", pre);
  p.y_max = r.f32(j, "y_max", pre);
  return p;
}

}  // namespace

ControllerDocument make_controller_document(const design::Design& d, int watchdog_ms) {
  ControllerDocument doc;
  auto to_pairs = [](const auto& v) {
    std::vector<ComplexPair> out;
    for (const auto& c : v) out.push_back({c.real(), c.imag()});
    return out;
  };
  auto to_vec = [](const Eigen::VectorXd& v) { return std::vector<double>(v.data(), v.data() + v.size()); };
  const design::NominalDesign& n = d.nominal;
  doc.model_num = to_vec(n.plant.num);
  doc.model_den = to_vec(n.plant.den);
  ControllerDesignSummary& s = doc.design;
  s.sample_rate_hz = d.options.sample_rate_hz;
  s.poles_rad_s = to_pairs(std::vector<std::complex<double>>(n.poles.data(), n.poles.data() + n.poles.size()));
  s.k = std::vector<double>(n.k.data(), n.k.data() + n.k.size());
  s.feedforward = d.feedforward_d;
  s.discrete_loop_eigenvalues = to_pairs(std::vector<std::complex<double>>(
      d.discrete_loop_eigs.data(), d.discrete_loop_eigs.data() + d.discrete_loop_eigs.size()));
  s.estimator = design::to_string(d.options.estimator);
  s.observer_poles_rad_s = to_pairs(d.observer_poles);
  s.ismc = d.options.ismc;
  s.switching = design::to_string(d.options.switching);
  s.dmax_policy = design::to_string(d.options.dmax_policy);
  s.d_max = d.options.d_max;
  s.dob_ratio = d.options.dob_ratio;
  s.d_floor = d.options.d_floor;
  s.boundary_layer = d.boundary_layer;
  s.dob = d.options.dob;
  s.q_order = d.q_order;
  s.q_cutoff_hz = d.q_margins.cutoff_hz;
  s.q_num = to_vec(d.q.num);
  s.q_den = to_vec(d.q.den);
  s.peak_delta_q = d.q_margins.peak_delta_q;
  s.peak_frequency_hz = d.q_margins.peak_frequency_hz;
  s.robust_margin = d.q_margins.robust_margin;
  s.noise_gain = d.q_margins.noise_gain;
  s.noise_d_e = d.q_margins.noise_d_e;
  doc.params = d.params;
  doc.limits.u_max = static_cast<double>(d.params.u_max);
  doc.limits.y_max = static_cast<double>(d.params.y_max);
  doc.limits.watchdog_ms = watchdog_ms;
  return doc;
}

std::string fnv1a64_hex(const std::string& bytes) {
  uint64_t h = 0xcbf29ce484222325ULL;
  for (unsigned char c : bytes) {
    h ^= c;
    h *= 0x100000001b3ULL;
  }
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

std::string to_json_text(const ControllerDocument& doc) {
  const ControllerDesignSummary& d = doc.design;
  json j;
  j["format"] = kControllerFormat;
  j["version"] = kControllerVersion;
  j["tool_version"] = doc.tool_version;
  j["model"] = {
      {"file", doc.model_file}, {"fnv1a64", doc.model_fnv1a64}, {"num", doc.model_num}, {"den", doc.model_den}};
  j["design"] = {{"sample_rate_hz", d.sample_rate_hz},
                 {"poles_rad_s", pairs(d.poles_rad_s)},
                 {"k", d.k},
                 {"feedforward", d.feedforward},
                 {"discrete_loop_eigenvalues", pairs(d.discrete_loop_eigenvalues)},
                 {"estimator", d.estimator},
                 {"observer_poles_rad_s", pairs(d.observer_poles_rad_s)},
                 {"ismc", d.ismc},
                 {"switching", d.switching},
                 {"dmax_policy", d.dmax_policy},
                 {"d_max", d.d_max},
                 {"dob_ratio", d.dob_ratio},
                 {"d_floor", d.d_floor},
                 {"boundary_layer", d.boundary_layer},
                 {"dob", d.dob},
                 {"q",
                  {{"order", d.q_order},
                   {"cutoff_hz", d.q_cutoff_hz},
                   {"num", d.q_num},
                   {"den", d.q_den},
                   {"peak_delta_q", d.peak_delta_q},
                   {"peak_frequency_hz", d.peak_frequency_hz},
                   {"robust_margin", d.robust_margin},
                   {"noise_gain", d.noise_gain},
                   {"noise_d_e", d.noise_d_e}}}};
  j["limits"] = {{"u_max", doc.limits.u_max}, {"y_max", doc.limits.y_max}, {"watchdog_ms", doc.limits.watchdog_ms}};
  j["device_params"] = params_json(doc.params);
  if (doc.has_prediction) {
    const PredictedRun& p = doc.predicted;
    j["predicted"] = {{"scenario",
                       {{"name", p.scenario},
                        {"duration_s", p.duration_s},
                        {"disturbance", p.disturbance},
                        {"disturbance_amplitude", p.disturbance_amplitude},
                        {"disturbance_start_s", p.disturbance_start_s},
                        {"disturbance_frequency_hz", p.disturbance_frequency_hz},
                        {"reference_amplitude", p.reference_amplitude},
                        {"reference_start_s", p.reference_start_s}}},
                      {"plant", p.plant},
                      {"measurement", p.measurement},
                      {"metrics", metrics_json(p.metrics)},
                      {"full_state_metrics", metrics_json(p.full_state_metrics)},
                      {"mean_d_e", p.mean_d_e},
                      {"mean_d_e_steady", p.mean_d_e_steady}};
  }
  return j.dump(2) + "\n";
}

Result<ControllerDocument> parse_controller(const std::string& text, const std::string& path) {
  json j;
  if (const auto e = parse_json_text(text, j)) {  // also a number too large for a double (1e99999)
    return fail(ErrorCode::kParse, path + ": not valid JSON: " + e->what);
  }
  if (!j.is_object()) return fail(ErrorCode::kInvalid, path + ": expected a JSON object");
  Reader r(path);
  ControllerDocument doc;
  const std::string format = r.text(j, "format", "", true);
  if (r.ok() && format != kControllerFormat) {
    r.fail_field("format", std::string("expected \"") + kControllerFormat + "\", got \"" + format + "\"");
  }
  const double version = r.number(j, "version", "", true);
  if (r.ok() && version != kControllerVersion) {
    r.fail_field("version",
                 "expected " + std::to_string(kControllerVersion) + " (this tool's), got " + json(version).dump());
  }
  doc.tool_version = r.text(j, "tool_version", "", false);
  if (const json* m = r.child(j, "model", "model", false)) {
    doc.model_file = r.text(*m, "file", "model.", false);
    doc.model_fnv1a64 = r.text(*m, "fnv1a64", "model.", false);
    doc.model_num = r.numbers(*m, "num", "model.", false);
    doc.model_den = r.numbers(*m, "den", "model.", false);
  }
  if (const json* d = r.child(j, "design", "design", false)) {
    const std::string pre = "design.";
    ControllerDesignSummary& s = doc.design;
    s.sample_rate_hz = r.number(*d, "sample_rate_hz", pre, false);
    s.poles_rad_s = r.complex_pairs(*d, "poles_rad_s", pre);
    s.k = r.numbers(*d, "k", pre, false);
    s.feedforward = r.number(*d, "feedforward", pre, false);
    s.discrete_loop_eigenvalues = r.complex_pairs(*d, "discrete_loop_eigenvalues", pre);
    s.estimator = r.text(*d, "estimator", pre, false);
    s.observer_poles_rad_s = r.complex_pairs(*d, "observer_poles_rad_s", pre);
    s.ismc = r.boolean(*d, "ismc", pre, false);
    s.switching = r.text(*d, "switching", pre, false);
    s.dmax_policy = r.text(*d, "dmax_policy", pre, false);
    s.d_max = r.number(*d, "d_max", pre, false);
    s.dob_ratio = r.number(*d, "dob_ratio", pre, false);
    s.d_floor = r.number(*d, "d_floor", pre, false);
    s.boundary_layer = r.number(*d, "boundary_layer", pre, false);
    s.dob = r.boolean(*d, "dob", pre, false);
    if (const json* q = r.child(*d, "q", pre + "q", false)) {
      const std::string qp = pre + "q.";
      s.q_order = static_cast<int>(r.number(*q, "order", qp, false));
      s.q_cutoff_hz = r.number(*q, "cutoff_hz", qp, false);
      s.q_num = r.numbers(*q, "num", qp, false);
      s.q_den = r.numbers(*q, "den", qp, false);
      s.peak_delta_q = r.number(*q, "peak_delta_q", qp, false);
      s.peak_frequency_hz = r.number(*q, "peak_frequency_hz", qp, false);
      s.robust_margin = r.number(*q, "robust_margin", qp, false);
      s.noise_gain = r.number(*q, "noise_gain", qp, false);
      s.noise_d_e = r.number(*q, "noise_d_e", qp, false);
    }
  }
  const json* params = r.child(j, "device_params", "device_params", true);
  if (params != nullptr) doc.params = read_params(r, *params);
  if (const json* l = r.child(j, "limits", "limits", false)) {
    doc.limits.u_max = r.number(*l, "u_max", "limits.", false, static_cast<double>(doc.params.u_max));
    doc.limits.y_max = r.number(*l, "y_max", "limits.", false, static_cast<double>(doc.params.y_max));
    const double wd = r.number(*l, "watchdog_ms", "limits.", false, 100.0);
    if (r.ok() && (wd < device::kMinWatchdogMs || wd > device::kMaxWatchdogMs || wd != std::floor(wd))) {
      // The range SET_LIMITS accepts.
      r.fail_field("limits.watchdog_ms", "expected an integer " + std::to_string(device::kMinWatchdogMs) + ".." +
                                             std::to_string(device::kMaxWatchdogMs));
    }
    doc.limits.watchdog_ms = static_cast<int>(wd);
  } else {
    doc.limits.u_max = static_cast<double>(doc.params.u_max);
    doc.limits.y_max = static_cast<double>(doc.params.y_max);
  }
  if (const json* p = r.child(j, "predicted", "predicted", false)) {
    doc.has_prediction = true;
    PredictedRun& pr = doc.predicted;
    if (const json* s = r.child(*p, "scenario", "predicted.scenario", false)) {
      const std::string sp = "predicted.scenario.";
      pr.scenario = r.text(*s, "name", sp, false, pr.scenario);
      pr.duration_s = r.number(*s, "duration_s", sp, false);
      pr.disturbance = r.text(*s, "disturbance", sp, false, pr.disturbance);
      pr.disturbance_amplitude = r.number(*s, "disturbance_amplitude", sp, false);
      pr.disturbance_start_s = r.number(*s, "disturbance_start_s", sp, false);
      pr.disturbance_frequency_hz = r.number(*s, "disturbance_frequency_hz", sp, false);
      pr.reference_amplitude = r.number(*s, "reference_amplitude", sp, false);
      pr.reference_start_s = r.number(*s, "reference_start_s", sp, false);
    }
    pr.plant = r.text(*p, "plant", "predicted.", false, pr.plant);
    pr.measurement = r.text(*p, "measurement", "predicted.", false, pr.measurement);
    pr.metrics = read_metrics(r, *p, "metrics", "predicted.");
    pr.full_state_metrics = read_metrics(r, *p, "full_state_metrics", "predicted.");
    pr.mean_d_e = r.number(*p, "mean_d_e", "predicted.", false);
    pr.mean_d_e_steady = r.number(*p, "mean_d_e_steady", "predicted.", false);
  }
  if (!r.ok()) return std::unexpected(r.error());
  const device::ParamError pe = device::validate(doc.params);
  if (pe != device::ParamError::kOk) {
    return fail(ErrorCode::kInvalid,
                path + ": field 'device_params': the device would refuse this set: " + device::to_string(pe));
  }
  return doc;
}

Result<ControllerDocument> read_controller(const std::string& path) {
  auto text = read_file(path);
  if (!text) return std::unexpected(text.error());
  return parse_controller(*text, path);
}

Result<void> write_controller(const ControllerDocument& doc, const std::string& path) {
  const device::ParamError pe = device::validate(doc.params);
  if (pe != device::ParamError::kOk) {
    return fail(ErrorCode::kInvalid,
                path + ": refusing to write parameters the device would refuse: " + device::to_string(pe));
  }
  return write_file_atomic(path, to_json_text(doc));
}

}  // namespace sea::io
