// model.json: the identified plant model that sea-identify writes and sea-design reads.
//
// A ModelDocument holds the continuous-time transfer function G(s) = num(s)/den(s) (descending powers of s,
// den[0] = 1), the input delay, the sample time of the data it came from, the fitted parameters with their
// standard deviations and covariance, the noise level, the fit metrics and residual tests, what data and
// preprocessing were used, and how the fit went. write_model() writes it whole or not at all
// (write_file_atomic); read_model() checks everything a later step relies on and names the file and the
// field when something is off. Example:
//
//   {"format": "sea-model", "version": 2, "tool_version": "0.1.0",
//    "num": [0.6945], "den": [1, 21.57, 49.95], "input_delay_s": 0, "sample_time_s": 0.001,
//    "parameters": [{"name": "b0", "value": 0.6945, "std": 0.001}, ...], "covariance": [[...], ...],
//    "noise_std": 0.0004, "metrics": {"fit_percent": 97.1, "mse": ..., "fpe": ..., "aic": ..., "aicc": ...,
//    "bic": ..., "residuals": {...}}, "data": {"file": "log.csv", "samples": 60000, "preprocessing": {...},
//    "initial_state": {"estimated": false, "x0": [], "file": "log.csv"}},
//    "method": {"name": "srivc+oe", "iterations": 7, "converged": true},
//    "friction": {"model": "coulomb", "coulomb_positive": 15.0, ...}}   (only with a friction model, see below)
//
// Required on read: format, version, num, den. Everything else has the defaults below when absent, so a
// model written by hand (e.g. copied from MATLAB's tf) is accepted; present fields are always validated.
// What it does not do: convert to lti::TransferFunction (do it with make_transfer_function(num, den)).
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "sea/base/fields.hpp"
#include "sea/io/error.hpp"
#include "sea/plant/friction.hpp"

namespace sea::io {

inline constexpr const char* kModelFormat = "sea-model";
// Version 2 added the optional "friction" object; version-1 files still read (a linear model).
inline constexpr int kModelVersion = 2;
inline constexpr int kOldestModelVersion = 1;

struct ModelParameter {
  std::string name;  // "b0", "a1", ... (coefficients of num: b_m..b_0, of den: a_{n-1}..a_0)
  double value = 0.0;
  double std = 0.0;  // one standard deviation; 0 when not known (a singular covariance; sea-identify says so)
};

// Residual tests (see sea/identify/residual_tests.hpp): the largest |normalized correlation| over the
// lags against the confidence bound.
struct ModelResidualTests {
  int max_lag = 25;
  double confidence = 0.99;
  double bound = 0.0;                // 2.58 / sqrt(N)
  double autocorrelation_max = 0.0;  // max |r_ee(k)|, k = 1..max_lag
  bool autocorrelation_pass = true;
  double cross_correlation_max = 0.0;  // max |r_eu(k)|, k = -max_lag..max_lag
  bool cross_correlation_pass = true;
};

struct ModelMetrics {
  double fit_percent = 0.0;  // 100 (1 - ||y - yhat|| / ||y - mean y||), on the estimation data
  double mse = 0.0;
  double fpe = 0.0;
  double aic = 0.0;
  double aicc = 0.0;
  double bic = 0.0;
  ModelResidualTests residuals;
  // On the validation log when one was given.
  std::optional<std::string> validation_file;
  std::optional<double> validation_fit_percent;
  std::optional<double> validation_mse;
};

struct ModelPreprocessing {
  std::string offset = "none";  // "estimate", "mean", "initial" or "none"
  // The model reproduces the log as y = G (u - u_offset) + y_offset (simulated from initial_state).
  // With offset "estimate" both are levels estimated in the fit (u_offset: the input at which the
  // system rested before the log), with their 1-sigma; otherwise what was subtracted.
  double u_offset = 0.0;      // u units
  double y_offset = 0.0;      // y units
  double trim_s = 0.0;        // seconds dropped from the start of the log
  double u_offset_std = 0.0;  // 0 when not estimated
  double y_offset_std = 0.0;
};

// The initial state of the reported fit, in the controllable canonical coordinates of num/den
// (lti::controllable_canonical), at the first sample after trim_s of `file`: it belongs to that
// data set only (another log has its own).
struct ModelInitialState {
  bool estimated = false;  // false: the model starts at rest (x0 all zero)
  std::vector<double> x0;  // den degree values when estimated, else empty
  std::string file;        // the data set it belongs to
  std::string decision;    // why (automatic choice), may be empty
};

struct ModelData {
  std::string file;
  std::int64_t samples = 0;
  ModelPreprocessing preprocessing;
  ModelInitialState initial_state;
};

struct ModelMethod {
  std::string name;  // e.g. "srivc+oe"
  int iterations = 0;
  bool converged = false;
};

// The friction model the fit found at the plant input (sea/plant/friction.hpp: forces in u units, velocities in y
// units per second times sign(b0)), with the 1-sigma of each fitted field (0 for a field not fitted). Absent from
// a document (nullopt): a linear model. In model.json (version 2) an object of flat keys, each value with its
// sigma beside it under the same name + "_std":
//   "friction": {"model": "coulomb", "coulomb_positive": 15.0, "coulomb_positive_std": 0.03,
//                "coulomb_negative": 15.0, "coulomb_negative_std": 0.03, "stiction": 0, "stiction_std": 0,
//                "stribeck_velocity": 0, "stribeck_velocity_std": 0, "decision": "coulomb: ..."}
// On read: model is required ("coulomb" or "stribeck"), every number is optional (0) but finite and >= 0, a
// "coulomb" model has no stiction or Stribeck velocity, a Stribeck velocity needs stiction; a bad field is a one-line
// error naming it (friction.stiction).
struct ModelFriction {
  std::string model = "coulomb";  // the structure fitted: "coulomb" or "stribeck" (what --friction chose)
  plant::FrictionLaw law;
  plant::FrictionLaw law_std;  // the 1-sigma of each field of law (0: not fitted)
  std::string decision;        // why it was chosen (the automatic choice), may be empty
};

struct ModelDocument {
  std::vector<double> num;  // descending powers of s
  std::vector<double> den;  // descending powers of s, den[0] = 1
  double input_delay_s = 0.0;
  double sample_time_s = 0.0;  // of the identification data; 0 = unknown (hand-written model)
  std::vector<ModelParameter> parameters;
  std::vector<std::vector<double>> covariance;  // parameters.size() square, same order; may be empty
  double noise_std = 0.0;                       // std of the output error (y units)
  ModelMetrics metrics;
  ModelData data;
  ModelMethod method;
  std::string tool_version;
  std::optional<ModelFriction> friction;  // nullopt: no friction in the model
};

// The document as JSON text (2-space indent).
}  // namespace sea::io

// model.json's fields, each listed once for its writer and its reader (io/json_fields.hpp; a dotted name is a key
// of a nested object). Beside them, the document's code writes the format and version, the parameters (an
// array of {name, value, std}) and metrics.validation (only what is known).
template <>
struct sea::base::FieldList<sea::io::ModelResidualTests> {
  using R = sea::io::ModelResidualTests;
  static constexpr auto fields = std::tuple{field("max_lag", &R::max_lag),
                                            field("confidence", &R::confidence),
                                            field("bound", &R::bound),
                                            field("autocorrelation_max", &R::autocorrelation_max),
                                            field("autocorrelation_pass", &R::autocorrelation_pass),
                                            field("cross_correlation_max", &R::cross_correlation_max),
                                            field("cross_correlation_pass", &R::cross_correlation_pass)};
};

template <>
struct sea::base::FieldList<sea::io::ModelMetrics> {  // the fit metrics (all finite: validate)
  using M = sea::io::ModelMetrics;
  static constexpr auto fields = std::tuple{field("fit_percent", &M::fit_percent),
                                            field("mse", &M::mse),
                                            field("fpe", &M::fpe),
                                            field("aic", &M::aic),
                                            field("aicc", &M::aicc),
                                            field("bic", &M::bic),
                                            field("residuals", &M::residuals)};
};

template <>
struct sea::base::FieldList<sea::io::ModelData> {
  using D = sea::io::ModelData;
  using P = sea::io::ModelPreprocessing;
  using S = sea::io::ModelInitialState;
  static constexpr auto fields =
      std::tuple{field("file", &D::file), field("samples", &D::samples), field("preprocessing", &D::preprocessing),
                 field("initial_state", &D::initial_state)};
};

template <>
struct sea::base::FieldList<sea::io::ModelPreprocessing> {
  using P = sea::io::ModelPreprocessing;
  static constexpr auto fields = std::tuple{field("offset", &P::offset),
                                            field("u_offset", &P::u_offset),
                                            field("y_offset", &P::y_offset),
                                            field("u_offset_std", &P::u_offset_std),
                                            field("y_offset_std", &P::y_offset_std),
                                            field("trim_s", &P::trim_s)};
};

template <>
struct sea::base::FieldList<sea::io::ModelInitialState> {
  using S = sea::io::ModelInitialState;
  static constexpr auto fields = std::tuple{field("estimated", &S::estimated), field("x0", &S::x0),
                                            field("file", &S::file), field("decision", &S::decision)};
};

template <>
struct sea::base::FieldList<sea::io::ModelMethod> {
  using M = sea::io::ModelMethod;
  static constexpr auto fields =
      std::tuple{field("name", &M::name), field("iterations", &M::iterations), field("converged", &M::converged)};
};

template <>
struct sea::base::FieldList<sea::io::ModelDocument> {
  using D = sea::io::ModelDocument;
  static constexpr auto fields = std::tuple{field("tool_version", &D::tool_version),
                                            field("num", &D::num),
                                            field("den", &D::den),
                                            field("input_delay_s", &D::input_delay_s),
                                            field("sample_time_s", &D::sample_time_s),
                                            field("noise_std", &D::noise_std),
                                            field("covariance", &D::covariance),
                                            field("metrics", &D::metrics),
                                            field("data", &D::data),
                                            field("method", &D::method)};
};

namespace sea::io {

std::string to_json_text(const ModelDocument& model);

// Parses and validates. `path` only names the source in messages. Errors: kParse (not JSON), kInvalid
// (message names path and field: wrong format or version, missing num/den, non-finite numbers, den[0] != 1,
// an improper model (num longer than den), negative delay or std, covariance not square of the parameter
// count or not symmetric).
Result<ModelDocument> parse_model(const std::string& text, const std::string& path);

// Reads path. Errors: those of parse_model, kFileNotFound, kIo.
Result<ModelDocument> read_model(const std::string& path);

// Validates (as parse_model would) and writes atomically. Errors: kInvalid, kIo.
Result<void> write_model(const ModelDocument& model, const std::string& path);

}  // namespace sea::io
