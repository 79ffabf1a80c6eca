#include "sea/device/protocol.hpp"

#include "sea/device/wire_bytes.hpp"

namespace sea::device {
namespace {

template <class... Ms>
const char* message_name(MsgId id, MessageList<Ms...>) {
  const char* name = "unknown message";
  (void)((Ms::kId == id ? (name = Ms::kName, true) : false) || ...);
  return name;
}

}  // namespace

// ---- every message: from its field list ---------------------------------------------------------
// NOLINTBEGIN(bugprone-macro-parentheses): M is a type name, which cannot be parenthesized.
#define SEA_DEVICE_MESSAGE_CODEC(M)                                                          \
  size_t encode(const M& m, uint8_t* out, size_t cap) { return encode_fields(m, out, cap); } \
  bool decode(const uint8_t* in, size_t n, M* out) { return decode_fields(in, n, out); }
// NOLINTEND(bugprone-macro-parentheses)
SEA_DEVICE_WIRE_MESSAGES(SEA_DEVICE_MESSAGE_CODEC)
#undef SEA_DEVICE_MESSAGE_CODEC

// ---- names --------------------------------------------------------------------------------------
const char* to_string(MsgId id) { return message_name(id, WireMessages{}); }

const char* to_string(Nack n) {
  switch (n) {
    case Nack::kOk: return "ok";
    case Nack::kBadFrame: return "bad frame";
    case Nack::kUnknownMsg: return "unknown message";
    case Nack::kBadLength: return "bad length";
    case Nack::kInvalidParam: return "invalid parameter";
    case Nack::kWrongState: return "wrong state";
    case Nack::kNoVerifiedParams: return "no verified parameters";
    case Nack::kHashMismatch: return "hash mismatch";
    case Nack::kFaultLatched: return "fault latched";
    case Nack::kBusy: return "busy";
  }
  return "unknown reason";
}

const char* to_string(Fault f) {
  switch (f) {
    case Fault::kNone: return "none";
    case Fault::kWatchdog: return "watchdog";
    case Fault::kYLimit: return "y limit";
    case Fault::kInvalidParams: return "invalid parameters";
    case Fault::kSensor: return "sensor";
    case Fault::kInternal: return "internal";
  }
  return "unknown fault";
}

const char* to_string(State s) {
  switch (s) {
    case State::kIdle: return "idle";
    case State::kExciting: return "exciting";
    case State::kRunning: return "running";
    case State::kFault: return "fault";
  }
  return "unknown state";
}

}  // namespace sea::device
