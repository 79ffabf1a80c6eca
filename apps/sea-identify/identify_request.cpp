#include "identify_request.hpp"

#include <utility>

#include "common/device_log.hpp"
#include "common/exit_codes.hpp"
#include "common/failure.hpp"

namespace sea::identify_app {

identify::Signals to_signals(io::LogSignals&& log) {
  return {.t = std::move(log.t),
          .u = std::move(log.u),
          .y = std::move(log.y),
          .seq = std::move(log.seq),
          .r = std::move(log.r),
          .lines = std::move(log.lines),
          .source = std::move(log.path)};
}

std::expected<std::string, apps::Failure> check_complete(const std::string& path,
                                                         const std::map<std::string, std::string>& metadata,
                                                         bool accept_incomplete) {
  const auto end = metadata.find("end");
  std::string what;
  if (end == metadata.end()) {
    // A device log of version 2 on closes with `# end:` (common/device_log.hpp); one without it was cut off. An
    // older log, or one from another recorder, need not have the line.
    const auto version = metadata.find(apps::kLogVersionKey);
    if (version == metadata.end() || version->second == "1") return std::string();
    what = path + ": the recording has no closing '# end:' line (log_version " + version->second +
           " logs always end with one): it was cut off while recording";
  } else if (end->second.starts_with("completed")) {
    return std::string();
  } else {
    what = path + ": the recording ended early (# end: " + end->second + ")";
  }
  if (!accept_incomplete) {
    return std::unexpected(apps::Failure{
        what + "; record it again, or pass --accept-incomplete to identify from what it holds", apps::kExitBadInput});
  }
  return what + "; identifying from what it holds (--accept-incomplete): the excitation is not the one planned";
}

std::expected<identify::IdentifyResult, apps::Failure> identify_signals(const identify::Signals& estimation,
                                                                        const identify::Signals* validation,
                                                                        const identify::IdentifyOptions& options) {
  auto result = identify::identify(estimation, validation, options);
  if (!result) return std::unexpected(apps::failure(result.error()));
  return std::move(*result);
}

}  // namespace sea::identify_app
