// sea_toolchain._core: the exception classes, the shared helpers of module.hpp, and the module's entry point.
#include "module.hpp"

#include <pybind11/stl.h>

#include <cstring>

#include "common/exit_codes.hpp"
#include "sea/version.hpp"

namespace sea::python {
namespace {

volatile std::sig_atomic_t g_interrupted = 0;
extern "C" void on_interrupt(int) { g_interrupted = 1; }

}  // namespace

std::vector<double> to_vector(const py::handle& a, const char* name) {
  py::array_t<double, py::array::c_style | py::array::forcecast> arr;
  try {
    arr = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(a);
  } catch (const py::error_already_set&) {
    arr = {};
  }
  if (!arr || arr.ndim() != 1) raise(std::string(name) + ": expected a 1-D array of numbers", apps::kExitUsage);
  std::vector<double> v(static_cast<std::size_t>(arr.shape(0)));
  if (!v.empty()) std::memcpy(v.data(), arr.data(), v.size() * sizeof(double));
  return v;
}

void parse_flags(CLI::App& app, const std::vector<std::string>& args) {
  std::vector<std::string> reversed(args.rbegin(), args.rend());  // CLI11 takes the words last to first
  try {
    app.parse(reversed);
  } catch (const CLI::ParseError& e) {
    raise(e.what(), apps::kExitUsage);
  }
}

InterruptScope::InterruptScope() {
  g_interrupted = 0;
  struct sigaction sa {};
  sa.sa_handler = on_interrupt;  // no SA_RESTART: a blocking poll returns at once
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, &old_int_);
  sigaction(SIGTERM, &sa, &old_term_);
}

InterruptScope::~InterruptScope() {
  sigaction(SIGINT, &old_int_, nullptr);
  sigaction(SIGTERM, &old_term_, nullptr);
}

const volatile std::sig_atomic_t* InterruptScope::flag() { return &g_interrupted; }
bool InterruptScope::interrupted() { return g_interrupted != 0; }

}  // namespace sea::python

PYBIND11_MODULE(_core, m) {
  namespace py = pybind11;
  using namespace sea::python;
  m.doc() = "The native part of sea_toolchain: the sea-toolchain C++ layers and the tools' request functions.";
  m.attr("__version__") = sea::kVersion;

  // The exception classes, one per exit code (README "Exit codes"); each carries exit_code.
  static py::object error = py::reinterpret_steal<py::object>(PyErr_NewExceptionWithDoc(
      "sea_toolchain.Error", "A sea-toolchain failure: the tools' one-line error.", PyExc_Exception, nullptr));
  error.attr("exit_code") = 1;
  m.attr("Error") = error;
  struct Kind {
    const char* name;
    const char* doc;
    int code;
  };
  static const Kind kinds[] = {
      {"UsageError", "Bad arguments or keywords (a tool would exit 2).", sea::apps::kExitUsage},
      {"DataError", "A bad input file, config or data, or an output that cannot be written (exit 3).",
       sea::apps::kExitBadInput},
      {"DeviceError", "A link or device failure: port, handshake, protocol, no answer (exit 4).", sea::apps::kExitLink},
      {"FaultError", "The device stopped on a fault: the watchdog, the y limit (exit 5).", sea::apps::kExitFault},
      {"FitError", "The data were read but no acceptable result was found (exit 6).", sea::apps::kExitNoResult},
  };
  static std::vector<std::pair<int, py::object>> classes;
  for (const Kind& k : kinds) {
    const std::string qualified = std::string("sea_toolchain.") + k.name;
    py::object cls =
        py::reinterpret_steal<py::object>(PyErr_NewExceptionWithDoc(qualified.c_str(), k.doc, error.ptr(), nullptr));
    cls.attr("exit_code") = k.code;
    m.attr(k.name) = cls;
    classes.emplace_back(k.code, cls);
  }
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const FailureError& e) {
      if (e.failure.code == sea::apps::kExitInterrupted) {
        PyErr_SetString(PyExc_KeyboardInterrupt, e.failure.message.c_str());
        return;
      }
      py::object cls = error;
      for (const auto& [code, c] : classes) {
        if (code == e.failure.code) cls = c;
      }
      py::object exc = cls(e.failure.message);
      exc.attr("exit_code") = e.failure.code;
      PyErr_SetObject(cls.ptr(), exc.ptr());
    } catch (const py::error_already_set&) {
      throw;  // a Python exception on its way (KeyboardInterrupt from PyErr_CheckSignals, ...)
    } catch (const py::builtin_exception&) {
      throw;  // pybind11's own (TypeError, ValueError, ...)
    } catch (const std::bad_alloc&) {
      throw;  // MemoryError
    } catch (const std::exception& e) {
      // What the tools' guard reports as "internal error: ..." and exit 1 (Tool::guard): sea.Error, exit_code 1.
      py::object exc = error(std::string("internal error: ") + e.what());
      PyErr_SetObject(error.ptr(), exc.ptr());
    }
  });

  bind_log(m);
  bind_identify(m);
  bind_design(m);
  bind_device(m);
}
