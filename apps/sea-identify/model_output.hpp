// sea-identify's outputs besides the report: the model.json document of an identification, and the
// --export snippets that rebuild the same G(s) in MATLAB (Control System Toolbox `tf`) or python-control.
#pragma once

#include <string>

#include "sea/identify/identify.hpp"
#include "sea/io/model_json.hpp"

namespace sea::apps {

// The model.json document of `result`. `offset` is the option's name (mean | initial | none).
io::ModelDocument to_model_document(const identify::IdentifyResult& result, const std::string& data_file,
                                    const std::string& offset, double trim_s);

// "matlab" or "python": code that builds G (with its input delay) and, as a comment, where it came from.
std::string export_snippet(const io::ModelDocument& model, const std::string& language);

// The path of the export file next to model.json: model.json -> model.m / model_tf.py.
std::string export_path(const std::string& model_path, const std::string& language);

}  // namespace sea::apps
