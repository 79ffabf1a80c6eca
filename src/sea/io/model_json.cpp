#include "sea/io/model_json.hpp"

#include <cmath>
#include <nlohmann/json.hpp>

#include "sea/io/atomic_file.hpp"
#include "sea/io/json_reader.hpp"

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
  return std::unexpected(field_error(path, "field", field, what));
}

std::string num_text(double v) {
  json j = v;
  return j.dump();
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

void read_residuals(JsonNode r, ModelResidualTests* out) {
  r["max_lag"].read(&out->max_lag);
  r["confidence"].read(&out->confidence);
  r["bound"].read(&out->bound);
  r["autocorrelation_max"].read(&out->autocorrelation_max);
  r["autocorrelation_pass"].read(&out->autocorrelation_pass);
  r["cross_correlation_max"].read(&out->cross_correlation_max);
  r["cross_correlation_pass"].read(&out->cross_correlation_pass);
}

void read_metrics(JsonNode r, ModelMetrics* out) {
  r["fit_percent"].read(&out->fit_percent);
  r["mse"].read(&out->mse);
  r["fpe"].read(&out->fpe);
  r["aic"].read(&out->aic);
  r["aicc"].read(&out->aicc);
  r["bic"].read(&out->bic);
  read_residuals(r["residuals"], &out->residuals);
  JsonNode v = r["validation"];
  std::string file;
  if (v["file"].read(&file)) out->validation_file = file;
  double x = 0.0;
  if (v["fit_percent"].read(&x)) out->validation_fit_percent = x;
  if (v["mse"].read(&x)) out->validation_mse = x;
}

void read_data(JsonNode r, ModelData* out) {
  r["file"].read(&out->file);
  r["samples"].read(&out->samples);
  JsonNode p = r["preprocessing"];
  ModelPreprocessing& pp = out->preprocessing;
  p["offset"].read(&pp.offset);
  p["u_offset"].read(&pp.u_offset);
  p["y_offset"].read(&pp.y_offset);
  p["u_offset_std"].read(&pp.u_offset_std);
  p["y_offset_std"].read(&pp.y_offset_std);
  p["trim_s"].read(&pp.trim_s);
  JsonNode is = r["initial_state"];
  ModelInitialState& s = out->initial_state;
  is["estimated"].read(&s.estimated);
  is["x0"].read(&s.x0);
  is["file"].read(&s.file);
  is["decision"].read(&s.decision);
}

}  // namespace

std::string to_json_text(const ModelDocument& model) { return to_json(model).dump(2) + "\n"; }

Result<ModelDocument> parse_model(const std::string& text, const std::string& path) {
  // Unknown keys are not checked: model.json may come from another tool or a later version of this one, and
  // everything a later step relies on is required and validated below.
  JsonReader r(text, path, "field");
  JsonNode j = r.root();
  j["format"].required().expect(kModelFormat);
  j["version"].required().expect_version(kModelVersion);
  ModelDocument m;
  j["tool_version"].read(&m.tool_version);
  j["num"].required().read(&m.num);
  j["den"].required().read(&m.den);
  j["input_delay_s"].read(&m.input_delay_s);
  j["sample_time_s"].read(&m.sample_time_s);
  j["noise_std"].read(&m.noise_std);
  JsonNode ps = j["parameters"];
  const std::size_t n = ps.size("{name, value, std} objects");
  for (std::size_t i = 0; i < n && r.ok(); ++i) {
    JsonNode p = ps[i];
    ModelParameter& q = m.parameters.emplace_back();
    p["name"].read(&q.name);
    p["value"].required().read(&q.value);
    p["std"].read(&q.std);
  }
  j["covariance"].read(&m.covariance);
  read_metrics(j["metrics"], &m.metrics);
  read_data(j["data"], &m.data);
  JsonNode method = j["method"];
  method["name"].read(&m.method.name);
  method["iterations"].read(&m.method.iterations);
  method["converged"].read(&m.method.converged);
  if (!r.ok()) return std::unexpected(r.status().error());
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
