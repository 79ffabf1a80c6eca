// controller.json: what sea-design writes and sea-run uploads. The device's own parameter set
// (device::ControllerParams, every field by name, floats printed exactly) plus the design it came from, the
// limits, and the predicted closed-loop metrics of the default scenario so sea-run can compare reality with the
// prediction.
//
//   {"format": "sea-controller", "version": 1, "tool_version": "0.1.0",
//    "model": {"file": "model.json", "fnv1a64": "9c1e...", "num": [0.6945], "den": [1, 21.57, 49.95]},
//    "design_args": ["--config", "configs/design-recommended.json"],
//    "design": {"sample_rate_hz": 1000, "input_delay_s": 0, "computation_delay_s": 0, "extra_delay_s": 0,
//               "delayed_loop_radius": 0, "poles_rad_s": [[-4, 0], [-5, 0]], "k": [29.95, 12.57],
//               "feedforward": 28.80, "discrete_loop_eigenvalues": [[0.996, 0], ...], "estimator": "observer",
//               "observer_poles_rad_s": [...], "ismc": true, "switching": "sign", "dmax_policy": "dob-ratio",
//               "d_max": 250, "dob_ratio": 0.15, "d_floor": 0, "boundary_layer": 0.06, "dob": true,
//               "q": {"order": 2, "cutoff_hz": 5, "num": [...], "den": [...], "peak_delta_q": 0.01,
//                     "peak_frequency_hz": 9.8, "robust_margin": 0.99, "noise_gain": 1444, "noise_d_e": 0.6}},
//    "limits": {"u_max": 1000, "y_max": 10, "watchdog_ms": 100},
//    "device_params": {"schema_version": 4, "order": 2, ... every ControllerParams field ...} (version 3, without
//                     the friction compensation fields, is read too: they are then 0),
//    "predicted": {"scenario": {...}, "plant": "nominal", "measurement": "y", "input_delay_s": 0,
//                  "e_from": "measured y", "metrics": {"max_abs_e": ..., ...} (the median over the seeds),
//                  "band": {"seeds": 10, "first_seed": 1, "statistic": "min..max",
//                           "low": {"max_abs_e": ..., ...}, "high": {...}, "mean_d_e": [lo, hi]},
//                  "full_state_metrics": {...}, "mean_d_e": ..., "mean_d_e_steady": ...}}
//
// read_controller() checks the format and version, every device parameter (presence, type, range of enums) and
// then device::validate(): a file it accepts is a set the device accepts. The design summary and predictions are
// read when present (a hand-written file may have device_params and limits only). write_controller() is atomic.
// Errors name the file and the dotted field ("controller.json: field 'device_params.k[1]': not finite").
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "sea/base/fields.hpp"
#include "sea/design/design.hpp"
#include "sea/design/run_metrics.hpp"
#include "sea/device/controller.hpp"
#include "sea/io/error.hpp"

namespace sea::io {

inline constexpr const char* kControllerFormat = "sea-controller";
// Version 2 (sea-design 0.1.0 after issue 25): the prediction is the median and band over several noise seeds, its
// e from the measured y, and it names the input delay its plant has. Version 1 files are still read (one
// realization, no band: seeds == 0).
inline constexpr int kControllerVersion = 2;
inline constexpr int kControllerOldestVersion = 1;

using ComplexPair = std::array<double, 2>;  // [re, im]

struct ControllerDesignSummary {
  double sample_rate_hz = 0.0;
  double input_delay_s = 0.0;  // the model's input delay designed for (v2; 0 in a v1 file)
  // The delays the DOB's robust-stability test added to T/2 and the input delay (sea-design's computation_delay_s
  // and extra_delay_s). Written since 2026-12-24; delays_recorded says whether the file had them (older: 0).
  double computation_delay_s = 0.0;
  double extra_delay_s = 0.0;
  bool delays_recorded =
      false;  // not a field: set by the reader (always true for a document made by make_controller_document)
  double delayed_loop_radius = 0.0;  // Design::delayed_loop_radius (0 without a delay)
  std::vector<ComplexPair> poles_rad_s;
  std::vector<double> k;
  double feedforward = 0.0;
  std::vector<ComplexPair> discrete_loop_eigenvalues;
  std::string estimator;  // "observer" | "derivative"
  std::vector<ComplexPair> observer_poles_rad_s;
  bool ismc = false;
  std::string switching;    // "sign" | "saturation" | "implicit"
  std::string dmax_policy;  // "fixed" | "dob-ratio"
  double d_max = 0.0;
  double dob_ratio = 0.0;
  double d_floor = 0.0;
  double boundary_layer = 0.0;
  bool dob = false;
  int q_order = 0;
  double q_cutoff_hz = 0.0;
  std::vector<double> q_num;
  std::vector<double> q_den;
  double peak_delta_q = 0.0;
  double peak_frequency_hz = 0.0;
  double robust_margin = 0.0;
  double noise_gain = 0.0;
  double noise_d_e = 0.0;
};

struct ControllerLimits {
  double u_max = 0.0;  // u units; equals params.u_max
  double y_max = 0.0;  // y units; equals params.y_max (the device faults above it)
  int watchdog_ms = 100;
};

struct PredictedRun {
  std::string scenario = "paper";
  double duration_s = 0.0;
  std::string disturbance = "step";  // none | step | sine | random
  double disturbance_amplitude = 0.0;
  double disturbance_start_s = 0.0;
  double disturbance_frequency_hz = 0.0;
  double reference_amplitude = 0.0;
  double reference_start_s = 0.0;
  std::string plant = "nominal";
  std::string measurement = "observer";  // what the device measures: y only, through its estimator
  double input_delay_s = 0.0;            // the model's input delay, which the predicted plant has
  // Version 2: "measured y" (x1 = y / c0, as sea-run computes e); version 1: "true state" (the plant's x1).
  std::string e_from = "measured y";
  design::Metrics metrics;  // the selected controller, y measured: the median over the seeds (v1: one seed)
  // The band over `seeds` noise realizations (seeds first_seed, first_seed + 1, ...): per metric min..max.
  // seeds == 0: no band (a version 1 file, or a hand-written one).
  int seeds = 0;
  int first_seed = 1;
  design::Metrics low;
  design::Metrics high;
  double mean_d_e_low = 0.0;
  double mean_d_e_high = 0.0;
  design::Metrics full_state_metrics;  // the same with the whole state measured (the paper's simulation)
  double mean_d_e = 0.0;               // mean DOB estimate over the whole run (y measured; v2: the median)
  double mean_d_e_steady = 0.0;        // over the last 10 % (what the DOB settled on)
};

struct ControllerDocument {
  int version = kControllerVersion;  // as read (to_json_text always writes kControllerVersion)
  std::string tool_version;
  std::string model_file;
  std::string model_fnv1a64;  // hex of the FNV-1a 64 hash of the model file's bytes ("" if none)
  std::vector<double> model_num;
  std::vector<double> model_den;
  // sea-design's arguments as given but the model (MODEL.json, --num, --den) and its outputs (-o, --plot-dir): how
  // to make the same design for another model (sea-run's redesign advice); [] for the default design. nullopt: not
  // recorded (a file from before 2026-12-24, a design from a config the tools cannot name, such as Python's dict).
  std::optional<std::vector<std::string>> design_args;
  ControllerDesignSummary design;
  ControllerLimits limits;
  device::ControllerParams params;
  bool has_prediction = false;
  PredictedRun predicted;
};

}  // namespace sea::io

// The fields of controller.json that are plain values, each listed once for its writer and its reader
// (io/json_fields.hpp; a dotted name is a key of a nested object). Beside them, the document's code writes the
// format and version, device_params (through device::visit_fields), the limits' defaults, the prediction's
// band (written only for seeds > 0) and design_args (only when recorded).
template <>
struct sea::base::FieldList<sea::io::ControllerDesignSummary> {
  using S = sea::io::ControllerDesignSummary;
  static constexpr auto fields = std::tuple{field("sample_rate_hz", &S::sample_rate_hz),
                                            field("input_delay_s", &S::input_delay_s),
                                            field("computation_delay_s", &S::computation_delay_s),
                                            field("extra_delay_s", &S::extra_delay_s),
                                            field("delayed_loop_radius", &S::delayed_loop_radius),
                                            field("poles_rad_s", &S::poles_rad_s),
                                            field("k", &S::k),
                                            field("feedforward", &S::feedforward),
                                            field("discrete_loop_eigenvalues", &S::discrete_loop_eigenvalues),
                                            field("estimator", &S::estimator),
                                            field("observer_poles_rad_s", &S::observer_poles_rad_s),
                                            field("ismc", &S::ismc),
                                            field("switching", &S::switching),
                                            field("dmax_policy", &S::dmax_policy),
                                            field("d_max", &S::d_max),
                                            field("dob_ratio", &S::dob_ratio),
                                            field("d_floor", &S::d_floor),
                                            field("boundary_layer", &S::boundary_layer),
                                            field("dob", &S::dob),
                                            field("q.order", &S::q_order),
                                            field("q.cutoff_hz", &S::q_cutoff_hz),
                                            field("q.num", &S::q_num),
                                            field("q.den", &S::q_den),
                                            field("q.peak_delta_q", &S::peak_delta_q),
                                            field("q.peak_frequency_hz", &S::peak_frequency_hz),
                                            field("q.robust_margin", &S::robust_margin),
                                            field("q.noise_gain", &S::noise_gain),
                                            field("q.noise_d_e", &S::noise_d_e)};
};

template <>
struct sea::base::FieldList<sea::io::ControllerLimits> {
  using L = sea::io::ControllerLimits;
  static constexpr auto fields =
      std::tuple{field("u_max", &L::u_max), field("y_max", &L::y_max), field("watchdog_ms", &L::watchdog_ms)};
};

// The prediction's fields but its band (seeds, first_seed, low, high, mean_d_e_low / _high: "band" is written
// only when seeds > 0).
template <>
struct sea::base::FieldList<sea::io::PredictedRun> {
  using P = sea::io::PredictedRun;
  static constexpr auto fields = std::tuple{field("scenario.name", &P::scenario),
                                            field("scenario.duration_s", &P::duration_s),
                                            field("scenario.disturbance", &P::disturbance),
                                            field("scenario.disturbance_amplitude", &P::disturbance_amplitude),
                                            field("scenario.disturbance_start_s", &P::disturbance_start_s),
                                            field("scenario.disturbance_frequency_hz", &P::disturbance_frequency_hz),
                                            field("scenario.reference_amplitude", &P::reference_amplitude),
                                            field("scenario.reference_start_s", &P::reference_start_s),
                                            field("plant", &P::plant),
                                            field("measurement", &P::measurement),
                                            field("input_delay_s", &P::input_delay_s),
                                            field("e_from", &P::e_from),
                                            field("metrics", &P::metrics),
                                            field("full_state_metrics", &P::full_state_metrics),
                                            field("mean_d_e", &P::mean_d_e),
                                            field("mean_d_e_steady", &P::mean_d_e_steady)};
};

// The document's own fields: the tool's version and the model it was designed from.
template <>
struct sea::base::FieldList<sea::io::ControllerDocument> {
  using D = sea::io::ControllerDocument;
  static constexpr auto fields = std::tuple{
      field("tool_version", &D::tool_version), field("model.file", &D::model_file),
      field("model.fnv1a64", &D::model_fnv1a64), field("model.num", &D::model_num), field("model.den", &D::model_den)};
};

namespace sea::io {

// The document for a design: params, summary and limits filled; model file/hash, tool version and the
// prediction are the caller's (sea-design fills them).
ControllerDocument make_controller_document(const design::Design& d, int watchdog_ms = 100);

// FNV-1a 64 of a byte string, as 16 lowercase hex digits.
std::string fnv1a64_hex(const std::string& bytes);

std::string to_json_text(const ControllerDocument& doc);
// Errors: kParse (not JSON), kInvalid (field named; includes device::validate's refusal by name).
Result<ControllerDocument> parse_controller(const std::string& text, const std::string& path);
// Errors: those of parse_controller, kFileNotFound, kIo.
Result<ControllerDocument> read_controller(const std::string& path);
// Validates the params (device::validate) and writes atomically. Errors: kInvalid, kIo.
Result<void> write_controller(const ControllerDocument& doc, const std::string& path);

}  // namespace sea::io
