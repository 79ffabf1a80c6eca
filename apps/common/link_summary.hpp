// The line a tool appends to its log (a closing `#` comment) saying what the link lost, refused or re-sent
// during the session, from the Session's counters (link/session.hpp LinkStats). Only loss counters: on a
// clean link they are all 0, so the same run gives the same log (frame and ping counts depend on the
// wall clock and are left out). Samples the device never sent (an activity that ended early) are not link
// losses: the `# samples:` line beside it (activity.hpp samples_line) counts every row missing.
#pragma once

#include <string>

#include "sea/link/session.hpp"

namespace sea::apps {

inline std::string link_summary(const sea::link::LinkStats& s) {
  return "link: " + std::to_string(s.bad_frames) + " frames rejected (COBS/CRC), " + std::to_string(s.stale_telemetry) +
         " duplicate or late telemetry frames dropped, " + std::to_string(s.missing_samples) +
         " samples dropped by the link (sequence gaps), " + std::to_string(s.retries) + " commands re-sent";
}

}  // namespace sea::apps
