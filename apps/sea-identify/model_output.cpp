#include "model_output.hpp"

#include <cmath>
#include <filesystem>

#include "sea/base/format.hpp"
#include "sea/version.hpp"

namespace sea::apps {
namespace {

// Full round-trip precision, so the exported model is the one in model.json.
std::string exact(double v) { return strf("%.17g", v); }

std::string list(const std::vector<double>& v, const char* sep) {
  std::string s;
  for (std::size_t i = 0; i < v.size(); ++i) s += (i ? sep : "") + exact(v[i]);
  return s;
}

}  // namespace

io::ModelDocument to_model_document(const identify::IdentifyResult& r, const std::string& data_file,
                                    const std::string& offset, double trim_s) {
  io::ModelDocument m;
  const lti::TransferFunction g = r.fit.tf.normalized();
  m.num.assign(g.num.data(), g.num.data() + g.num.size());
  m.den.assign(g.den.data(), g.den.data() + g.den.size());
  m.input_delay_s = r.fit.input_delay_s;
  m.sample_time_s = r.estimation.data.sample_time_s;
  // parameters and covariance: the transfer function's coefficients (b, a). The nuisance
  // parameters of the fit (levels, initial state) belong to this data set, not to the plant: they
  // go to data.preprocessing and data.initial_state.
  const Eigen::Index nm = r.fit.structure.poles > 0 ? r.fit.structure.num_model() : r.fit.theta.size();
  const bool finite = r.fit.covariance.rows() == r.fit.theta.size() &&
                      r.fit.covariance.topLeftCorner(nm, nm).allFinite() && r.fit.std.head(nm).allFinite();
  for (Eigen::Index i = 0; i < nm; ++i) {
    io::ModelParameter p;
    p.name = static_cast<std::size_t>(i) < r.fit.names.size() ? r.fit.names[static_cast<std::size_t>(i)]
                                                              : "p" + std::to_string(i);
    p.value = r.fit.theta(i);
    p.std = std::isfinite(r.fit.std(i)) ? r.fit.std(i) : 0.0;  // 0: not known (the report shows n/a)
    m.parameters.push_back(p);
  }
  if (finite) {
    const Eigen::MatrixXd c0 = r.fit.covariance.topLeftCorner(nm, nm);
    const Eigen::MatrixXd c = 0.5 * (c0 + c0.transpose());
    m.covariance.assign(static_cast<std::size_t>(c.rows()), {});
    for (Eigen::Index i = 0; i < c.rows(); ++i) {
      for (Eigen::Index j = 0; j < c.cols(); ++j) m.covariance[static_cast<std::size_t>(i)].push_back(c(i, j));
    }
  }
  m.noise_std = std::isfinite(r.fit.noise_std) ? r.fit.noise_std : 0.0;
  // With the drift noise model the metrics are of the filtered increments; the fit % a reader compares is the
  // one on the log's levels (the report's headline figure).
  m.metrics.fit_percent = r.noise_model == identify::NoiseModel::kDrift ? r.level_fit_percent : r.metrics.fit_percent;
  m.metrics.mse = r.metrics.mse;
  m.metrics.fpe = r.metrics.fpe;
  m.metrics.aic = r.metrics.aic;
  m.metrics.aicc = r.metrics.aicc;
  m.metrics.bic = r.metrics.bic;
  auto& res = m.metrics.residuals;
  res.max_lag = r.residuals.max_lag;
  res.confidence = 0.99;
  res.bound = r.residuals.bound;
  res.autocorrelation_max = r.residuals.autocorrelation_max;
  res.autocorrelation_pass = r.residuals.autocorrelation_pass;
  res.cross_correlation_max = r.residuals.cross_correlation_max;
  res.cross_correlation_pass = r.residuals.cross_correlation_pass;
  if (r.validation_metrics) {
    m.metrics.validation_file = r.validation_source;
    m.metrics.validation_fit_percent = r.validation_metrics->fit_percent;
    m.metrics.validation_mse = r.validation_metrics->mse;
  }
  m.data.file = data_file;
  m.data.samples = r.estimation.data.size();
  m.data.preprocessing.offset = offset;
  // What reproduces the reported fit: y = G (u - u_offset) + y_offset from the initial state.
  m.data.preprocessing.u_offset = r.u_level;
  m.data.preprocessing.y_offset = r.y_level;
  m.data.preprocessing.u_offset_std = r.u_level_estimated && std::isfinite(r.u_level_std) ? r.u_level_std : 0.0;
  m.data.preprocessing.y_offset_std = r.y_level_estimated && std::isfinite(r.y_level_std) ? r.y_level_std : 0.0;
  auto& is = m.data.initial_state;
  is.file = data_file;
  is.decision = r.fit.initial_state_note;
  if (r.fit.initial_state_estimated) {
    is.estimated = true;
    const int first = r.fit.structure.num_model();
    for (int i = 0; i < r.fit.structure.poles; ++i) is.x0.push_back(r.fit.theta(first + i));
  }
  m.data.preprocessing.trim_s = trim_s;
  if (r.friction.fit) {
    io::ModelFriction fr;
    fr.model = r.friction.model();
    fr.law = r.friction.fit->law();
    fr.law_std = r.friction.fit->law_std();
    fr.decision = r.friction.decision;
    m.friction = fr;
  }
  m.method.name = r.fit.method;
  m.method.iterations = r.fit.iterations;
  m.method.converged = r.fit.converged;
  m.tool_version = kVersion;
  return m;
}

std::string export_snippet(const io::ModelDocument& m, const std::string& language) {
  std::string s;
  const std::string fit = strf("%.2f", m.metrics.fit_percent);
  const std::string origin = "sea-identify " + m.tool_version + " from " + m.data.file + " (" +
                             std::to_string(m.data.samples) + " samples, fit " + fit + " %)";
  if (language == "matlab") {
    s += "% " + origin + "\n";
    s += "G = tf([" + list(m.num, " ") + "], [" + list(m.den, " ") + "]";
    if (m.input_delay_s > 0.0) s += ", 'InputDelay', " + exact(m.input_delay_s);
    s += ");\n";
  } else {
    s += "# " + origin + "\n";
    s += "import control\n\n";
    s += "G = control.tf([" + list(m.num, ", ") + "], [" + list(m.den, ", ") + "])\n";
    if (m.input_delay_s > 0.0) {
      s += "# input delay " + exact(m.input_delay_s) + " s as a 5th-order Pade approximation\n";
      s += "G = G * control.tf(*control.pade(" + exact(m.input_delay_s) + ", 5))\n";
    }
  }
  return s;
}

std::string export_path(const std::string& model_path, const std::string& language) {
  std::filesystem::path p(model_path);
  const std::string stem = p.stem().string();
  if (language == "matlab") return (p.parent_path() / (stem + ".m")).string();
  return (p.parent_path() / (stem + "_tf.py")).string();
}

}  // namespace sea::apps
