// identify() and Model: sea-identify's fit (identify_request.hpp, options_from) on arrays, and model.json.
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <ctime>
#include <filesystem>
#include <optional>

#include "common/exit_codes.hpp"
#include "documents.hpp"
#include "module.hpp"
#include "sea-identify/flags.hpp"
#include "sea-identify/identify_request.hpp"
#include "sea-identify/model_output.hpp"
#include "sea/io/atomic_file.hpp"

namespace sea::python {
namespace {

// (t, u, y, seq, lines, source) from Python as the signals identify() takes.
identify::Signals signals_from(const py::tuple& s) {
  if (s.size() != 6) raise("internal: signals need 6 items", apps::kExitInternal);
  identify::Signals out;
  out.t = to_vector(s[0], "t");
  out.u = to_vector(s[1], "u");
  out.y = to_vector(s[2], "y");
  if (!s[3].is_none()) out.seq = to_vector(s[3], "seq");
  if (!s[4].is_none()) {
    const std::vector<double> lines = to_vector(s[4], "lines");
    out.lines.assign(lines.begin(), lines.end());
    if (out.lines.size() != out.t.size()) out.lines.clear();
  }
  out.source = s[5].cast<std::string>();
  return out;
}

py::array_t<double> array_of(std::vector<double> v) { return to_numpy(std::move(v)); }

Model fit(const py::tuple& estimation, const std::optional<py::tuple>& validation,
          const std::vector<std::string>& args) {
  identify_app::IdentifyFlags flags;
  CLI::App app;
  identify_app::add_identify_flags(app, flags);
  parse_flags(app, args);
  identify::Signals est = signals_from(estimation);
  std::optional<identify::Signals> val;
  if (validation) val = signals_from(*validation);
  // options_from wants the log's name (it is what model.json's data.file says, as for the tool).
  flags.log_path = est.source.empty() ? "<arrays>" : est.source;
  if (est.source.empty()) est.source = flags.log_path;
  const auto options = identify_app::options_from(flags);
  if (!options) raise(options.error());
  Model m;
  std::optional<apps::Failure> failure;
  {
    py::gil_scoped_release release;
    auto result = identify_app::identify_signals(est, val ? &*val : nullptr, *options);
    if (result) {
      m.doc = apps::to_model_document(*result, flags.log_path, flags.offset, flags.trim_s);
      m.report = result->report();
      m.warnings = result->warnings;
      const identify::Dataset& data = result->estimation.data;
      m.fit_y.assign(data.y.data(), data.y.data() + data.y.size());
      m.fit_y_sim.assign(result->fit.y_sim.data(), result->fit.y_sim.data() + result->fit.y_sim.size());
      m.fit_t.resize(m.fit_y.size());
      for (std::size_t k = 0; k < m.fit_t.size(); ++k) {
        m.fit_t[k] = data.t0_s + static_cast<double>(k) * data.sample_time_s;
      }
    } else {
      failure = result.error();
    }
  }
  if (PyErr_CheckSignals() != 0) throw py::error_already_set();  // Ctrl-C during the fit
  if (failure) raise(*failure);
  m.bytes = io::to_json_text(m.doc);
  return m;
}

py::dict named(const io::ModelDocument& d, bool std_dev) {
  py::dict out;
  for (const auto& p : d.parameters) out[py::str(p.name)] = std_dev ? p.std : p.value;
  return out;
}

}  // namespace

void bind_identify(py::module_& m) {
  py::class_<Model>(m, "Model",
                    "An identified transfer function G(s) = num / den with its uncertainty: model.json in memory "
                    "(the file sea-identify writes, byte for byte).")
      .def_property_readonly(
          "num", [](const Model& x) { return array_of(x.doc.num); }, "numerator, descending powers of s")
      .def_property_readonly(
          "den", [](const Model& x) { return array_of(x.doc.den); }, "denominator, descending powers of s (den[0] = 1)")
      .def_property_readonly(
          "params", [](const Model& x) { return named(x.doc, false); }, "the coefficients by name (b0, a1, a0, ...)")
      .def_property_readonly(
          "std", [](const Model& x) { return named(x.doc, true); }, "1-sigma of each coefficient, by name")
      .def_property_readonly(
          "cov",
          [](const Model& x) {
            const std::size_t n = x.doc.covariance.size();
            std::vector<double> flat;
            flat.reserve(n * n);
            for (const auto& row : x.doc.covariance) flat.insert(flat.end(), row.begin(), row.end());
            py::array_t<double> a = to_numpy(std::move(flat));
            return a.reshape({static_cast<py::ssize_t>(n), static_cast<py::ssize_t>(n)});
          },
          "covariance of the coefficients, in the order of params (n x n; empty when not computed)")
      .def_property_readonly(
          "friction",
          [](const Model& x) -> py::object {
            if (!x.doc.friction) return py::none();
            const io::ModelFriction& f = *x.doc.friction;
            py::dict d;
            d["model"] = f.model;
            d["coulomb_positive"] = f.law.coulomb_positive;
            d["coulomb_negative"] = f.law.coulomb_negative;
            d["stiction"] = f.law.stiction;
            d["stribeck_velocity"] = f.law.stribeck_velocity;
            d["coulomb_positive_std"] = f.law_std.coulomb_positive;
            d["coulomb_negative_std"] = f.law_std.coulomb_negative;
            d["stiction_std"] = f.law_std.stiction;
            d["stribeck_velocity_std"] = f.law_std.stribeck_velocity;
            d["decision"] = f.decision;
            return d;
          },
          "the friction model at the plant input (model.json's friction object as a dict: model, coulomb_positive, "
          "..., each with its _std, and decision), or None for a linear model")
      .def_property_readonly(
          "noise_std", [](const Model& x) { return x.doc.noise_std; }, "std of the output error (y units)")
      .def_property_readonly(
          "fit_percent", [](const Model& x) { return x.doc.metrics.fit_percent; }, "estimation fit (NRMSE, %)")
      .def_property_readonly(
          "input_delay_s", [](const Model& x) { return x.doc.input_delay_s; }, "input delay (s)")
      .def_property_readonly(
          "sample_time_s", [](const Model& x) { return x.doc.sample_time_s; }, "of the identification data (s)")
      .def_property_readonly(
          "path", [](const Model& x) { return x.path; }, "the file it was loaded from or saved to ('' if neither)")
      .def_property_readonly(
          "report", [](const Model& x) { return x.report; }, "sea-identify's printed report ('' for a loaded model)")
      .def_property_readonly(
          "warnings", [](const Model& x) { return x.warnings; }, "the fit's warnings, one line each")
      .def_property_readonly(
          "fit_t", [](const Model& x) { return array_of(x.fit_t); },
          "time of each sample the fit used (s; empty for a loaded model)")
      .def_property_readonly(
          "fit_y", [](const Model& x) { return array_of(x.fit_y); },
          "the measured output as the fit saw it (trimmed, start level removed), as in sea-identify's fit.png")
      .def_property_readonly(
          "fit_y_sim", [](const Model& x) { return array_of(x.fit_y_sim); },
          "the model's simulated output on the same samples (fit_y - fit_y_sim: the residual)")
      .def(
          "to_json", [](const Model& x) { return io::to_json_text(x.doc); }, "model.json's text")
      .def(
          "save",
          [](Model& x, const std::filesystem::path& file) {
            const std::string path = file.string();
            if (auto w = io::write_model(x.doc, path); !w) raise(apps::failure(w.error()));
            x.path = path;
            x.bytes = io::to_json_text(x.doc);
          },
          py::arg("path"), "Writes model.json (whole or not at all), as sea-identify -o does. Errors: DataError.")
      .def_static(
          "load",
          [](const std::filesystem::path& file) {
            const std::string path = file.string();
            auto doc = io::read_model(path);
            if (!doc) raise(apps::failure(doc.error()));
            Model x;
            x.doc = std::move(*doc);
            x.path = path;
            if (auto bytes = io::read_file(path)) x.bytes = std::move(*bytes);
            return x;
          },
          py::arg("path"), "Reads and validates a model.json. Errors: DataError naming the file and the field.")
      .def("__repr__", [](const Model& x) {
        std::string s = "Model(num=[";
        for (std::size_t i = 0; i < x.doc.num.size(); ++i) s += (i ? ", " : "") + std::to_string(x.doc.num[i]);
        s += "], den=[";
        for (std::size_t i = 0; i < x.doc.den.size(); ++i) s += (i ? ", " : "") + std::to_string(x.doc.den[i]);
        return s + "])";
      });

  // For tests/bench/python_identify_bench.py: the CPU ms of identify_signals() alone on the same signals and
  // options (what sea-identify does in-process before printing), timed in C++ so the bench can interleave it with
  // sea.identify calls in one process.
  m.def(
      "_identify_cpu_ms",
      [](const py::tuple& estimation, const std::vector<std::string>& args) {
        identify_app::IdentifyFlags flags;
        CLI::App app;
        identify_app::add_identify_flags(app, flags);
        parse_flags(app, args);
        const identify::Signals est = signals_from(estimation);
        flags.log_path = est.source.empty() ? "<arrays>" : est.source;
        const auto options = identify_app::options_from(flags);
        if (!options) raise(options.error());
        py::gil_scoped_release release;
        timespec t0{}, t1{};
        clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t0);
        const auto result = identify_app::identify_signals(est, nullptr, *options);
        clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t1);
        if (!result) raise(result.error());
        return 1e3 * static_cast<double>(t1.tv_sec - t0.tv_sec) + 1e-6 * static_cast<double>(t1.tv_nsec - t0.tv_nsec);
      },
      py::arg("estimation"), py::arg("args"));

  m.def("_identify", &fit, py::arg("estimation"), py::arg("validation"), py::arg("args"),
        "sea-identify's fit: signals (t, u, y, seq, lines, source) and the tool's flags as words.");
}

}  // namespace sea::python
