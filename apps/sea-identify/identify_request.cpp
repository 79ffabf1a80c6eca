#include "identify_request.hpp"

#include <utility>

#include "common/exit_codes.hpp"

namespace sea::identify_app {

identify::Signals to_signals(io::LogSignals&& log) {
  identify::Signals s;
  s.t = std::move(log.t);
  s.u = std::move(log.u);
  s.y = std::move(log.y);
  s.seq = std::move(log.seq);
  s.lines = std::move(log.lines);
  s.source = std::move(log.path);
  return s;
}

std::expected<identify::IdentifyResult, apps::Failure> identify_signals(const identify::Signals& estimation,
                                                                        const identify::Signals* validation,
                                                                        const identify::IdentifyOptions& options) {
  auto result = identify::identify(estimation, validation, options);
  if (!result) {
    using identify::ErrorCode;
    const ErrorCode code = result.error().code;
    if (code == ErrorCode::kInvalidOptions)
      return std::unexpected(apps::Failure{result.error().message, apps::kExitUsage});
    if (code == ErrorCode::kNoAcceptableModel || code == ErrorCode::kDidNotConverge) {
      return std::unexpected(apps::Failure{result.error().message, apps::kExitNoResult});
    }
    return std::unexpected(apps::Failure{result.error().message, apps::kExitBadInput});
  }
  return std::move(*result);
}

}  // namespace sea::identify_app
