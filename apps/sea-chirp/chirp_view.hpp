// sea-chirp's side of the live view (common/view/): the chirp's u and y as the page plots them, with the
// planned u (the device's own chirp formula) behind the measured one, and the status line (progress over the
// planned samples, the link's counters, a fault). The server and the page are common/view's.
#pragma once

#include <memory>
#include <string>

#include "common/view/view_flags.hpp"
#include "sea/device/protocol.hpp"
#include "sea/io/chirp_config_json.hpp"
#include "sea/link/session.hpp"

namespace sea::chirp_app {

// Prints the URL line. Errors: the one line and its exit code (kExitUsage).
std::expected<std::unique_ptr<apps::view::LiveView>, apps::Failure> start_chirp_view(const apps::Tool& tool,
                                                                                     const apps::view::ViewFlags& flags,
                                                                                     const io::ChirpConfig& cfg);

apps::view::ViewSample view_sample(const device::TelemetryChirpMsg& m);

// `end` empty while the chirp runs; `fault` the fault's name when the device stopped on one.
apps::view::ViewStatus chirp_status(uint64_t last_seq, uint64_t planned, const link::LinkStats& stats,
                                    const std::string& end = {}, const std::string& fault = {});

}  // namespace sea::chirp_app
