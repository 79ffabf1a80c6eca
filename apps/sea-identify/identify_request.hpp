// sea-identify's fit without its printing: logged signals in, the identification (or the one-line failure with
// its exit code) out. sea-identify's main reads the logs and prints; the Python module (apps/python) calls the
// same function on arrays, so `sea.identify(...)` and `sea-identify` give the same model.json byte for byte.
#pragma once

#include <expected>

#include "common/tool.hpp"
#include "sea/identify/identify.hpp"
#include "sea/io/csv_reader.hpp"

namespace sea::identify_app {

// A log as read by sea::io, as the signals identify() takes (moved, not copied).
identify::Signals to_signals(io::LogSignals&& log);

// identify() with its error codes mapped onto the exit codes: bad options 2, no acceptable model or no
// convergence 6, anything else about the data 3.
std::expected<identify::IdentifyResult, apps::Failure> identify_signals(const identify::Signals& estimation,
                                                                        const identify::Signals* validation,
                                                                        const identify::IdentifyOptions& options);

}  // namespace sea::identify_app
