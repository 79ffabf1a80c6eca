// The wire protocol's messages, shared by the device and the host (the full spec is README.md beside this
// file; the schema text and its hash are schema.hpp, the typed dispatch of a received frame dispatch.hpp).
//
// Every message is a plain struct of its fields with their field list in wire order (kFields,
// wire_fields.hpp). Its traits (id, schema name, kind, the reply it expects) are one row of
// SEA_DEVICE_WIRE_MESSAGES below, and MessageTraits<M> holds them with the payload size computed from the
// field list (kSize, or kMinSize/kMaxSize when it carries a byte run). From the list and the row follow:
//   size_t encode(const M&, uint8_t* out, size_t cap)  // payload bytes; 0 if cap is too small
//   bool decode(const uint8_t* in, size_t n, M* out)    // false if n is not a valid length for M
// to_string(MsgId), the schema text, and the dispatch of a frame to a handler of its type. Fields are
// little-endian and written byte by byte (wire_bytes.hpp); enum fields are carried as their u8 value and
// decoded without checking their range (the receiver validates). encode_message() wraps a message into a
// complete wire frame (frame.hpp). Change kProtocolVersion for any incompatible change.
//
// Adding a message: its id in MsgId, its struct with kFields, its row in SEA_DEVICE_WIRE_MESSAGES.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <tuple>

#include "sea/device/chirp.hpp"
#include "sea/device/controller_params.hpp"
#include "sea/device/frame.hpp"
#include "sea/device/reference.hpp"
#include "sea/device/wire_fields.hpp"

namespace sea::device {

// 2: STATS_READ / STATS (link and timing counters). 3: the chirp reference (RUN_START gains frequency_end_hz and
// sweep_s).
inline constexpr uint16_t kProtocolVersion = 3;

enum class MsgId : uint8_t {
  // host -> device
  kHello = 0x01,
  kPing = 0x02,
  kStop = 0x03,
  kClearFault = 0x04,
  kSetLimits = 0x05,
  kStatsRead = 0x06,
  kChirpStart = 0x10,
  kParamWrite = 0x20,
  kParamCommit = 0x21,
  kParamRead = 0x22,
  kRefPoint = 0x28,
  kRunStart = 0x30,
  // device -> host
  kInfo = 0x81,
  kAck = 0x82,
  kNack = 0x83,
  kFault = 0x84,
  kStats = 0x85,
  kTelemetryChirp = 0x90,
  kTelemetryRun = 0x91,
  kParamData = 0xA2,
};

enum class Nack : uint8_t {
  kOk = 0,
  kBadFrame,          // reserved: corrupt frames are dropped unanswered (id/seq cannot be trusted)
  kUnknownMsg,        // id not a host->device command
  kBadLength,         // payload length wrong for the id
  kInvalidParam,      // values refused; detail = ChirpError / ParamError / ReferenceError / LimitsError
  kWrongState,        // command not allowed in the current state
  kNoVerifiedParams,  // RUN_START / PARAM_READ without a committed parameter set
  kHashMismatch,      // hash differs from the staged blob's / the committed set's
  kFaultLatched,      // a fault is latched: CLEAR_FAULT first
  kBusy,              // exciting or running: STOP first
};

enum class Fault : uint8_t { kNone = 0, kWatchdog, kYLimit, kInvalidParams, kSensor, kInternal };

enum class State : uint8_t { kIdle = 0, kExciting, kRunning, kFault };

// Refusal details for SET_LIMITS (Nack::kInvalidParam).
enum class LimitsError : uint8_t { kOk = 0, kNonFinite, kUMax, kYMax, kWatchdog };

const char* to_string(MsgId id);
const char* to_string(Nack n);
const char* to_string(Fault f);
const char* to_string(State s);
const char* to_string(LimitsError e);

// Telemetry flag bits.
inline constexpr uint8_t kFlagSaturated = 0x01;
inline constexpr uint8_t kFlagLast = 0x02;  // last sample of the activity (chirp done / run ended)
inline constexpr uint8_t kFlagFault = 0x04;

inline constexpr size_t kMaxParamChunk = 48;
inline constexpr size_t kDeviceNameSize = 16;

// ---- host -> device -----------------------------------------------------------------------------
struct HelloCmd {
  static constexpr std::tuple<> kFields{};
};
struct PingCmd {
  static constexpr std::tuple<> kFields{};
};
struct StopCmd {
  static constexpr std::tuple<> kFields{};
};
struct ClearFaultCmd {
  static constexpr std::tuple<> kFields{};
};
struct StatsReadCmd {
  static constexpr std::tuple<> kFields{};
};

struct SetLimitsCmd {
  float u_max = 0.0f;
  float y_max = 0.0f;
  uint16_t watchdog_ms = 100;
  static constexpr auto kFields = std::tuple{field("u_max", &SetLimitsCmd::u_max), field("y_max", &SetLimitsCmd::y_max),
                                             field("watchdog_ms", &SetLimitsCmd::watchdog_ms)};
};

struct ChirpStartCmd {
  ChirpParams chirp{};
  static constexpr auto kFields = std::tuple{field("chirp", &ChirpStartCmd::chirp)};
};

struct ParamWriteCmd {
  uint16_t offset = 0;
  uint8_t n = 0;  // <= kMaxParamChunk; the payload is exactly 3 + n bytes
  std::array<uint8_t, kMaxParamChunk> bytes{};
  static constexpr auto kFields = std::tuple{field("offset", &ParamWriteCmd::offset), field("n", &ParamWriteCmd::n),
                                             byte_run_field("bytes", &ParamWriteCmd::bytes, &ParamWriteCmd::n)};
};

struct ParamCommitCmd {
  uint16_t total_length = 0;
  uint32_t expected_hash = 0;  // CRC-32/IEEE of the blob
  static constexpr auto kFields = std::tuple{field("total_length", &ParamCommitCmd::total_length),
                                             field("expected_hash", &ParamCommitCmd::expected_hash)};
};

struct ParamReadCmd {
  uint16_t offset = 0;
  uint8_t n = 0;
  static constexpr auto kFields = std::tuple{field("offset", &ParamReadCmd::offset), field("n", &ParamReadCmd::n)};
};

struct RefPointCmd {
  uint8_t index = 0;
  uint8_t count = 0;  // total points in the table
  float t_s = 0.0f;
  float r = 0.0f;
  static constexpr auto kFields = std::tuple{field("index", &RefPointCmd::index), field("count", &RefPointCmd::count),
                                             field("t_s", &RefPointCmd::t_s), field("r", &RefPointCmd::r)};
};

struct RunStartCmd {
  uint32_t param_hash = 0;
  ReferenceParams reference{};
  uint16_t decimate = 1;
  static constexpr auto kFields =
      std::tuple{field("param_hash", &RunStartCmd::param_hash), field("reference", &RunStartCmd::reference),
                 field("decimate", &RunStartCmd::decimate)};
};

// ---- device -> host -----------------------------------------------------------------------------
struct InfoMsg {
  std::array<char, kDeviceNameSize> name{};  // zero padded, not necessarily zero terminated
  uint8_t fw_major = 0;
  uint8_t fw_minor = 0;
  uint8_t fw_patch = 0;
  uint16_t protocol_version = 0;
  uint32_t schema_hash = 0;
  uint32_t max_sample_rate_hz = 0;
  float u_max = 0.0f;  // limits in force (after SET_LIMITS)
  float y_max = 0.0f;
  uint16_t watchdog_ms = 0;
  State state = State::kIdle;
  Fault fault = Fault::kNone;
  uint32_t sample_rate_hz = 0;  // current sample rate (an addition to the contract's INFO)
  static constexpr auto kFields = std::tuple{field("name", &InfoMsg::name),
                                             field("fw_major", &InfoMsg::fw_major),
                                             field("fw_minor", &InfoMsg::fw_minor),
                                             field("fw_patch", &InfoMsg::fw_patch),
                                             field("protocol_version", &InfoMsg::protocol_version),
                                             field("schema_hash", &InfoMsg::schema_hash),
                                             field("max_sample_rate_hz", &InfoMsg::max_sample_rate_hz),
                                             field("u_max", &InfoMsg::u_max),
                                             field("y_max", &InfoMsg::y_max),
                                             field("watchdog_ms", &InfoMsg::watchdog_ms),
                                             field("state", &InfoMsg::state),
                                             field("fault", &InfoMsg::fault),
                                             field("sample_rate_hz", &InfoMsg::sample_rate_hz)};
};

struct AckMsg {
  MsgId msg_id{};
  uint32_t value = 0;  // PARAM_COMMIT: the CRC-32 of the set; PING: state | fault << 8; else 0
  static constexpr auto kFields = std::tuple{field("msg_id", &AckMsg::msg_id), field("value", &AckMsg::value)};
};

struct NackMsg {
  MsgId msg_id{};
  Nack reason = Nack::kOk;
  uint8_t detail = 0;
  static constexpr auto kFields = std::tuple{field("msg_id", &NackMsg::msg_id), field("reason", &NackMsg::reason),
                                             field("detail", &NackMsg::detail)};
};

struct FaultMsg {
  Fault code = Fault::kNone;
  uint32_t t_us = 0;  // since the start of the activity
  static constexpr auto kFields = std::tuple{field("code", &FaultMsg::code), field("t_us", &FaultMsg::t_us)};
};

// The device's link and timing counters, all since power-up (never reset while the device runs). The
// device keeps them as the StatsMsg part of its DeviceStats (device.hpp), so STATS sends that part as is.
struct StatsMsg {
  uint32_t frames_received = 0;    // good frames (CRC ok)
  uint32_t frames_rejected = 0;    // bad COBS, bad CRC, too short or oversize: dropped unanswered
  uint32_t replays = 0;            // retries answered from the reply cache
  uint32_t frames_sent = 0;        // frames the transmit driver accepted
  uint32_t replies_dropped = 0;    // answers to commands the transmit driver refused
  uint32_t telemetry_dropped = 0;  // device-originated frames (telemetry, FAULT) refused
  uint32_t overruns = 0;           // sample ticks that came late (reported by the sample timer)
  uint32_t worst_tick_us = 0;      // longest Device::tick() measured by the board (0: not measured)
  uint32_t ticks = 0;              // sample ticks
  static constexpr auto kFields = std::tuple{field("frames_received", &StatsMsg::frames_received),
                                             field("frames_rejected", &StatsMsg::frames_rejected),
                                             field("replays", &StatsMsg::replays),
                                             field("frames_sent", &StatsMsg::frames_sent),
                                             field("replies_dropped", &StatsMsg::replies_dropped),
                                             field("telemetry_dropped", &StatsMsg::telemetry_dropped),
                                             field("overruns", &StatsMsg::overruns),
                                             field("worst_tick_us", &StatsMsg::worst_tick_us),
                                             field("ticks", &StatsMsg::ticks)};
};

struct ParamDataMsg {
  uint16_t offset = 0;
  uint8_t n = 0;
  std::array<uint8_t, kMaxParamChunk> bytes{};
  static constexpr auto kFields = std::tuple{field("offset", &ParamDataMsg::offset), field("n", &ParamDataMsg::n),
                                             byte_run_field("bytes", &ParamDataMsg::bytes, &ParamDataMsg::n)};
};

struct TelemetryChirpMsg {
  uint32_t seq = 0;   // sample index since the start of the activity
  uint32_t t_us = 0;  // device clock since the start of the activity (wraps after ~71.6 min)
  float u = 0.0f;     // applied (after saturation)
  float y = 0.0f;
  uint8_t flags = 0;
  static constexpr auto kFields = std::tuple{
      field("seq", &TelemetryChirpMsg::seq), field("t_us", &TelemetryChirpMsg::t_us), field("u", &TelemetryChirpMsg::u),
      field("y", &TelemetryChirpMsg::y), field("flags", &TelemetryChirpMsg::flags)};
};

struct TelemetryRunMsg {
  uint32_t seq = 0;
  uint32_t t_us = 0;
  float r = 0.0f;
  float y = 0.0f;
  float u = 0.0f;  // applied (after saturation)
  float u0 = 0.0f;
  float u_d = 0.0f;
  float d_e = 0.0f;
  float s2 = 0.0f;
  uint8_t flags = 0;
  uint32_t param_hash = 0;
  static constexpr auto kFields = std::tuple{field("seq", &TelemetryRunMsg::seq),
                                             field("t_us", &TelemetryRunMsg::t_us),
                                             field("r", &TelemetryRunMsg::r),
                                             field("y", &TelemetryRunMsg::y),
                                             field("u", &TelemetryRunMsg::u),
                                             field("u0", &TelemetryRunMsg::u0),
                                             field("u_d", &TelemetryRunMsg::u_d),
                                             field("d_e", &TelemetryRunMsg::d_e),
                                             field("s2", &TelemetryRunMsg::s2),
                                             field("flags", &TelemetryRunMsg::flags),
                                             field("param_hash", &TelemetryRunMsg::param_hash)};
};

// ---- traits: one row per message ------------------------------------------------------------------
// kCommand: host -> device, changes the device; its reply is cached, so a retry (same id and seq) is
//           answered from the cache without applying it twice.
// kQuery:   host -> device, executed afresh every time (HELLO, PING and the reads); the reply cache is left
//           alone, so a heartbeat between a command and its retry is harmless.
// kReport:  device -> host.
enum class MsgKind : uint8_t { kCommand, kQuery, kReport };

// X(type, MsgId, schema name, kind, the reply a host->device message gets on success, the enum its
// NACK kInvalidParam's detail byte holds). void: none. The order is the schema's.
#define SEA_DEVICE_WIRE_MESSAGES(X)                                             \
  X(HelloCmd, kHello, "HELLO", kQuery, InfoMsg, void)                           \
  X(PingCmd, kPing, "PING", kQuery, AckMsg, void)                               \
  X(StopCmd, kStop, "STOP", kCommand, AckMsg, void)                             \
  X(ClearFaultCmd, kClearFault, "CLEAR_FAULT", kCommand, AckMsg, void)          \
  X(SetLimitsCmd, kSetLimits, "SET_LIMITS", kCommand, AckMsg, LimitsError)      \
  X(StatsReadCmd, kStatsRead, "STATS_READ", kQuery, StatsMsg, void)             \
  X(ChirpStartCmd, kChirpStart, "CHIRP_START", kCommand, AckMsg, ChirpError)    \
  X(ParamWriteCmd, kParamWrite, "PARAM_WRITE", kCommand, AckMsg, void)          \
  X(ParamCommitCmd, kParamCommit, "PARAM_COMMIT", kCommand, AckMsg, ParamError) \
  X(ParamReadCmd, kParamRead, "PARAM_READ", kQuery, ParamDataMsg, void)         \
  X(RefPointCmd, kRefPoint, "REF_POINT", kCommand, AckMsg, ReferenceError)      \
  X(RunStartCmd, kRunStart, "RUN_START", kCommand, AckMsg, ReferenceError)      \
  X(InfoMsg, kInfo, "INFO", kReport, void, void)                                \
  X(AckMsg, kAck, "ACK", kReport, void, void)                                   \
  X(NackMsg, kNack, "NACK", kReport, void, void)                                \
  X(FaultMsg, kFault, "FAULT", kReport, void, void)                             \
  X(StatsMsg, kStats, "STATS", kReport, void, void)                             \
  X(ParamDataMsg, kParamData, "PARAM_DATA", kReport, void, void)                \
  X(TelemetryChirpMsg, kTelemetryChirp, "TELEMETRY_CHIRP", kReport, void, void) \
  X(TelemetryRunMsg, kTelemetryRun, "TELEMETRY_RUN", kReport, void, void)

template <class M>
struct MessageTraits;

template <class M, MsgId Id, MsgKind Kind, class ReplyMsg, class DetailEnum>
struct MessageTraitsOf {
  using Payload = M;
  using Reply = ReplyMsg;         // void for a device -> host message
  using NackDetail = DetailEnum;  // void: the detail byte is a bare number
  static constexpr MsgId kId = Id;
  static constexpr MsgKind kKind = Kind;
  static constexpr bool kToDevice = Kind != MsgKind::kReport;
  static constexpr size_t kMinSize = wire_min_size<M>();  // without its byte run
  static constexpr size_t kMaxSize = wire_max_size<M>();  // with its byte run full
  static constexpr bool kFixedSize = kMinSize == kMaxSize;
  static constexpr size_t kSize = kMinSize;  // the payload size of a message without a byte run
};

// NOLINTBEGIN(bugprone-macro-parentheses): M, R and D are type names, which cannot be parenthesized.
#define SEA_DEVICE_MESSAGE_TRAITS(M, ID, NAME, KIND, R, D)                       \
  template <>                                                                    \
  struct MessageTraits<M> : MessageTraitsOf<M, MsgId::ID, MsgKind::KIND, R, D> { \
    static constexpr const char* kName = NAME;                                   \
  };
SEA_DEVICE_WIRE_MESSAGES(SEA_DEVICE_MESSAGE_TRAITS)
#undef SEA_DEVICE_MESSAGE_TRAITS

template <class... Ms>
struct MessageList {};
// Every message, in schema order.
#define SEA_DEVICE_MESSAGE_TYPE(M, ...) , M
namespace wire_detail {
template <class L>
struct DropFirst;
template <class F, class... Ms>
struct DropFirst<MessageList<F, Ms...>> {
  using type = MessageList<Ms...>;
};
}  // namespace wire_detail
// ", M" per message after a placeholder that DropFirst removes: a type list without a trailing comma.
using WireMessages = wire_detail::DropFirst<MessageList<void SEA_DEVICE_WIRE_MESSAGES(SEA_DEVICE_MESSAGE_TYPE)>>::type;
#undef SEA_DEVICE_MESSAGE_TYPE

// encode(): the payload bytes (0 if cap is too small); decode(): false if n is not a valid length for M.
// Defined once per message in messages.cpp from the field lists (encode_fields / decode_fields).
#define SEA_DEVICE_MESSAGE_CODEC(M, ...)               \
  size_t encode(const M& m, uint8_t* out, size_t cap); \
  bool decode(const uint8_t* in, size_t n, M* out);
SEA_DEVICE_WIRE_MESSAGES(SEA_DEVICE_MESSAGE_CODEC)
#undef SEA_DEVICE_MESSAGE_CODEC
// NOLINTEND(bugprone-macro-parentheses)

// The kind of the message with this id; false for an id that names no message.
bool kind_of(MsgId id, MsgKind* kind);
// The id of the reply the command `id` gets on success (kAck, or INFO / PARAM_DATA / STATS); MsgId{} (0, no
// message) for a device -> host id or an unknown one.
MsgId reply_of(MsgId id);

// A whole wire frame for message m with sequence number seq (COBS + delimiter); 0 if cap is too
// small.
template <class M>
size_t encode_message(const M& m, uint8_t seq, uint8_t* out, size_t cap) {
  std::array<uint8_t, kMaxPayload> payload;  // no zero fill: encode() writes what is sent
  // Cannot fail: every message fits kMaxPayload.
  const size_t n = encode(m, payload.data(), payload.size());
  return encode_frame(MessageTraits<M>::kId, seq, payload.data(), n, out, cap);
}

// Every message fits one frame, and so one 64-byte USB packet.
template <class... Ms>
constexpr bool all_fit_one_frame(MessageList<Ms...>) {
  return ((MessageTraits<Ms>::kMaxSize <= kMaxPayload) && ...);
}
static_assert(all_fit_one_frame(WireMessages{}));
static_assert(wire_frame_size(MessageTraits<TelemetryRunMsg>::kSize) <= 64 && wire_frame_size(kMaxPayload) <= 64);

}  // namespace sea::device
