#include "common/failure.hpp"

namespace sea::apps {

// An output that exists without --force is a usage matter (2); every other file error is 3.
int exit_code(io::ErrorCode code) { return code == io::ErrorCode::kExists ? kExitUsage : kExitBadInput; }

int exit_code(link::ErrorCode code) {
  switch (code) {
    case link::ErrorCode::kInvalid: return kExitUsage;
    case link::ErrorCode::kNack: return kExitBadInput;
    case link::ErrorCode::kFault: return kExitFault;
    case link::ErrorCode::kOpen:
    case link::ErrorCode::kBusy:
    case link::ErrorCode::kIo:
    case link::ErrorCode::kDisconnected:
    case link::ErrorCode::kTimeout:
    case link::ErrorCode::kProtocol: return kExitLink;
  }
  return kExitLink;
}

int exit_code(identify::ErrorCode code) {
  switch (code) {
    case identify::ErrorCode::kInvalidOptions: return kExitUsage;
    case identify::ErrorCode::kDidNotConverge:
    case identify::ErrorCode::kNoAcceptableModel: return kExitNoResult;
    case identify::ErrorCode::kBadData:
    case identify::ErrorCode::kTooFewSamples:
    case identify::ErrorCode::kNotExcited:
    case identify::ErrorCode::kNumerical: return kExitBadInput;
  }
  return kExitBadInput;
}

// A delay the loop cannot take is a result not found (6); every other design error is the request's (3).
int exit_code(design::ErrorCode code) {
  return code == design::ErrorCode::kDelayNotTolerated ? kExitNoResult : kExitBadInput;
}

int exit_code(lti::ErrorCode /*code*/) { return kExitBadInput; }
int exit_code(plant::ErrorCode /*code*/) { return kExitBadInput; }

int exit_code(sim::ErrorCode /*code*/) { return kExitLink; }

}  // namespace sea::apps
