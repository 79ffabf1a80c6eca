// sea-identify's fit without its printing: logged signals in, the identification (or the one-line failure with
// its exit code) out. sea-identify's main reads the logs and prints; the Python module (apps/python) calls the
// same function on arrays, so `sea.identify(...)` and `sea-identify` give the same model.json byte for byte.
#pragma once

#include <expected>
#include <map>
#include <string>

#include "common/tool.hpp"
#include "sea/identify/identify.hpp"
#include "sea/io/csv_reader.hpp"

namespace sea::identify_app {

// A log as read by sea::io, as the signals identify() takes (moved, not copied).
identify::Signals to_signals(io::LogSignals&& log);

// A log recorded by sea-chirp or sea-run closes with `# end: ...`: "completed", or why the recording ended early
// (common/activity.hpp). Such a log is refused (exit 3, naming the file and its reason) unless accept_incomplete,
// which gives the warning to show instead (a chirp cut short does not sweep the band it was planned for). A log
// without the line is cut off when its `# log_version:` is 2 or more (the tool writes the line at every end:
// it was killed, or the file copied while recording), refused or warned about the same way; without the key
// (other recorders, older logs) it says nothing and is taken as it is. Returns the warning, "" if none.
std::expected<std::string, apps::Failure> check_complete(const std::string& path,
                                                         const std::map<std::string, std::string>& metadata,
                                                         bool accept_incomplete);

// identify() with its error codes mapped onto the exit codes (common/failure.hpp): bad options 2, no acceptable
// model or no convergence 6, anything else about the data 3.
std::expected<identify::IdentifyResult, apps::Failure> identify_signals(const identify::Signals& estimation,
                                                                        const identify::Signals* validation,
                                                                        const identify::IdentifyOptions& options);

}  // namespace sea::identify_app
