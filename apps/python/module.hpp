// The native part of the sea_toolchain Python package (sea_toolchain._core): what the bindings share. Every
// failure of the libraries and the tools' request functions reaches Python as a Failure (the tools' one-line
// error and exit code), raised by the translator in module.cpp as the exception class of that exit code.
#pragma once

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <signal.h>

#include <CLI/CLI.hpp>
#include <csignal>
#include <string>
#include <utility>
#include <vector>

#include "common/failure.hpp"
#include "common/tool.hpp"

namespace sea::python {

namespace py = pybind11;

// Thrown by the bindings; module.cpp turns it into sea.UsageError (2), DataError (3), DeviceError (4),
// FaultError (5), FitError (6) or sea.Error (any other code), with the message as is.
struct FailureError {
  apps::Failure failure;
};

[[noreturn]] inline void raise(apps::Failure f) { throw FailureError{std::move(f)}; }
[[noreturn]] inline void raise(std::string message, int code) { raise(apps::Failure{std::move(message), code}); }

// A numpy array that owns `v` (moved, not copied: the array's base is a capsule that deletes it).
inline py::array_t<double> to_numpy(std::vector<double>&& v) {
  auto* owned = new std::vector<double>(std::move(v));
  py::capsule free_when_done(owned, [](void* p) { delete static_cast<std::vector<double>*>(p); });
  return py::array_t<double>({static_cast<py::ssize_t>(owned->size())}, {static_cast<py::ssize_t>(sizeof(double))},
                             owned->data(), free_when_done);
}

// A 1-D array of doubles (any sequence numpy can convert) as the std::vector the libraries take: one memcpy
// for a contiguous float64 array, a conversion otherwise.
std::vector<double> to_vector(const py::handle& a, const char* name);

// The tools' flags from Python keywords, parsed by the tool's own CLI11 definition: `args` are the command
// line words the Python layer built ("--poles", "2", ...). A bad flag raises UsageError with CLI11's message.
void parse_flags(CLI::App& app, const std::vector<std::string>& args);

// Restores Python's SIGINT handler when it goes out of scope; while it lives, SIGINT and SIGTERM set
// interrupted() (the flag the tools' loops poll), as the tools' own handler does.
class InterruptScope {
 public:
  InterruptScope();
  ~InterruptScope();
  InterruptScope(const InterruptScope&) = delete;
  InterruptScope& operator=(const InterruptScope&) = delete;
  static const volatile std::sig_atomic_t* flag();
  static bool interrupted();

 private:
  struct sigaction old_int_ {};
  struct sigaction old_term_ {};
};

void bind_log(py::module_& m);
void bind_identify(py::module_& m);
void bind_design(py::module_& m);
void bind_device(py::module_& m);

}  // namespace sea::python
