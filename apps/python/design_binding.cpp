// design() and Design: sea-design's computation (design_request.hpp) with its flags, and controller.json.
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <filesystem>
#include <optional>

#include "common/exit_codes.hpp"
#include "documents.hpp"
#include "module.hpp"
#include "sea-design/design_request.hpp"
#include "sea-design/flags.hpp"
#include "sea-design/report.hpp"
#include "sea/design/run_metrics.hpp"
#include "sea/io/atomic_file.hpp"

namespace sea::python {
namespace {

py::dict metrics_dict(const design::Metrics& m) {
  py::dict out;
  const auto names = design::metric_names();
  const auto values = design::metric_values(m);
  for (std::size_t i = 0; i < names.size() && i < values.size(); ++i) out[py::str(names[i])] = values[i];
  return out;
}

py::list complex_list(const std::vector<io::ComplexPair>& v) {
  py::list out;
  for (const auto& c : v) out.append(py::cast(std::complex<double>(c[0], c[1])));
  return out;
}

// model: a Model (in memory) or None (then the flags name MODEL.json or --num/--den); config_text: a config
// given as a dict, as JSON text; args: the rest of the flags as words.
Design make_design(const std::optional<Model>& model, const std::string& model_path,
                   const std::optional<std::string>& config_text, const std::vector<std::string>& args) {
  design_app::DesignFlags flags;
  CLI::App app;
  design_app::add_design_flags(app, flags);
  parse_flags(app, args);
  flags.design_args = design_app::design_arguments(app);
  if (model && (!flags.num.empty() || !flags.den.empty())) {
    raise("give MODEL.json or --num/--den, not both", apps::kExitUsage);  // load_model()'s rule for a Model too
  }
  flags.model_path = model ? model->path : model_path;
  std::optional<io::DesignConfig> config;
  if (config_text) {
    auto c = io::parse_design_config(*config_text, "config");
    if (!c) raise(apps::failure(c.error()));
    config = std::move(*c);
  }
  std::expected<design_app::ModelInput, apps::Failure> input =
      model ? design_app::model_input(model->doc, model->bytes, model->path.empty() ? "model" : model->path)
            : design_app::load_model(flags);
  if (!input) raise(input.error());
  Design d;
  std::optional<apps::Failure> failure;
  {
    py::gil_scoped_release release;
    auto setup = design_app::prepare_design(std::move(*input), flags, config);
    if (setup) {
      if (auto c = design_app::check_delay(*setup); !c) failure = c.error();
    }
    if (setup && !failure && flags.tune && !setup->plants.empty()) {
      if (auto t = design_app::tune(*setup); !t) failure = t.error();
    }
    if (!setup) {
      failure = setup.error();
    } else if (!failure) {
      // A config given as a dict has no file the recorded arguments could name: not recorded.
      d.doc = design_app::controller_document(
          *setup, flags.model_path,
          config_text ? std::nullopt : std::optional<std::vector<std::string>>(flags.design_args));
      d.report = design_app::design_report(setup->design);
      d.warnings = setup->design.warnings;
      if (setup->plants.empty()) {
        d.warnings.insert(d.warnings.begin(),
                          "the prediction needs a 2nd-order model without zeros (the simulated SEA's form); skipped");
      }
    }
  }
  if (PyErr_CheckSignals() != 0) throw py::error_already_set();
  if (failure) raise(*failure);
  return d;
}

}  // namespace

void bind_design(py::module_& m) {
  py::class_<Design>(m, "Design",
                     "An ISMC + DOB (or Kalman ESO) controller for the device with sea-design's prediction: "
                     "controller.json in memory (the file sea-design writes, byte for byte).")
      .def_property_readonly(
          "K", [](const Design& x) { return to_numpy(std::vector<double>(x.doc.design.k)); },
          "state feedback gains (u0 = K x + N r, the paper's sign convention as in the report)")
      .def_property_readonly(
          "N", [](const Design& x) { return x.doc.design.feedforward; }, "reference feedforward (unit DC gain)")
      .def_property_readonly(
          "sample_rate_hz", [](const Design& x) { return x.doc.design.sample_rate_hz; }, "device sample rate")
      .def_property_readonly(
          "poles", [](const Design& x) { return complex_list(x.doc.design.poles_rad_s); }, "closed-loop poles (rad/s)")
      .def_property_readonly(
          "q_cutoff_hz", [](const Design& x) { return x.doc.design.q_cutoff_hz; }, "Q(s) cutoff (Hz; 0 without DOB)")
      .def_property_readonly(
          "d_max", [](const Design& x) { return x.doc.design.d_max; }, "fixed switching gain D_max (u units)")
      .def_property_readonly(
          "estimator", [](const Design& x) { return x.doc.design.estimator; }, "the device's state estimate")
      .def_property_readonly(
          "prediction",
          [](const Design& x) -> py::object {
            if (!x.doc.has_prediction) return py::none();
            py::dict p = metrics_dict(x.doc.predicted.metrics);
            p["mean_d_e"] = x.doc.predicted.mean_d_e;
            p["mean_d_e_steady"] = x.doc.predicted.mean_d_e_steady;
            return p;
          },
          "sea-design's prediction of the stored scenario, y measured (max_abs_e, rms_e, ..., mean_d_e; the median "
          "over its noise seeds); None "
          "when the model is not the simulated SEA's form")
      .def_property_readonly(
          "prediction_band",
          [](const Design& x) -> py::object {
            const io::PredictedRun& p = x.doc.predicted;
            if (!x.doc.has_prediction || p.seeds == 0) return py::none();
            py::dict b;
            b["seeds"] = p.seeds;
            b["first_seed"] = p.first_seed;
            b["low"] = metrics_dict(p.low);
            b["high"] = metrics_dict(p.high);
            b["mean_d_e"] = py::make_tuple(p.mean_d_e_low, p.mean_d_e_high);
            return b;
          },
          "the band of the stored prediction over its noise seeds (controller.json version 2): seeds, first_seed, "
          "low and high per metric, mean_d_e (low, high); None without a band. sea-run judges a run against it.")
      .def_property_readonly(
          "full_state_prediction",
          [](const Design& x) -> py::object {
            if (!x.doc.has_prediction) return py::none();
            return metrics_dict(x.doc.predicted.full_state_metrics);
          },
          "the same scenario with the state measured (the paper's simulation)")
      .def_property_readonly(
          "report", [](const Design& x) { return x.report; }, "sea-design's printed design report")
      .def_property_readonly(
          "warnings", [](const Design& x) { return x.warnings; }, "the design's warnings, one line each")
      .def_property_readonly(
          "path", [](const Design& x) { return x.path; }, "the file it was loaded from or saved to ('' if neither)")
      .def(
          "to_json", [](const Design& x) { return io::to_json_text(x.doc); }, "controller.json's text")
      .def(
          "save",
          [](Design& x, const std::filesystem::path& file) {
            const std::string path = file.string();
            if (auto w = io::write_controller(x.doc, path); !w) raise(apps::failure(w.error()));
            x.path = path;
          },
          py::arg("path"), "Writes controller.json (whole or not at all), as sea-design -o does. Errors: DataError.")
      .def_static(
          "load",
          [](const std::filesystem::path& file) {
            const std::string path = file.string();
            auto doc = io::read_controller(path);
            if (!doc) raise(apps::failure(doc.error()));
            Design x;
            x.doc = std::move(*doc);
            x.path = path;
            return x;
          },
          py::arg("path"), "Reads and validates a controller.json. Errors: DataError naming the file and the field.");

  m.def("_design", &make_design, py::arg("model"), py::arg("model_path"), py::arg("config_text"), py::arg("args"),
        "sea-design's computation: a Model or a path, a config as JSON text or None, the tool's flags as words.");
}

}  // namespace sea::python
