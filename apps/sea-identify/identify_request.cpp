#include "identify_request.hpp"

#include <utility>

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
  if (end == metadata.end() || end->second.starts_with("completed")) return std::string();
  const std::string what = path + ": the recording ended early (# end: " + end->second + ")";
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
