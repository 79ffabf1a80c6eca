// The wire protocol's messages, shared by the device and the host (the full spec is README.md
// beside this file).
//
// Every message is a plain struct with its id (kId) and payload size (kSize, or kMinSize/kMaxSize
// when it carries a byte run), and a pair of free functions:
//   size_t encode(const M&, uint8_t* out, size_t cap)  // payload bytes; 0 if cap is too small
//   bool decode(const uint8_t* in, size_t n, M* out)    // false if n is not a valid length for M
// Fields are little-endian and written byte by byte (wire_bytes.hpp); enum fields are carried as
// their u8 value and decoded without checking their range (the receiver validates).
// encode_message() wraps a message into a complete wire frame (frame.hpp).
//
// kSchema lists every message's fields in order; kSchemaHash (FNV-1a of kSchema) is sent in INFO
// and must match the host's. The static_asserts below check that each struct's kSize equals the
// size kSchema gives, so the hash changes whenever a layout does. Change kProtocolVersion for any
// incompatible change.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "sea/device/chirp.hpp"
#include "sea/device/frame.hpp"
#include "sea/device/reference.hpp"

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

// ---- host -> device -----------------------------------------------------------------------------
struct HelloCmd {
  static constexpr MsgId kId = MsgId::kHello;
  static constexpr size_t kSize = 0;
};
struct PingCmd {
  static constexpr MsgId kId = MsgId::kPing;
  static constexpr size_t kSize = 0;
};
struct StopCmd {
  static constexpr MsgId kId = MsgId::kStop;
  static constexpr size_t kSize = 0;
};
struct ClearFaultCmd {
  static constexpr MsgId kId = MsgId::kClearFault;
  static constexpr size_t kSize = 0;
};
struct SetLimitsCmd {
  static constexpr MsgId kId = MsgId::kSetLimits;
  static constexpr size_t kSize = 10;
  float u_max = 0.0f;
  float y_max = 0.0f;
  uint16_t watchdog_ms = 100;
};
struct StatsReadCmd {
  static constexpr MsgId kId = MsgId::kStatsRead;
  static constexpr size_t kSize = 0;
};
struct ChirpStartCmd {
  static constexpr MsgId kId = MsgId::kChirpStart;
  static constexpr size_t kSize = 36;
  ChirpParams chirp{};
};
struct ParamWriteCmd {
  static constexpr MsgId kId = MsgId::kParamWrite;
  static constexpr size_t kMinSize = 3;
  static constexpr size_t kMaxSize = 3 + kMaxParamChunk;
  uint16_t offset = 0;
  uint8_t n = 0;  // <= kMaxParamChunk; the payload is exactly 3 + n bytes
  std::array<uint8_t, kMaxParamChunk> bytes{};
};
struct ParamCommitCmd {
  static constexpr MsgId kId = MsgId::kParamCommit;
  static constexpr size_t kSize = 6;
  uint16_t total_length = 0;
  uint32_t expected_hash = 0;  // CRC-32/IEEE of the blob
};
struct ParamReadCmd {
  static constexpr MsgId kId = MsgId::kParamRead;
  static constexpr size_t kSize = 3;
  uint16_t offset = 0;
  uint8_t n = 0;
};
struct RefPointCmd {
  static constexpr MsgId kId = MsgId::kRefPoint;
  static constexpr size_t kSize = 10;
  uint8_t index = 0;
  uint8_t count = 0;  // total points in the table
  float t_s = 0.0f;
  float r = 0.0f;
};
struct RunStartCmd {
  static constexpr MsgId kId = MsgId::kRunStart;
  static constexpr size_t kSize = 27;
  uint32_t param_hash = 0;
  // Wire order: kind u8, amplitude, frequency_hz, start_s, offset, duration_s.
  ReferenceParams reference{};
  uint16_t decimate = 1;
};

// ---- device -> host -----------------------------------------------------------------------------
struct InfoMsg {
  static constexpr MsgId kId = MsgId::kInfo;
  static constexpr size_t kSize = 45;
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
struct AckMsg {
  static constexpr MsgId kId = MsgId::kAck;
  static constexpr size_t kSize = 5;
  MsgId msg_id{};
  uint32_t value = 0;  // PARAM_COMMIT: the CRC-32 of the set; PING: state | fault << 8; else 0
};
struct NackMsg {
  static constexpr MsgId kId = MsgId::kNack;
  static constexpr size_t kSize = 3;
  MsgId msg_id{};
  Nack reason = Nack::kOk;
  uint8_t detail = 0;
};
struct FaultMsg {
  static constexpr MsgId kId = MsgId::kFault;
  static constexpr size_t kSize = 5;
  Fault code = Fault::kNone;
  uint32_t t_us = 0;  // since the start of the activity
};
// The device's counters (DeviceStats), all since power-up (never reset while the device runs).
struct StatsMsg {
  static constexpr MsgId kId = MsgId::kStats;
  static constexpr size_t kSize = 36;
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
struct ParamDataMsg {
  static constexpr MsgId kId = MsgId::kParamData;
  static constexpr size_t kMinSize = 3;
  static constexpr size_t kMaxSize = 3 + kMaxParamChunk;
  uint16_t offset = 0;
  uint8_t n = 0;
  std::array<uint8_t, kMaxParamChunk> bytes{};
};
struct TelemetryChirpMsg {
  static constexpr MsgId kId = MsgId::kTelemetryChirp;
  static constexpr size_t kSize = 17;
  uint32_t seq = 0;   // sample index since the start of the activity
  uint32_t t_us = 0;  // device clock since the start of the activity (wraps after ~71.6 min)
  float u = 0.0f;     // applied (after saturation)
  float y = 0.0f;
  uint8_t flags = 0;
};
struct TelemetryRunMsg {
  static constexpr MsgId kId = MsgId::kTelemetryRun;
  static constexpr size_t kSize = 41;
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

#define SEA_DEVICE_MESSAGE_CODEC(M)                    \
  size_t encode(const M& m, uint8_t* out, size_t cap); \
  bool decode(const uint8_t* in, size_t n, M* out);
SEA_DEVICE_MESSAGE_CODEC(HelloCmd)
SEA_DEVICE_MESSAGE_CODEC(PingCmd)
SEA_DEVICE_MESSAGE_CODEC(StopCmd)
SEA_DEVICE_MESSAGE_CODEC(ClearFaultCmd)
SEA_DEVICE_MESSAGE_CODEC(SetLimitsCmd)
SEA_DEVICE_MESSAGE_CODEC(StatsReadCmd)
SEA_DEVICE_MESSAGE_CODEC(ChirpStartCmd)
SEA_DEVICE_MESSAGE_CODEC(ParamWriteCmd)
SEA_DEVICE_MESSAGE_CODEC(ParamCommitCmd)
SEA_DEVICE_MESSAGE_CODEC(ParamReadCmd)
SEA_DEVICE_MESSAGE_CODEC(RefPointCmd)
SEA_DEVICE_MESSAGE_CODEC(RunStartCmd)
SEA_DEVICE_MESSAGE_CODEC(InfoMsg)
SEA_DEVICE_MESSAGE_CODEC(AckMsg)
SEA_DEVICE_MESSAGE_CODEC(NackMsg)
SEA_DEVICE_MESSAGE_CODEC(FaultMsg)
SEA_DEVICE_MESSAGE_CODEC(StatsMsg)
SEA_DEVICE_MESSAGE_CODEC(ParamDataMsg)
SEA_DEVICE_MESSAGE_CODEC(TelemetryChirpMsg)
SEA_DEVICE_MESSAGE_CODEC(TelemetryRunMsg)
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
// One entry per message, "NAME field:type ...;", in wire order. Types: u8 u16 u32 f32 char16, and
// u8[n] for a byte run of variable length (counted as 0 in the fixed size).
inline constexpr std::string_view kSchema =
    "HELLO;"
    "PING;"
    "STOP;"
    "CLEAR_FAULT;"
    "SET_LIMITS u_max:f32 y_max:f32 watchdog_ms:u16;"
    "STATS_READ;"
    "CHIRP_START f0_hz:f32 f1_hz:f32 duration_s:f32 amplitude:f32 offset:f32 fade_s:f32 "
    "settle_s:f32 "
    "sample_rate_hz:u32 decimate:u16 repeat:u16;"
    "PARAM_WRITE offset:u16 n:u8 bytes:u8[n];"
    "PARAM_COMMIT total_length:u16 expected_hash:u32;"
    "PARAM_READ offset:u16 n:u8;"
    "REF_POINT index:u8 count:u8 t_s:f32 r:f32;"
    "RUN_START param_hash:u32 kind:u8 amplitude:f32 frequency_hz:f32 start_s:f32 offset:f32 "
    "duration_s:f32 "
    "decimate:u16;"
    "INFO name:char16 fw_major:u8 fw_minor:u8 fw_patch:u8 protocol_version:u16 schema_hash:u32 "
    "max_sample_rate_hz:u32 u_max:f32 y_max:f32 watchdog_ms:u16 state:u8 fault:u8 "
    "sample_rate_hz:u32;"
    "ACK msg_id:u8 value:u32;"
    "NACK msg_id:u8 reason:u8 detail:u8;"
    "FAULT code:u8 t_us:u32;"
    "STATS frames_received:u32 frames_rejected:u32 replays:u32 frames_sent:u32 replies_dropped:u32 "
    "telemetry_dropped:u32 overruns:u32 worst_tick_us:u32 ticks:u32;"
    "PARAM_DATA offset:u16 n:u8 bytes:u8[n];"
    "TELEMETRY_CHIRP seq:u32 t_us:u32 u:f32 y:f32 flags:u8;"
    "TELEMETRY_RUN seq:u32 t_us:u32 r:f32 y:f32 u:f32 u0:f32 u_d:f32 d_e:f32 s2:f32 flags:u8 "
    "param_hash:u32;";

namespace schema_detail {
constexpr size_t type_size(std::string_view t) {
  if (t == "u8") return 1;
  if (t == "u16") return 2;
  if (t == "u32" || t == "f32") return 4;
  if (t == "char16") return 16;
  if (t == "u8[n]") return 0;
  return static_cast<size_t>(-1);  // unknown type: fails the static_asserts below
}
// Fixed payload size of the message `name` in kSchema (size_t(-1) if absent or malformed).
constexpr size_t fixed_size(std::string_view name) {
  std::string_view rest = kSchema;
  while (!rest.empty()) {
    const size_t end = rest.find(';');
    if (end == std::string_view::npos) return static_cast<size_t>(-1);
    std::string_view entry = rest.substr(0, end);
    rest.remove_prefix(end + 1);
    const size_t sp = entry.find(' ');
    if (entry.substr(0, sp) != name) continue;
    size_t total = 0;
    if (sp == std::string_view::npos) return total;
    entry.remove_prefix(sp + 1);
    while (!entry.empty()) {
      const size_t next = entry.find(' ');
      const std::string_view field = entry.substr(0, next);
      const size_t colon = field.find(':');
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
