// The Python objects over the tools' documents: a Model is model.json in memory (sea-identify's output), a
// Design is controller.json in memory (sea-design's). save() writes the same file the tool writes.
#pragma once

#include <string>
#include <vector>

#include "sea/io/controller_json.hpp"
#include "sea/io/model_json.hpp"

namespace sea::python {

struct Model {
  io::ModelDocument doc;
  std::string path;    // the file it was loaded from or saved to ("" for a fresh fit)
  std::string bytes;   // that file's text (what sea-design hashes into controller.json)
  std::string report;  // sea-identify's printed report (fits only)
  std::vector<std::string> warnings;
  // Fits only: the estimation data as the fit saw it (trimmed, start levels removed) and the model's output on it.
  std::vector<double> fit_t, fit_y, fit_y_sim;
};

struct Design {
  io::ControllerDocument doc;
  std::string path;    // the file it was loaded from or saved to
  std::string report;  // sea-design's printed design report (designs only)
  std::vector<std::string> warnings;
};

}  // namespace sea::python
