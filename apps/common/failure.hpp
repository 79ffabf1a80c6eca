// The one mapping from what went wrong to the exit code (exit_codes.hpp), for all five tools: every error
// value a library returns is turned into a tool's Failure here and nowhere else, so a file error is 3 wherever
// it happens (reading a config, writing model.json, a log write that fails in the middle of a run), a bad flag
// value is 2, a link or device failure 4, a device fault 5. How a device activity ended maps the same way
// (activity.hpp: exit_code(const ActivityEnd&)).
//
//   if (!doc) return tool.fail(failure(doc.error()));
//   if (!fit) return tool.fail(failure(fit.error(), log_path + ": "));
#pragma once

#include <string>

#include "common/exit_codes.hpp"
#include "common/tool.hpp"
#include "sea/design/error.hpp"
#include "sea/identify/error.hpp"
#include "sea/io/error.hpp"
#include "sea/link/error.hpp"
#include "sea/lti/error.hpp"
#include "sea/plant/error.hpp"
#include "sea/sim/error.hpp"

namespace sea::apps {

// Files: a file that cannot be read, parsed or written, or whose values are out of range: 3.
int exit_code(io::ErrorCode code);
// The link: a bad port option (an unknown baud rate) is usage (2); the device refusing what the input asked for
// (a NACK: chirp parameters, a controller or a reference it finds invalid) is bad input (3); a fault 5; anything
// else (no port, no answer, a protocol mismatch, a lost link) 4.
int exit_code(link::ErrorCode code);
// Identification: bad options 2, a fit that converged to nothing acceptable 6, data that cannot be used 3.
int exit_code(identify::ErrorCode code);
// Design: a model or a request that cannot give a working controller is bad input (3).
int exit_code(design::ErrorCode code);
// A model's numbers (lti) or a plant's (plant) that cannot be used: bad input (3).
int exit_code(lti::ErrorCode code);
int exit_code(plant::ErrorCode code);
// The virtual SEA's PTY (sea-sim): a link failure (4).
int exit_code(sim::ErrorCode code);

// The Failure for a library's error: its message (between `prefix` and `suffix`) and its exit code.
template <class E>
Failure failure(const E& error, const std::string& prefix = {}, const std::string& suffix = {}) {
  return Failure{prefix + error.message + suffix, exit_code(error.code)};
}

}  // namespace sea::apps
