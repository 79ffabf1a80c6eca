#include "sea/io/controller_json.hpp"

#include <array>
#include <cmath>
#include <concepts>
#include <cstdio>
#include <limits>
#include <nlohmann/json.hpp>
#include <optional>
#include <string_view>
#include <type_traits>

#include "sea/device/device.hpp"
#include "sea/io/atomic_file.hpp"
#include "sea/io/json_text.hpp"

namespace sea::io {
namespace {

using nlohmann::json;

json pairs(const std::vector<ComplexPair>& v) {
  json a = json::array();
  for (const auto& p : v) a.push_back({p[0], p[1]});
  return a;
}

json metrics_json(const design::Metrics& m) {
  json j = json::object();
  const auto names = design::metric_names();
  const auto values = design::metric_values(m);
  for (size_t i = 0; i < names.size(); ++i) j[names[i]] = values[i];
  return j;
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

 private:
  std::string path_;
  std::optional<Error> error_;
};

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

// ---- device_params: written and read through device::visit_fields ---------------------------------------
// Every field of ControllerParams under its visit_fields name: floats as numbers (printed exactly), integers
// as numbers (in the field's Range when it has one), bools as true/false, enums by name, arrays as arrays,
// nested records as objects, and a record inside an array (a filter section) as one array of its fields
// ([b0, b1, b2, a1, a2]).

template <class E>
struct EnumName {
  E value;
  const char* name;
  bool readable;  // false: written (for a report of a host simulation) but refused by the reader
};
constexpr std::array<EnumName<device::Estimator>, 3> kEstimatorNames{
    {{device::Estimator::kObserver, "observer", true},
     {device::Estimator::kFilteredDerivative, "derivative", true},
     {device::Estimator::kFullState, "full-state", false}}};
constexpr std::array<EnumName<device::Switching>, 3> kSwitchingNames{
    {{device::Switching::kSign, "sign", true},
     {device::Switching::kSaturation, "saturation", true},
     {device::Switching::kImplicit, "implicit", true}}};
constexpr std::array<EnumName<device::DmaxPolicy>, 2> kDmaxPolicyNames{
    {{device::DmaxPolicy::kFixed, "fixed", true}, {device::DmaxPolicy::kDobRatio, "dob-ratio", true}}};
const auto& names_of(device::Estimator) { return kEstimatorNames; }
const auto& names_of(device::Switching) { return kSwitchingNames; }
const auto& names_of(device::DmaxPolicy) { return kDmaxPolicyNames; }

template <class T>
concept Record = !device::WireScalar<T> && !device::WireArray<T>;

template <class T>
json value_json(const T& f);

// Writes the fields of a record into an object (by name) or an array (in order).
struct JsonFieldWriter {
  json* out;
  bool as_array;
  template <class T>
  void operator()(std::string_view name, const T& f, device::Range = {}) {
    if (as_array) {
      out->push_back(value_json(f));
    } else {
      (*out)[std::string(name)] = value_json(f);
    }
  }
};

template <class T>
json value_json(const T& f) {
  if constexpr (std::same_as<T, float>) {
    return static_cast<double>(f);
  } else if constexpr (std::is_enum_v<T>) {
    for (const auto& n : names_of(f)) {
      if (n.value == f) return n.name;
    }
    return "?";
  } else if constexpr (device::WireScalar<T>) {  // bool, integers
    return f;
  } else if constexpr (device::WireArray<T>) {
    json a = json::array();
    for (const auto& e : f) {
      if constexpr (Record<std::remove_cvref_t<decltype(e)>>) {
        json tuple = json::array();
        JsonFieldWriter w{&tuple, true};
        device::visit_fields(w, e);
        a.push_back(std::move(tuple));
      } else {
        a.push_back(value_json(e));
      }
    }
    return a;
  } else {
    json o = json::object();
    JsonFieldWriter w{&o, false};
    device::visit_fields(w, f);
    return o;
  }
}

json params_json(const device::ControllerParams& p) {
  json j = value_json(p);
  j["schema_version"] = device::kParamSchemaVersion;
  return j;
}

// "[b0, b1, b2, a1, a2]": a record's field names, for the message about its array form.
struct FieldNames {
  std::string text;
  template <class T>
  void operator()(std::string_view name, const T&, device::Range = {}) {
    text += (text.empty() ? "" : ", ") + std::string(name);
  }
};

template <class T>
void read_value(Reader& r, const json& v, const std::string& field, T* f, device::Range range = {});

// Reads the fields of a record from an object (by name, each required) or from an array (in order).
struct JsonFieldReader {
  Reader* r;
  const json* in;
  std::string field;  // the record's dotted name
  bool as_array = false;
  size_t index = 0;
  template <class T>
  void operator()(std::string_view name, T& f, device::Range range = {}) {
    if (as_array) {
      const std::string at = field + "[" + std::to_string(index) + "]";
      read_value(*r, (*in)[index++], at, &f, range);
      return;
    }
    const std::string key(name);
    const std::string at = field + "." + key;
    if (const json* v = r->child(*in, key, at, true)) read_value(*r, *v, at, &f, range);
  }
};

template <class T>
void read_value(Reader& r, const json& v, const std::string& field, T* f, device::Range range) {
  if (!r.ok()) return;
  if constexpr (std::same_as<T, float>) {
    *f = static_cast<float>(r.number_value(v, field));
  } else if constexpr (std::same_as<T, bool>) {
    if (!v.is_boolean()) {
      r.fail_field(field, "expected true or false, got " + v.dump());
      return;
    }
    *f = v.get<bool>();
  } else if constexpr (std::is_enum_v<T>) {
    if (!v.is_string()) {
      r.fail_field(field, "expected a string, got " + v.dump());
      return;
    }
    const std::string text = v.get<std::string>();
    std::vector<std::string> readable;
    for (const auto& n : names_of(T{})) {
      if (!n.readable) continue;
      if (text == n.name) {
        *f = n.value;
        return;
      }
      readable.push_back(std::string("\"") + n.name + "\"");
    }
    std::string expected = readable.front();
    for (size_t i = 1; i < readable.size(); ++i) expected += (i + 1 == readable.size() ? " or " : ", ") + readable[i];
    r.fail_field(field, "expected " + expected + ", got \"" + text + "\"");
  } else if constexpr (device::WireScalar<T>) {  // an unsigned integer
    const double d = r.number_value(v, field);
    const int64_t lo = range.given() ? range.lo : 0;
    const int64_t hi = range.given() ? range.hi : static_cast<int64_t>(std::numeric_limits<T>::max());
    if (r.ok() && !(d >= static_cast<double>(lo) && d <= static_cast<double>(hi) && d == std::floor(d))) {
      r.fail_field(field, "expected an integer " + std::to_string(lo) + ".." + std::to_string(hi));
    }
    if (r.ok()) *f = static_cast<T>(d);  // only once in range (800 does not fit a byte)
  } else if constexpr (device::WireArray<T>) {
    using E = std::remove_cvref_t<decltype((*f)[0])>;
    const size_t n = f->size();
    if constexpr (device::WireScalar<E>) {
      if (!v.is_array()) {
        r.fail_field(field, "expected an array of numbers");
        return;
      }
      if (v.size() != n) {
        r.fail_field(field, "expected " + std::to_string(n) + " numbers, got " + std::to_string(v.size()));
        return;
      }
    } else if (!v.is_array() || v.size() != n) {
      r.fail_field(field, "expected " + std::to_string(n) + (device::WireArray<E> ? " rows" : " arrays"));
      return;
    }
    for (size_t i = 0; i < n; ++i) {
      const std::string at = field + "[" + std::to_string(i) + "]";
      if constexpr (Record<E>) {  // in its array form
        if (!v[i].is_array() || v[i].size() != device::field_count<E>()) {
          FieldNames names;
          device::visit_fields(names, (*f)[i]);
          r.fail_field(at, "expected [" + names.text + "]");
          return;
        }
        JsonFieldReader fields{&r, &v[i], at, true};
        device::visit_fields(fields, (*f)[i]);
      } else {
        read_value(r, v[i], at, &(*f)[i]);
      }
    }
  } else {
    JsonFieldReader fields{&r, &v, field};
    device::visit_fields(fields, *f);
  }
}

device::ControllerParams read_params(Reader& r, const json& j) {
  device::ControllerParams p;
  const double version = r.number(j, "schema_version", "device_params.", true);
  if (r.ok() && version != device::kParamSchemaVersion) {
    r.fail_field("device_params.schema_version", "expected " + std::to_string(device::kParamSchemaVersion));
  }
  read_value(r, j, "device_params", &p);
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
