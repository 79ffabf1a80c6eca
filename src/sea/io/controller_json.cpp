#include "sea/io/controller_json.hpp"

#include <array>
#include <concepts>
#include <cstdio>
#include <limits>
#include <nlohmann/json.hpp>
#include <span>
#include <string_view>
#include <type_traits>
#include <vector>

#include "sea/design/names.hpp"
#include "sea/device/device.hpp"
#include "sea/io/atomic_file.hpp"
#include "sea/io/json_fields.hpp"
#include "sea/io/json_reader.hpp"

namespace sea::io {
namespace {

using nlohmann::json;

json metrics_json(const design::Metrics& m) {
  json j = json::object();
  base::for_each_field(m, [&](const char* name, double v) { j[name] = v; });
  return j;
}

void read_metrics(JsonNode m, design::Metrics* out) {  // each key required when the object is there
  base::for_each_field(*out, [&](const char* name, double& v) { m[name].required().read(&v); });
}

// ---- device_params: written and read through device::visit_fields ---------------------------------------
// Every field of ControllerParams under its visit_fields name: floats as numbers (printed exactly), integers
// as numbers (in the field's Range when it has one), bools as true/false, enums by name, arrays as arrays,
// nested records as objects, and a record inside an array (a filter section) as one array of its fields
// ([b0, b1, b2, a1, a2]).

// Enums by the names of their table (design/names.hpp); the reader accepts the estimators a design may
// choose ("full-state" is written for a report of a host simulation, but refused).
const auto& names_of(device::Estimator) { return design::kEstimatorNames; }
const auto& reader_names_of(device::Estimator) { return design::kChoosableEstimators; }
const auto& names_of(device::Switching) { return design::kSwitchingNames; }
const auto& names_of(device::DmaxPolicy) { return design::kDmaxPolicyNames; }
template <class E>
const auto& reader_names_of(E e) {
  return names_of(e);
}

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
    return base::name_or(names_of(f), f, "?");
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
void read_field(JsonNode node, T* f, device::Range range = {});

// The oldest device_params schema_version read: version 3 lacks the friction compensation fields (version 4),
// which then stay 0 (no compensation, the controller version 3 ran).
constexpr int kOldestParamVersion = 3;
constexpr int kFrictionParamVersion = 4;
int param_version_of(std::string_view name) {
  return name == "coulomb_positive" || name == "coulomb_negative" || name == "friction_band" ? kFrictionParamVersion
                                                                                             : kOldestParamVersion;
}

// Reads the fields of a record from an object (by name, each required) or from an array (in order). `version`:
// the device_params schema_version read (fields newer than it are absent and keep their default).
struct JsonFieldReader {
  JsonNode* in;
  bool as_array = false;
  std::size_t index = 0;
  int version = device::kParamSchemaVersion;
  template <class T>
  void operator()(std::string_view name, T& f, device::Range range = {}) {
    if (as_array) {
      read_field((*in)[index++], &f, range);
    } else if (param_version_of(name) <= version) {
      read_field((*in)[name].required(), &f, range);
    }
  }
};

template <class T>
void read_field(JsonNode node, T* f, device::Range range) {
  if constexpr (std::is_enum_v<T>) {
    node.read(f, reader_names_of(*f));
  } else if constexpr (std::same_as<T, float> || std::same_as<T, bool>) {
    node.read(f);
  } else if constexpr (device::WireScalar<T>) {  // an unsigned integer, in its Range or its type's
    node.read(f, range.given() ? IntRange{range.lo, range.hi} : IntRange{0, std::numeric_limits<T>::max()});
  } else if constexpr (device::WireArray<T>) {
    using E = std::remove_cvref_t<decltype((*f)[0])>;
    if constexpr (Record<E>) {  // each element in its array form, [b0, b1, b2, a1, a2]
      FieldNames names;
      device::visit_fields(names, (*f)[0]);
      const std::string tuple = "[" + names.text + "]";
      const std::size_t n = node.size(tuple.c_str());
      if (node.present() && n != f->size()) {
        node.fail("expected an array of " + std::to_string(f->size()) + " " + tuple + ", got " + node.shown());
        return;
      }
      for (std::size_t i = 0; i < n && i < f->size(); ++i) {
        JsonNode e = node[i];
        if (!e.is_array() || e.size() != device::field_count<E>()) {
          e.fail("expected " + tuple + ", got " + e.shown());
          return;
        }
        JsonFieldReader fields{&e, true};
        device::visit_fields(fields, (*f)[i]);
      }
    } else {
      node.read(f);  // numbers, or rows of numbers: exactly as many as the array holds
    }
  } else {  // a nested record, as an object of exactly its fields
    JsonFieldReader fields{&node};
    device::visit_fields(fields, *f);
    node.done();
  }
}

void read_params(JsonNode node, device::ControllerParams* p) {
  int version = device::kParamSchemaVersion;
  node["schema_version"].required().expect_version(kOldestParamVersion, device::kParamSchemaVersion, &version);
  JsonFieldReader fields{&node};
  fields.version = version;
  device::visit_fields(fields, *p);
  node.done();
}

}  // namespace

ControllerDocument make_controller_document(const design::Design& d, int watchdog_ms) {
  ControllerDocument doc;
  auto to_pairs = [](const auto& v) {
    std::vector<ComplexPair> out;
    out.reserve(static_cast<size_t>(v.size()));
    for (const auto& c : v) out.push_back({c.real(), c.imag()});
    return out;
  };
  auto to_vec = [](const Eigen::VectorXd& v) { return std::vector<double>(v.data(), v.data() + v.size()); };
  const design::NominalDesign& n = d.nominal;
  doc.model_num = to_vec(n.plant.num);
  doc.model_den = to_vec(n.plant.den);
  ControllerDesignSummary& s = doc.design;
  s.sample_rate_hz = d.options.sample_rate_hz;
  s.input_delay_s = d.options.input_delay_s;
  s.computation_delay_s = d.options.computation_delay_s;
  s.extra_delay_s = d.options.extra_delay_s;
  s.delays_recorded = true;
  s.delayed_loop_radius = d.delayed_loop_radius;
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
  json j;
  j["format"] = kControllerFormat;
  j["version"] = kControllerVersion;
  write_fields(&j, doc);
  if (doc.design_args) j["design_args"] = *doc.design_args;
  write_fields(&j["design"], doc.design);
  write_fields(&j["limits"], doc.limits);
  j["device_params"] = params_json(doc.params);
  if (doc.has_prediction) {
    const PredictedRun& p = doc.predicted;
    json& predicted = j["predicted"];
    write_fields(&predicted, p);
    if (p.seeds > 0) {
      predicted["band"] = {{"seeds", p.seeds},
                           {"first_seed", p.first_seed},
                           {"statistic", "min..max"},
                           {"low", metrics_json(p.low)},
                           {"high", metrics_json(p.high)},
                           {"mean_d_e", {p.mean_d_e_low, p.mean_d_e_high}}};
    }
  }
  return j.dump(2) + "\n";
}

Result<ControllerDocument> parse_controller(const std::string& text, const std::string& path) {
  JsonReader r(text, path, "field");  // not JSON, or a number too large for a double (1e99999): kParse
  JsonNode root = r.root();
  ControllerDocument doc;
  root["format"].required().expect(kControllerFormat);
  root["version"].required().expect_version(kControllerOldestVersion, kControllerVersion, &doc.version);
  read_fields(root, &doc);
  if (JsonNode args = root["design_args"]; args.present()) {
    doc.design_args.emplace();
    args.read(&*doc.design_args);
  }
  read_fields(root["design"], &doc.design,
              {{.name = "input_delay_s", .range = Range::at_least(0.0)},
               {.name = "computation_delay_s", .range = Range::at_least(0.0)},
               {.name = "extra_delay_s", .range = Range::at_least(0.0)},
               {.name = "delayed_loop_radius", .range = Range::at_least(0.0)}});
  doc.design.delays_recorded = root["design"]["computation_delay_s"].present();

  read_params(root["device_params"].required(), &doc.params);
  doc.limits.u_max = static_cast<double>(doc.params.u_max);  // what an absent limits.u_max / y_max means
  doc.limits.y_max = static_cast<double>(doc.params.y_max);
  read_fields(
      root["limits"], &doc.limits,
      {{.name = "watchdog_ms", .ints = {device::kMinWatchdogMs, device::kMaxWatchdogMs}}});  // what SET_LIMITS accepts

  JsonNode p = root["predicted"];
  doc.has_prediction = p.present();
  PredictedRun& pr = doc.predicted;
  pr.e_from = doc.version >= 2 ? "measured y" : "true state";  // e_from is informational: what e is computed from
  read_fields(p, &pr, {{.name = "input_delay_s", .range = Range::at_least(0.0)}});
  if (JsonNode band = p["band"]; band.present()) {
    band["seeds"].required().read(&pr.seeds, IntRange{1, 1000});
    band["first_seed"].read(&pr.first_seed, IntRange{0, std::numeric_limits<int>::max()});
    band["statistic"].expect("min..max");
    read_metrics(band["low"].required(), &pr.low);
    read_metrics(band["high"].required(), &pr.high);
    std::array<double, 2> de{pr.mean_d_e, pr.mean_d_e};
    band["mean_d_e"].read(&de);
    pr.mean_d_e_low = de[0];
    pr.mean_d_e_high = de[1];
  }
  if (!r.ok()) return r.result(std::move(doc));
  const device::ParamError pe = device::validate(doc.params);
  if (pe != device::ParamError::kOk) {
    return std::unexpected(field_error(path, "field", "device_params",
                                       std::string("the device would refuse this set: ") + device::to_string(pe)));
  }
  return doc;
}

Result<ControllerDocument> read_controller(const std::string& path) { return read_and_parse(path, parse_controller); }

Result<void> write_controller(const ControllerDocument& doc, const std::string& path) {
  const device::ParamError pe = device::validate(doc.params);
  if (pe != device::ParamError::kOk) {
    return fail(ErrorCode::kInvalid,
                path + ": refusing to write parameters the device would refuse: " + device::to_string(pe));
  }
  return write_file_atomic(path, to_json_text(doc));
}

}  // namespace sea::io
