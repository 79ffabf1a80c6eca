// sea-run's side of the live view (common/view/): what the page plots (y and r against the designed nominal
// response, u and its parts u0 / u_d / d_e, s2), a run sample as a view sample, and the status line the page
// shows. The server and the page are common/view's; this file only says what a run is to them.
#pragma once

#include <memory>
#include <string>

#include "common/view/view_flags.hpp"
#include "controller_input.hpp"
#include "run_loop.hpp"
#include "sea/device/reference.hpp"
#include "sea/link/session.hpp"

namespace sea::run {

// The run's view: the panels, and behind y the nominal closed loop's response to the reference (the
// designed response, as in run_tracking.png), computed for the first min(duration, 60 s); the prediction's
// metrics as notes. Prints the URL line. Errors: the one line and its exit code (kExitUsage).
std::expected<std::unique_ptr<apps::view::LiveView>, apps::Failure> start_run_view(
    const apps::Tool& tool, const apps::view::ViewFlags& flags, const LoadedController& ctrl,
    const device::ReferenceParams& reference, const device::ReferenceTable& table, double duration_s);

apps::view::ViewSample view_sample(const RunSample& s);

// The page's status while the run goes on (state, progress over duration_s, the link's counters, a fault).
apps::view::ViewStatus run_status(const RunOutcome& so_far, const link::LinkStats& stats, double duration_s);

// The last status: how the run ended (and the fault, with its device time), the device's STATS line.
apps::view::ViewStatus final_status(const RunOutcome& outcome, const link::LinkStats& stats,
                                    const std::string& device_stats, double duration_s);

}  // namespace sea::run
