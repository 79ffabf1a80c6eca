// The wire protocol's messages, shared by the device and the host (the full spec is README.md
// beside this file).
//
// Every message is a plain struct with its id (kId), its schema name (kName) and a field list in wire
// order (visit_fields, wire_fields.hpp) from which everything else follows: the payload size (kSize, or
// kMinSize/kMaxSize when it carries a byte run), the pair of free functions
//   size_t encode(const M&, uint8_t* out, size_t cap)  // payload bytes; 0 if cap is too small
//   bool decode(const uint8_t* in, size_t n, M* out)    // false if n is not a valid length for M
// and the schema text. Fields are little-endian and written byte by byte (wire_bytes.hpp); enum fields
// are carried as their u8 value and decoded without checking their range (the receiver validates).
// encode_message() wraps a message into a complete wire frame (frame.hpp).
//
// kSchema lists every message's fields in order, generated from the same field lists; kSchemaHash
// (FNV-1a of kSchema) is sent in INFO and must match the host's, so the hash changes whenever a layout
// does. The static_asserts below parse the generated text back and check each size against it. Change
// kProtocolVersion for any incompatible change.
#pragma once

#include <array>
#include <concepts>
#include <cstddef>
#include <cstdint>
#include <string_view>
#include <type_traits>

#include "sea/device/chirp.hpp"
#include "sea/device/frame.hpp"
#include "sea/device/reference.hpp"
#include "sea/device/wire_fields.hpp"

namespace sea::device {

// 2: STATS_READ / STATS (link and timing counters).
inline constexpr uint16_t kProtocolVersion = 2;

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

// Telemetry flag bits.
inline constexpr uint8_t kFlagSaturated = 0x01;
inline constexpr uint8_t kFlagLast = 0x02;  // last sample of the activity (chirp done / run ended)
inline constexpr uint8_t kFlagFault = 0x04;

inline constexpr size_t kMaxParamChunk = 48;
inline constexpr size_t kDeviceNameSize = 16;

// ---- records nested in messages ------------------------------------------------------------------
// Their fields appear in the message in this order (the schema lists them without a prefix).
template <class V, RecordOf<ChirpParams> C>
constexpr void visit_fields(V& v, C& c) {
  v("f0_hz", c.f0_hz);
  v("f1_hz", c.f1_hz);
  v("duration_s", c.duration_s);
  v("amplitude", c.amplitude);
  v("offset", c.offset);
  v("fade_s", c.fade_s);
  v("settle_s", c.settle_s);
  v("sample_rate_hz", c.sample_rate_hz);
  v("decimate", c.decimate);
  v("repeat", c.repeat);
}
template <class V, RecordOf<ReferenceParams> R>
constexpr void visit_fields(V& v, R& r) {
  v("kind", r.kind);
  v("amplitude", r.amplitude);
  v("frequency_hz", r.frequency_hz);
  v("start_s", r.start_s);
  v("offset", r.offset);
  v("duration_s", r.duration_s);
}

// ---- host -> device -----------------------------------------------------------------------------
// Each message: its id, its schema name, its fields, and (below the struct) its field list in wire order
// and its payload size computed from that list.
struct HelloCmd {
  static constexpr MsgId kId = MsgId::kHello;
  static constexpr const char* kName = "HELLO";
  static const size_t kSize;
};
struct PingCmd {
  static constexpr MsgId kId = MsgId::kPing;
  static constexpr const char* kName = "PING";
  static const size_t kSize;
};
struct StopCmd {
  static constexpr MsgId kId = MsgId::kStop;
  static constexpr const char* kName = "STOP";
  static const size_t kSize;
};
struct ClearFaultCmd {
  static constexpr MsgId kId = MsgId::kClearFault;
  static constexpr const char* kName = "CLEAR_FAULT";
  static const size_t kSize;
};
struct StatsReadCmd {
  static constexpr MsgId kId = MsgId::kStatsRead;
  static constexpr const char* kName = "STATS_READ";
  static const size_t kSize;
};
template <class V, class M>
  requires RecordOf<M, HelloCmd> || RecordOf<M, PingCmd> || RecordOf<M, StopCmd> || RecordOf<M, ClearFaultCmd> ||
           RecordOf<M, StatsReadCmd>
constexpr void visit_fields(V&, M&) {}
inline constexpr size_t HelloCmd::kSize = wire_fixed_size<HelloCmd>();
inline constexpr size_t PingCmd::kSize = wire_fixed_size<PingCmd>();
inline constexpr size_t StopCmd::kSize = wire_fixed_size<StopCmd>();
inline constexpr size_t ClearFaultCmd::kSize = wire_fixed_size<ClearFaultCmd>();
inline constexpr size_t StatsReadCmd::kSize = wire_fixed_size<StatsReadCmd>();

struct SetLimitsCmd {
  static constexpr MsgId kId = MsgId::kSetLimits;
  static constexpr const char* kName = "SET_LIMITS";
  static const size_t kSize;
  float u_max = 0.0f;
  float y_max = 0.0f;
  uint16_t watchdog_ms = 100;
};
template <class V, RecordOf<SetLimitsCmd> M>
constexpr void visit_fields(V& v, M& m) {
  v("u_max", m.u_max);
  v("y_max", m.y_max);
  v("watchdog_ms", m.watchdog_ms);
}
inline constexpr size_t SetLimitsCmd::kSize = wire_fixed_size<SetLimitsCmd>();

struct ChirpStartCmd {
  static constexpr MsgId kId = MsgId::kChirpStart;
  static constexpr const char* kName = "CHIRP_START";
  static const size_t kSize;
  ChirpParams chirp{};
};
template <class V, RecordOf<ChirpStartCmd> M>
constexpr void visit_fields(V& v, M& m) {
  v("chirp", m.chirp);
}
inline constexpr size_t ChirpStartCmd::kSize = wire_fixed_size<ChirpStartCmd>();

struct ParamWriteCmd {
  static constexpr MsgId kId = MsgId::kParamWrite;
  static constexpr const char* kName = "PARAM_WRITE";
  static const size_t kMinSize;
  static const size_t kMaxSize;
  uint16_t offset = 0;
  uint8_t n = 0;  // <= kMaxParamChunk; the payload is exactly 3 + n bytes
  std::array<uint8_t, kMaxParamChunk> bytes{};
};
template <class V, RecordOf<ParamWriteCmd> M>
constexpr void visit_fields(V& v, M& m) {
  v("offset", m.offset);
  v("n", m.n);
  v("bytes", byte_run(m.bytes, m.n));
}
inline constexpr size_t ParamWriteCmd::kMinSize = wire_min_size<ParamWriteCmd>();
inline constexpr size_t ParamWriteCmd::kMaxSize = wire_max_size<ParamWriteCmd>();

struct ParamCommitCmd {
  static constexpr MsgId kId = MsgId::kParamCommit;
  static constexpr const char* kName = "PARAM_COMMIT";
  static const size_t kSize;
  uint16_t total_length = 0;
  uint32_t expected_hash = 0;  // CRC-32/IEEE of the blob
};
template <class V, RecordOf<ParamCommitCmd> M>
constexpr void visit_fields(V& v, M& m) {
  v("total_length", m.total_length);
  v("expected_hash", m.expected_hash);
}
inline constexpr size_t ParamCommitCmd::kSize = wire_fixed_size<ParamCommitCmd>();

struct ParamReadCmd {
  static constexpr MsgId kId = MsgId::kParamRead;
  static constexpr const char* kName = "PARAM_READ";
  static const size_t kSize;
  uint16_t offset = 0;
  uint8_t n = 0;
};
template <class V, RecordOf<ParamReadCmd> M>
constexpr void visit_fields(V& v, M& m) {
  v("offset", m.offset);
  v("n", m.n);
}
inline constexpr size_t ParamReadCmd::kSize = wire_fixed_size<ParamReadCmd>();

struct RefPointCmd {
  static constexpr MsgId kId = MsgId::kRefPoint;
  static constexpr const char* kName = "REF_POINT";
  static const size_t kSize;
  uint8_t index = 0;
  uint8_t count = 0;  // total points in the table
  float t_s = 0.0f;
  float r = 0.0f;
};
template <class V, RecordOf<RefPointCmd> M>
constexpr void visit_fields(V& v, M& m) {
  v("index", m.index);
  v("count", m.count);
  v("t_s", m.t_s);
  v("r", m.r);
}
inline constexpr size_t RefPointCmd::kSize = wire_fixed_size<RefPointCmd>();

struct RunStartCmd {
  static constexpr MsgId kId = MsgId::kRunStart;
  static constexpr const char* kName = "RUN_START";
  static const size_t kSize;
  uint32_t param_hash = 0;
  ReferenceParams reference{};
  uint16_t decimate = 1;
};
template <class V, RecordOf<RunStartCmd> M>
constexpr void visit_fields(V& v, M& m) {
  v("param_hash", m.param_hash);
  v("reference", m.reference);
  v("decimate", m.decimate);
}
inline constexpr size_t RunStartCmd::kSize = wire_fixed_size<RunStartCmd>();

// ---- device -> host -----------------------------------------------------------------------------
struct InfoMsg {
  static constexpr MsgId kId = MsgId::kInfo;
  static constexpr const char* kName = "INFO";
  static const size_t kSize;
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
};
template <class V, RecordOf<InfoMsg> M>
constexpr void visit_fields(V& v, M& m) {
  v("name", m.name);
  v("fw_major", m.fw_major);
  v("fw_minor", m.fw_minor);
  v("fw_patch", m.fw_patch);
  v("protocol_version", m.protocol_version);
  v("schema_hash", m.schema_hash);
  v("max_sample_rate_hz", m.max_sample_rate_hz);
  v("u_max", m.u_max);
  v("y_max", m.y_max);
  v("watchdog_ms", m.watchdog_ms);
  v("state", m.state);
  v("fault", m.fault);
  v("sample_rate_hz", m.sample_rate_hz);
}
inline constexpr size_t InfoMsg::kSize = wire_fixed_size<InfoMsg>();

struct AckMsg {
  static constexpr MsgId kId = MsgId::kAck;
  static constexpr const char* kName = "ACK";
  static const size_t kSize;
  MsgId msg_id{};
  uint32_t value = 0;  // PARAM_COMMIT: the CRC-32 of the set; PING: state | fault << 8; else 0
};
template <class V, RecordOf<AckMsg> M>
constexpr void visit_fields(V& v, M& m) {
  v("msg_id", m.msg_id);
  v("value", m.value);
}
inline constexpr size_t AckMsg::kSize = wire_fixed_size<AckMsg>();

struct NackMsg {
  static constexpr MsgId kId = MsgId::kNack;
  static constexpr const char* kName = "NACK";
  static const size_t kSize;
  MsgId msg_id{};
  Nack reason = Nack::kOk;
  uint8_t detail = 0;
};
template <class V, RecordOf<NackMsg> M>
constexpr void visit_fields(V& v, M& m) {
  v("msg_id", m.msg_id);
  v("reason", m.reason);
  v("detail", m.detail);
}
inline constexpr size_t NackMsg::kSize = wire_fixed_size<NackMsg>();

struct FaultMsg {
  static constexpr MsgId kId = MsgId::kFault;
  static constexpr const char* kName = "FAULT";
  static const size_t kSize;
  Fault code = Fault::kNone;
  uint32_t t_us = 0;  // since the start of the activity
};
template <class V, RecordOf<FaultMsg> M>
constexpr void visit_fields(V& v, M& m) {
  v("code", m.code);
  v("t_us", m.t_us);
}
inline constexpr size_t FaultMsg::kSize = wire_fixed_size<FaultMsg>();

// The device's link and timing counters, all since power-up (never reset while the device runs). The
// device keeps them as the StatsMsg part of its DeviceStats (device.hpp), so STATS sends that part as is.
struct StatsMsg {
  static constexpr MsgId kId = MsgId::kStats;
  static constexpr const char* kName = "STATS";
  static const size_t kSize;
  uint32_t frames_received = 0;    // good frames (CRC ok)
  uint32_t frames_rejected = 0;    // bad COBS, bad CRC, too short or oversize: dropped unanswered
  uint32_t replays = 0;            // retries answered from the reply cache
  uint32_t frames_sent = 0;        // frames the transmit driver accepted
  uint32_t replies_dropped = 0;    // answers to commands the transmit driver refused
  uint32_t telemetry_dropped = 0;  // device-originated frames (telemetry, FAULT) refused
  uint32_t overruns = 0;           // sample ticks that came late (reported by the sample timer)
  uint32_t worst_tick_us = 0;      // longest Device::tick() measured by the board (0: not measured)
  uint32_t ticks = 0;              // sample ticks
};
template <class V, RecordOf<StatsMsg> M>
constexpr void visit_fields(V& v, M& m) {
  v("frames_received", m.frames_received);
  v("frames_rejected", m.frames_rejected);
  v("replays", m.replays);
  v("frames_sent", m.frames_sent);
  v("replies_dropped", m.replies_dropped);
  v("telemetry_dropped", m.telemetry_dropped);
  v("overruns", m.overruns);
  v("worst_tick_us", m.worst_tick_us);
  v("ticks", m.ticks);
}
inline constexpr size_t StatsMsg::kSize = wire_fixed_size<StatsMsg>();

struct ParamDataMsg {
  static constexpr MsgId kId = MsgId::kParamData;
  static constexpr const char* kName = "PARAM_DATA";
  static const size_t kMinSize;
  static const size_t kMaxSize;
  uint16_t offset = 0;
  uint8_t n = 0;
  std::array<uint8_t, kMaxParamChunk> bytes{};
};
template <class V, RecordOf<ParamDataMsg> M>
constexpr void visit_fields(V& v, M& m) {
  v("offset", m.offset);
  v("n", m.n);
  v("bytes", byte_run(m.bytes, m.n));
}
inline constexpr size_t ParamDataMsg::kMinSize = wire_min_size<ParamDataMsg>();
inline constexpr size_t ParamDataMsg::kMaxSize = wire_max_size<ParamDataMsg>();

struct TelemetryChirpMsg {
  static constexpr MsgId kId = MsgId::kTelemetryChirp;
  static constexpr const char* kName = "TELEMETRY_CHIRP";
  static const size_t kSize;
  uint32_t seq = 0;   // sample index since the start of the activity
  uint32_t t_us = 0;  // device clock since the start of the activity (wraps after ~71.6 min)
  float u = 0.0f;     // applied (after saturation)
  float y = 0.0f;
  uint8_t flags = 0;
};
template <class V, RecordOf<TelemetryChirpMsg> M>
constexpr void visit_fields(V& v, M& m) {
  v("seq", m.seq);
  v("t_us", m.t_us);
  v("u", m.u);
  v("y", m.y);
  v("flags", m.flags);
}
inline constexpr size_t TelemetryChirpMsg::kSize = wire_fixed_size<TelemetryChirpMsg>();

struct TelemetryRunMsg {
  static constexpr MsgId kId = MsgId::kTelemetryRun;
  static constexpr const char* kName = "TELEMETRY_RUN";
  static const size_t kSize;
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
};
template <class V, RecordOf<TelemetryRunMsg> M>
constexpr void visit_fields(V& v, M& m) {
  v("seq", m.seq);
  v("t_us", m.t_us);
  v("r", m.r);
  v("y", m.y);
  v("u", m.u);
  v("u0", m.u0);
  v("u_d", m.u_d);
  v("d_e", m.d_e);
  v("s2", m.s2);
  v("flags", m.flags);
  v("param_hash", m.param_hash);
}
inline constexpr size_t TelemetryRunMsg::kSize = wire_fixed_size<TelemetryRunMsg>();

// Every message, in schema order, written once: X(M) per message. WireMessages (the schema below, and
// to_string(MsgId)), the codec declarations here and their definitions in protocol.cpp expand it.
#define SEA_DEVICE_WIRE_MESSAGES(X) \
  X(HelloCmd)                       \
  X(PingCmd)                        \
  X(StopCmd)                        \
  X(ClearFaultCmd)                  \
  X(SetLimitsCmd)                   \
  X(StatsReadCmd)                   \
  X(ChirpStartCmd)                  \
  X(ParamWriteCmd)                  \
  X(ParamCommitCmd)                 \
  X(ParamReadCmd)                   \
  X(RefPointCmd)                    \
  X(RunStartCmd)                    \
  X(InfoMsg)                        \
  X(AckMsg)                         \
  X(NackMsg)                        \
  X(FaultMsg)                       \
  X(StatsMsg)                       \
  X(ParamDataMsg)                   \
  X(TelemetryChirpMsg)              \
  X(TelemetryRunMsg)

template <class... Ms>
struct MessageList {};
namespace wire_detail {
template <class L>
struct DropFirst;
template <class F, class... Ms>
struct DropFirst<MessageList<F, Ms...>> {
  using type = MessageList<Ms...>;
};
}  // namespace wire_detail
// ", M" per message after a placeholder that DropFirst removes: a type list without a trailing comma.
#define SEA_DEVICE_MESSAGE_TYPE(M) , M  // NOLINT(bugprone-macro-parentheses): M is a type name
using WireMessages = wire_detail::DropFirst<MessageList<void SEA_DEVICE_WIRE_MESSAGES(SEA_DEVICE_MESSAGE_TYPE)>>::type;
#undef SEA_DEVICE_MESSAGE_TYPE

// encode(): the payload bytes (0 if cap is too small); decode(): false if n is not a valid length for M.
// Defined in protocol.cpp from the field lists (encode_fields / decode_fields of wire_fields.hpp).
// NOLINTBEGIN(bugprone-macro-parentheses): M is a type name, which cannot be parenthesized.
#define SEA_DEVICE_MESSAGE_CODEC(M)                    \
  size_t encode(const M& m, uint8_t* out, size_t cap); \
  bool decode(const uint8_t* in, size_t n, M* out);
// NOLINTEND(bugprone-macro-parentheses)
SEA_DEVICE_WIRE_MESSAGES(SEA_DEVICE_MESSAGE_CODEC)
#undef SEA_DEVICE_MESSAGE_CODEC

// A whole wire frame for message m with sequence number seq (COBS + delimiter); 0 if cap is too
// small.
template <class M>
size_t encode_message(const M& m, uint8_t seq, uint8_t* out, size_t cap) {
  std::array<uint8_t, kMaxPayload> payload;  // no zero fill: encode() writes what is sent
  // Cannot fail: every message fits kMaxPayload.
  const size_t n = encode(m, payload.data(), payload.size());
  return encode_frame(M::kId, seq, payload.data(), n, out, cap);
}

// ---- schema -------------------------------------------------------------------------------------
// One entry per message, "NAME field:type ...;", in wire order, generated at compile time from the field
// lists above (the fields of a nested record are listed in place, without a prefix). Types: u8 (also bools
// and enums) u16 u32 f32 char16, and u8[n] for a byte run of variable length (counted as 0 in the fixed size).
namespace schema_detail {
// Appends the schema text to out, or only counts its characters when out is null.
class SchemaText {
 public:
  constexpr explicit SchemaText(char* out) : out_(out) {}
  constexpr size_t size() const { return n_; }
  constexpr void put(std::string_view s) {
    for (const char c : s) {
      if (out_ != nullptr) out_[n_] = c;
      ++n_;
    }
  }
  template <class T>
  constexpr void operator()(std::string_view name, const T& f, Range = {}) {
    if constexpr (WireScalar<T> || WireArray<T>) {
      put(" ");
      put(name);
      put(":");
      put(type_name<T>());
    } else {
      visit_fields(*this, f);
    }
  }
  template <class A, class N>
  constexpr void operator()(std::string_view name, ByteRun<A, N>, Range = {}) {
    put(" ");
    put(name);
    put(":u8[n]");
  }

 private:
  template <class T>
  static constexpr std::string_view type_name() {
    if constexpr (std::same_as<T, std::array<char, kDeviceNameSize>>) {
      return "char16";
    } else {
      static_assert(WireScalar<T>, "no schema type for this array");
      if constexpr (std::same_as<T, uint16_t>) return "u16";
      if constexpr (std::same_as<T, uint32_t>) return "u32";
      if constexpr (std::same_as<T, float>) return "f32";
      return "u8";
    }
  }

  char* out_;
  size_t n_ = 0;
};

template <class... Ms>
constexpr size_t schema_text(char* out, MessageList<Ms...>) {
  SchemaText t(out);
  auto entry = [&t](const auto& m) {
    t.put(std::remove_cvref_t<decltype(m)>::kName);
    visit_fields(t, m);
    t.put(";");
  };
  (entry(Ms{}), ...);
  return t.size();
}

inline constexpr size_t kSchemaLength = schema_text(nullptr, WireMessages{});
inline constexpr std::array<char, kSchemaLength> kSchemaChars = [] {
  std::array<char, kSchemaLength> a{};
  schema_text(a.data(), WireMessages{});
  return a;
}();
}  // namespace schema_detail

inline constexpr std::string_view kSchema{schema_detail::kSchemaChars.data(), schema_detail::kSchemaChars.size()};

namespace schema_detail {
// Own loops instead of std::string_view::find and ==: under -fsanitize=undefined, g++ 12 refuses libstdc++'s
// pointer null checks inside them in a constant expression (the sanitizer stage builds with it).
constexpr size_t find_char(std::string_view s, char c) {
  for (size_t i = 0; i < s.size(); ++i) {
    if (s[i] == c) return i;
  }
  return std::string_view::npos;
}
constexpr bool same(std::string_view a, std::string_view b) {
  if (a.size() != b.size()) return false;
  for (size_t i = 0; i < a.size(); ++i) {
    if (a[i] != b[i]) return false;
  }
  return true;
}
constexpr size_t type_size(std::string_view t) {
  if (same(t, "u8")) return 1;
  if (same(t, "u16")) return 2;
  if (same(t, "u32") || same(t, "f32")) return 4;
  if (same(t, "char16")) return 16;
  if (same(t, "u8[n]")) return 0;
  return static_cast<size_t>(-1);  // unknown type: fails the static_asserts below
}
// Fixed payload size of the message `name` in kSchema (size_t(-1) if absent or malformed).
constexpr size_t fixed_size(std::string_view name) {
  std::string_view rest = kSchema;
  while (!rest.empty()) {
    const size_t end = find_char(rest, ';');
    if (end == std::string_view::npos) return static_cast<size_t>(-1);
    std::string_view entry = rest.substr(0, end);
    rest.remove_prefix(end + 1);
    const size_t sp = find_char(entry, ' ');
    if (!same(entry.substr(0, sp), name)) continue;
    size_t total = 0;
    if (sp == std::string_view::npos) return total;
    entry.remove_prefix(sp + 1);
    while (!entry.empty()) {
      const size_t next = find_char(entry, ' ');
      const std::string_view field = entry.substr(0, next);
      const size_t colon = find_char(field, ':');
      if (colon == std::string_view::npos) return static_cast<size_t>(-1);
      const size_t s = type_size(field.substr(colon + 1));
      if (s == static_cast<size_t>(-1)) return s;
      total += s;
      if (next == std::string_view::npos) break;
      entry.remove_prefix(next + 1);
    }
    return total;
  }
  return static_cast<size_t>(-1);
}
constexpr uint32_t fnv1a32(std::string_view s) {
  uint32_t h = 2166136261u;
  for (const char c : s) {
    h ^= static_cast<uint8_t>(c);
    h *= 16777619u;
  }
  return h;
}
}  // namespace schema_detail

inline constexpr uint32_t kSchemaHash = schema_detail::fnv1a32(kSchema);

static_assert(schema_detail::fixed_size("HELLO") == HelloCmd::kSize);
static_assert(schema_detail::fixed_size("PING") == PingCmd::kSize);
static_assert(schema_detail::fixed_size("STOP") == StopCmd::kSize);
static_assert(schema_detail::fixed_size("CLEAR_FAULT") == ClearFaultCmd::kSize);
static_assert(schema_detail::fixed_size("SET_LIMITS") == SetLimitsCmd::kSize);
static_assert(schema_detail::fixed_size("STATS_READ") == StatsReadCmd::kSize);
static_assert(schema_detail::fixed_size("CHIRP_START") == ChirpStartCmd::kSize);
static_assert(schema_detail::fixed_size("PARAM_WRITE") == ParamWriteCmd::kMinSize);
static_assert(schema_detail::fixed_size("PARAM_COMMIT") == ParamCommitCmd::kSize);
static_assert(schema_detail::fixed_size("PARAM_READ") == ParamReadCmd::kSize);
static_assert(schema_detail::fixed_size("REF_POINT") == RefPointCmd::kSize);
static_assert(schema_detail::fixed_size("RUN_START") == RunStartCmd::kSize);
static_assert(schema_detail::fixed_size("INFO") == InfoMsg::kSize);
static_assert(schema_detail::fixed_size("ACK") == AckMsg::kSize);
static_assert(schema_detail::fixed_size("NACK") == NackMsg::kSize);
static_assert(schema_detail::fixed_size("FAULT") == FaultMsg::kSize);
static_assert(schema_detail::fixed_size("STATS") == StatsMsg::kSize);
static_assert(schema_detail::fixed_size("PARAM_DATA") == ParamDataMsg::kMinSize);
static_assert(schema_detail::fixed_size("TELEMETRY_CHIRP") == TelemetryChirpMsg::kSize);
static_assert(schema_detail::fixed_size("TELEMETRY_RUN") == TelemetryRunMsg::kSize);

// Every message fits one frame, and so one 64-byte USB packet.
static_assert(ChirpStartCmd::kSize <= kMaxPayload && ParamWriteCmd::kMaxSize <= kMaxPayload);
static_assert(RunStartCmd::kSize <= kMaxPayload && InfoMsg::kSize <= kMaxPayload);
static_assert(ParamDataMsg::kMaxSize <= kMaxPayload && TelemetryRunMsg::kSize <= kMaxPayload);
static_assert(StatsMsg::kSize <= kMaxPayload);
static_assert(wire_frame_size(TelemetryRunMsg::kSize) <= 64 && wire_frame_size(kMaxPayload) <= 64);

}  // namespace sea::device
