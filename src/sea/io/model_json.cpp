#include "sea/io/model_json.hpp"

#include <cmath>
#include <nlohmann/json.hpp>

#include "sea/io/atomic_file.hpp"

namespace sea::io {
namespace {

using nlohmann::json;

// den[0] must be 1 up to rounding of a printed number: a writer that normalized by den[0] in double
// precision leaves an error of a few ulps at most.
constexpr double kLeadingOneTolerance = 1e-9;
// Covariance symmetry is checked relative to the diagonal scale; 1e-6 lets a covariance computed in
// double precision and printed with 17 digits through, and stops a transposed or hand-mangled matrix.
constexpr double kSymmetryTolerance = 1e-6;

std::unexpected<Error> bad(const std::string& path, const std::string& field, const std::string& what) {
  return fail(ErrorCode::kInvalid, path + ": field '" + field + "': " + what);
}

std::string num_text(double v) {
  json j = v;
  return j.dump();
}

// Reads a JSON number into *out. Absent: keeps *out unless required.
Result<void> get_number(const json& obj, const char* key, const std::string& prefix, const std::string& path,
                        bool required, double* out) {
  const std::string field = prefix + key;
  if (!obj.contains(key)) {
    if (required) return bad(path, field, "missing (expected a number)");
    return {};
  }
  const json& v = obj.at(key);
  if (!v.is_number()) return bad(path, field, "expected a number, got " + v.dump());
  *out = v.get<double>();
  if (!std::isfinite(*out)) return bad(path, field, "not finite");
  return {};
}

Result<void> get_bool(const json& obj, const char* key, const std::string& prefix, const std::string& path, bool* out) {
  if (!obj.contains(key)) return {};
  const json& v = obj.at(key);
  if (!v.is_boolean()) return bad(path, prefix + key, "expected true or false, got " + v.dump());
  *out = v.get<bool>();
  return {};
}

Result<void> get_string(const json& obj, const char* key, const std::string& prefix, const std::string& path,
                        std::string* out) {
  if (!obj.contains(key)) return {};
  const json& v = obj.at(key);
  if (!v.is_string()) return bad(path, prefix + key, "expected a string, got " + v.dump());
  *out = v.get<std::string>();
  return {};
}

Result<void> get_int(const json& obj, const char* key, const std::string& prefix, const std::string& path,
                     std::int64_t* out) {
  if (!obj.contains(key)) return {};
  const json& v = obj.at(key);
  if (!v.is_number_integer()) return bad(path, prefix + key, "expected an integer, got " + v.dump());
  *out = v.get<std::int64_t>();
  return {};
}

Result<void> get_vector(const json& obj, const char* key, const std::string& path, bool required,
                        std::vector<double>* out) {
  if (!obj.contains(key)) {
    if (required) return bad(path, key, "missing (expected an array of numbers)");
    return {};
  }
  const json& v = obj.at(key);
  if (!v.is_array()) return bad(path, key, "expected an array of numbers, got " + v.dump());
  out->clear();
  for (std::size_t i = 0; i < v.size(); ++i) {
    if (!v[i].is_number()) {
      return bad(path, std::string(key) + "[" + std::to_string(i) + "]", "expected a number, got " + v[i].dump());
    }
    out->push_back(v[i].get<double>());
  }
  return {};
}

#define SEA_TRY(expr)                                              \
  do {                                                             \
    if (auto r_ = (expr); !r_) return std::unexpected(r_.error()); \
  } while (false)

Result<void> validate(const ModelDocument& m, const std::string& path) {
  if (m.den.empty()) return bad(path, "den", "empty (expected [1, a_{n-1}, ..., a_0])");
  if (m.num.empty()) return bad(path, "num", "empty (expected [b_m, ..., b_0])");
  for (std::size_t i = 0; i < m.den.size(); ++i) {
    if (!std::isfinite(m.den[i])) return bad(path, "den[" + std::to_string(i) + "]", "not finite");
  }
  for (std::size_t i = 0; i < m.num.size(); ++i) {
    if (!std::isfinite(m.num[i])) return bad(path, "num[" + std::to_string(i) + "]", "not finite");
  }
  if (std::abs(m.den[0] - 1.0) > kLeadingOneTolerance) {
    return bad(path, "den[0]", "must be 1 (monic denominator), got " + num_text(m.den[0]));
  }
  if (m.num.size() > m.den.size()) {
    return bad(path, "num",
               std::to_string(m.num.size()) + " coefficients for a denominator of degree " +
                   std::to_string(m.den.size() - 1) + " (the model must be proper)");
  }
  if (!std::isfinite(m.input_delay_s) || m.input_delay_s < 0.0) {
    return bad(path, "input_delay_s", "must be >= 0, got " + num_text(m.input_delay_s));
  }
  if (!std::isfinite(m.sample_time_s) || m.sample_time_s < 0.0) {
    return bad(path, "sample_time_s", "must be > 0 (or 0 when unknown), got " + num_text(m.sample_time_s));
  }
  if (!std::isfinite(m.noise_std) || m.noise_std < 0.0) {
    return bad(path, "noise_std", "must be >= 0, got " + num_text(m.noise_std));
  }
  for (std::size_t i = 0; i < m.parameters.size(); ++i) {
    const std::string f = "parameters[" + std::to_string(i) + "]";
    if (!std::isfinite(m.parameters[i].value)) return bad(path, f + ".value", "not finite");
    if (!std::isfinite(m.parameters[i].std) || m.parameters[i].std < 0.0) {
      return bad(path, f + ".std", "must be a finite number >= 0");
    }
  }
  const auto& is = m.data.initial_state;
  if (is.estimated && is.x0.size() + 1 != m.den.size()) {
    return bad(
        path, "data.initial_state.x0",
        std::to_string(is.x0.size()) + " values, expected " + std::to_string(m.den.size() - 1) + " (one per pole)");
  }
  for (std::size_t i = 0; i < is.x0.size(); ++i) {
    if (!std::isfinite(is.x0[i])) return bad(path, "data.initial_state.x0[" + std::to_string(i) + "]", "not finite");
  }
  if (!is.estimated && !is.x0.empty()) {
    return bad(path, "data.initial_state.x0", "given but estimated is false");
  }
  const std::size_t p = m.parameters.size();
  if (!m.covariance.empty()) {
    if (m.covariance.size() != p) {
      return bad(path, "covariance",
                 std::to_string(m.covariance.size()) + " rows, expected " + std::to_string(p) + " (one per parameter)");
    }
    for (std::size_t i = 0; i < p; ++i) {
      if (m.covariance[i].size() != p) {
        return bad(path, "covariance[" + std::to_string(i) + "]",
                   std::to_string(m.covariance[i].size()) + " columns, expected " + std::to_string(p));
      }
      for (std::size_t j = 0; j < p; ++j) {
        if (!std::isfinite(m.covariance[i][j])) {
          return bad(path, "covariance[" + std::to_string(i) + "][" + std::to_string(j) + "]", "not finite");
        }
      }
      if (m.covariance[i][i] < 0.0) {
        return bad(path, "covariance[" + std::to_string(i) + "][" + std::to_string(i) + "]", "a variance must be >= 0");
      }
    }
    for (std::size_t i = 0; i < p; ++i) {
      for (std::size_t j = i + 1; j < p; ++j) {
        const double scale = std::sqrt(m.covariance[i][i] * m.covariance[j][j]);
        if (std::abs(m.covariance[i][j] - m.covariance[j][i]) > kSymmetryTolerance * scale + 1e-300) {
          return bad(path, "covariance[" + std::to_string(i) + "][" + std::to_string(j) + "]",
                     "the matrix is not symmetric");
        }
      }
    }
  }
  const double metric_values[] = {m.metrics.fit_percent, m.metrics.mse,  m.metrics.fpe,
                                  m.metrics.aic,         m.metrics.aicc, m.metrics.bic};
  const char* metric_names[] = {"fit_percent", "mse", "fpe", "aic", "aicc", "bic"};
  for (std::size_t i = 0; i < 6; ++i) {
    if (!std::isfinite(metric_values[i])) {
      return bad(path, std::string("metrics.") + metric_names[i], "not finite");
    }
  }
  if (m.data.samples < 0) return bad(path, "data.samples", "must be >= 0");
  return {};
}

json to_json(const ModelDocument& m) {
  json j;
  j["format"] = kModelFormat;
  j["version"] = kModelVersion;
  j["tool_version"] = m.tool_version;
  j["num"] = m.num;
  j["den"] = m.den;
  j["input_delay_s"] = m.input_delay_s;
  j["sample_time_s"] = m.sample_time_s;
  json params = json::array();
  for (const auto& p : m.parameters) params.push_back({{"name", p.name}, {"value", p.value}, {"std", p.std}});
  j["parameters"] = params;
  j["covariance"] = m.covariance.empty() ? json::array() : json(m.covariance);
  j["noise_std"] = m.noise_std;
  const auto& r = m.metrics.residuals;
  json metrics = {{"fit_percent", m.metrics.fit_percent},
                  {"mse", m.metrics.mse},
                  {"fpe", m.metrics.fpe},
                  {"aic", m.metrics.aic},
                  {"aicc", m.metrics.aicc},
                  {"bic", m.metrics.bic},
                  {"residuals",
                   {{"max_lag", r.max_lag},
                    {"confidence", r.confidence},
                    {"bound", r.bound},
                    {"autocorrelation_max", r.autocorrelation_max},
                    {"autocorrelation_pass", r.autocorrelation_pass},
                    {"cross_correlation_max", r.cross_correlation_max},
                    {"cross_correlation_pass", r.cross_correlation_pass}}}};
  if (m.metrics.validation_file || m.metrics.validation_fit_percent || m.metrics.validation_mse) {
    json v = json::object();
    if (m.metrics.validation_file) v["file"] = *m.metrics.validation_file;
    if (m.metrics.validation_fit_percent) v["fit_percent"] = *m.metrics.validation_fit_percent;
    if (m.metrics.validation_mse) v["mse"] = *m.metrics.validation_mse;
    metrics["validation"] = v;
  }
  j["metrics"] = metrics;
  const auto& pp = m.data.preprocessing;
  const auto& is = m.data.initial_state;
  j["data"] = {
      {"file", m.data.file},
      {"samples", m.data.samples},
      {"preprocessing",
       {{"offset", pp.offset},
        {"u_offset", pp.u_offset},
        {"y_offset", pp.y_offset},
        {"u_offset_std", pp.u_offset_std},
        {"y_offset_std", pp.y_offset_std},
        {"trim_s", pp.trim_s}}},
      {"initial_state", {{"estimated", is.estimated}, {"x0", is.x0}, {"file", is.file}, {"decision", is.decision}}}};
  j["method"] = {{"name", m.method.name}, {"iterations", m.method.iterations}, {"converged", m.method.converged}};
  return j;
}

Result<void> object_field(const json& j, const char* key, const std::string& path, const json** out) {
  *out = nullptr;
  if (!j.contains(key)) return {};
  if (!j.at(key).is_object()) return bad(path, key, "expected an object, got " + j.at(key).dump());
  *out = &j.at(key);
  return {};
}

}  // namespace

std::string to_json_text(const ModelDocument& model) { return to_json(model).dump(2) + "\n"; }

Result<ModelDocument> parse_model(const std::string& text, const std::string& path) {
  const json j = json::parse(text, nullptr, /*allow_exceptions=*/false);
  if (j.is_discarded()) return fail(ErrorCode::kParse, path + ": not valid JSON");
  if (!j.is_object()) return fail(ErrorCode::kParse, path + ": expected a JSON object at the top level");
  if (!j.contains("format") || j.at("format") != kModelFormat) {
    return bad(path, "format",
               std::string("expected \"") + kModelFormat + "\", got " +
                   (j.contains("format") ? j.at("format").dump() : std::string("nothing")));
  }
  if (!j.contains("version") || !j.at("version").is_number_integer() || j.at("version").get<int>() != kModelVersion) {
    return bad(path, "version",
               "expected " + std::to_string(kModelVersion) + ", got " +
                   (j.contains("version") ? j.at("version").dump() : std::string("nothing")));
  }
  ModelDocument m;
  SEA_TRY(get_string(j, "tool_version", "", path, &m.tool_version));
  SEA_TRY(get_vector(j, "num", path, true, &m.num));
  SEA_TRY(get_vector(j, "den", path, true, &m.den));
  SEA_TRY(get_number(j, "input_delay_s", "", path, false, &m.input_delay_s));
  SEA_TRY(get_number(j, "sample_time_s", "", path, false, &m.sample_time_s));
  SEA_TRY(get_number(j, "noise_std", "", path, false, &m.noise_std));
  if (j.contains("parameters")) {
    const json& ps = j.at("parameters");
    if (!ps.is_array()) return bad(path, "parameters", "expected an array of {name, value, std}");
    for (std::size_t i = 0; i < ps.size(); ++i) {
      const std::string prefix = "parameters[" + std::to_string(i) + "].";
      if (!ps[i].is_object()) return bad(path, prefix.substr(0, prefix.size() - 1), "expected an object");
      ModelParameter p;
      SEA_TRY(get_string(ps[i], "name", prefix, path, &p.name));
      SEA_TRY(get_number(ps[i], "value", prefix, path, true, &p.value));
      SEA_TRY(get_number(ps[i], "std", prefix, path, false, &p.std));
      m.parameters.push_back(p);
    }
  }
  if (j.contains("covariance")) {
    const json& c = j.at("covariance");
    if (!c.is_array()) return bad(path, "covariance", "expected an array of rows");
    for (std::size_t r = 0; r < c.size(); ++r) {
      const std::string f = "covariance[" + std::to_string(r) + "]";
      if (!c[r].is_array()) return bad(path, f, "expected an array of numbers");
      std::vector<double> row;
      for (std::size_t k = 0; k < c[r].size(); ++k) {
        if (!c[r][k].is_number()) return bad(path, f + "[" + std::to_string(k) + "]", "expected a number");
        row.push_back(c[r][k].get<double>());
      }
      m.covariance.push_back(std::move(row));
    }
  }
  const json* metrics = nullptr;
  SEA_TRY(object_field(j, "metrics", path, &metrics));
  if (metrics) {
    const std::string pre = "metrics.";
    SEA_TRY(get_number(*metrics, "fit_percent", pre, path, false, &m.metrics.fit_percent));
    SEA_TRY(get_number(*metrics, "mse", pre, path, false, &m.metrics.mse));
    SEA_TRY(get_number(*metrics, "fpe", pre, path, false, &m.metrics.fpe));
    SEA_TRY(get_number(*metrics, "aic", pre, path, false, &m.metrics.aic));
    SEA_TRY(get_number(*metrics, "aicc", pre, path, false, &m.metrics.aicc));
    SEA_TRY(get_number(*metrics, "bic", pre, path, false, &m.metrics.bic));
    if (metrics->contains("residuals") && metrics->at("residuals").is_object()) {
      const json& r = metrics->at("residuals");
      const std::string rp = "metrics.residuals.";
      auto& out = m.metrics.residuals;
      std::int64_t max_lag = out.max_lag;
      SEA_TRY(get_int(r, "max_lag", rp, path, &max_lag));
      out.max_lag = static_cast<int>(max_lag);
      SEA_TRY(get_number(r, "confidence", rp, path, false, &out.confidence));
      SEA_TRY(get_number(r, "bound", rp, path, false, &out.bound));
      SEA_TRY(get_number(r, "autocorrelation_max", rp, path, false, &out.autocorrelation_max));
      SEA_TRY(get_bool(r, "autocorrelation_pass", rp, path, &out.autocorrelation_pass));
      SEA_TRY(get_number(r, "cross_correlation_max", rp, path, false, &out.cross_correlation_max));
      SEA_TRY(get_bool(r, "cross_correlation_pass", rp, path, &out.cross_correlation_pass));
    }
    if (metrics->contains("validation") && metrics->at("validation").is_object()) {
      const json& v = metrics->at("validation");
      const std::string vp = "metrics.validation.";
      std::string file;
      if (v.contains("file")) {
        SEA_TRY(get_string(v, "file", vp, path, &file));
        m.metrics.validation_file = file;
      }
      double x = 0.0;
      if (v.contains("fit_percent")) {
        SEA_TRY(get_number(v, "fit_percent", vp, path, true, &x));
        m.metrics.validation_fit_percent = x;
      }
      if (v.contains("mse")) {
        SEA_TRY(get_number(v, "mse", vp, path, true, &x));
        m.metrics.validation_mse = x;
      }
    }
  }
  const json* data = nullptr;
  SEA_TRY(object_field(j, "data", path, &data));
  if (data) {
    SEA_TRY(get_string(*data, "file", "data.", path, &m.data.file));
    SEA_TRY(get_int(*data, "samples", "data.", path, &m.data.samples));
    if (data->contains("preprocessing") && data->at("preprocessing").is_object()) {
      const json& p = data->at("preprocessing");
      const std::string pp = "data.preprocessing.";
      auto& out = m.data.preprocessing;
      SEA_TRY(get_string(p, "offset", pp, path, &out.offset));
      SEA_TRY(get_number(p, "u_offset", pp, path, false, &out.u_offset));
      SEA_TRY(get_number(p, "y_offset", pp, path, false, &out.y_offset));
      SEA_TRY(get_number(p, "u_offset_std", pp, path, false, &out.u_offset_std));
      SEA_TRY(get_number(p, "y_offset_std", pp, path, false, &out.y_offset_std));
      SEA_TRY(get_number(p, "trim_s", pp, path, false, &out.trim_s));
    }
    const json* is = nullptr;
    SEA_TRY(object_field(*data, "initial_state", path, &is));
    if (is) {
      auto& out = m.data.initial_state;
      SEA_TRY(get_bool(*is, "estimated", "data.initial_state.", path, &out.estimated));
      SEA_TRY(get_vector(*is, "x0", path, false, &out.x0));
      SEA_TRY(get_string(*is, "file", "data.initial_state.", path, &out.file));
      SEA_TRY(get_string(*is, "decision", "data.initial_state.", path, &out.decision));
    }
  }
  const json* method = nullptr;
  SEA_TRY(object_field(j, "method", path, &method));
  if (method) {
    SEA_TRY(get_string(*method, "name", "method.", path, &m.method.name));
    std::int64_t it = 0;
    SEA_TRY(get_int(*method, "iterations", "method.", path, &it));
    m.method.iterations = static_cast<int>(it);
    SEA_TRY(get_bool(*method, "converged", "method.", path, &m.method.converged));
  }
  SEA_TRY(validate(m, path));
  return m;
}

Result<ModelDocument> read_model(const std::string& path) {
  auto text = read_file(path);
  if (!text) return std::unexpected(text.error());
  return parse_model(*text, path);
}

Result<void> write_model(const ModelDocument& model, const std::string& path) {
  SEA_TRY(validate(model, path));
  return write_file_atomic(path, to_json_text(model));
}

}  // namespace sea::io
