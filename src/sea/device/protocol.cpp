#include "sea/device/protocol.hpp"

#include "sea/device/wire_bytes.hpp"

namespace sea::device {
namespace {

template <class M>
bool fits(size_t cap) {
  return cap >= M::kSize;
}

}  // namespace

// ---- empty commands -----------------------------------------------------------------------------
size_t encode(const HelloCmd&, uint8_t*, size_t) { return 0; }
bool decode(const uint8_t*, size_t n, HelloCmd*) { return n == HelloCmd::kSize; }
size_t encode(const PingCmd&, uint8_t*, size_t) { return 0; }
bool decode(const uint8_t*, size_t n, PingCmd*) { return n == PingCmd::kSize; }
size_t encode(const StopCmd&, uint8_t*, size_t) { return 0; }
bool decode(const uint8_t*, size_t n, StopCmd*) { return n == StopCmd::kSize; }
size_t encode(const ClearFaultCmd&, uint8_t*, size_t) { return 0; }
bool decode(const uint8_t*, size_t n, ClearFaultCmd*) { return n == ClearFaultCmd::kSize; }
size_t encode(const StatsReadCmd&, uint8_t*, size_t) { return 0; }
bool decode(const uint8_t*, size_t n, StatsReadCmd*) { return n == StatsReadCmd::kSize; }

// ---- commands with fields -----------------------------------------------------------------------
size_t encode(const SetLimitsCmd& m, uint8_t* out, size_t cap) {
  if (!fits<SetLimitsCmd>(cap)) return 0;
  WireWriter w(out, cap);
  w.f32(m.u_max);
  w.f32(m.y_max);
  w.u16(m.watchdog_ms);
  return w.size();
}
bool decode(const uint8_t* in, size_t n, SetLimitsCmd* m) {
  if (n != SetLimitsCmd::kSize) return false;
  WireReader r(in, n);
  m->u_max = r.f32();
  m->y_max = r.f32();
  m->watchdog_ms = r.u16();
  return true;
}

size_t encode(const ChirpStartCmd& m, uint8_t* out, size_t cap) {
  if (!fits<ChirpStartCmd>(cap)) return 0;
  WireWriter w(out, cap);
  const ChirpParams& c = m.chirp;
  w.f32(c.f0_hz);
  w.f32(c.f1_hz);
  w.f32(c.duration_s);
  w.f32(c.amplitude);
  w.f32(c.offset);
  w.f32(c.fade_s);
  w.f32(c.settle_s);
  w.u32(c.sample_rate_hz);
  w.u16(c.decimate);
  w.u16(c.repeat);
  return w.size();
}
bool decode(const uint8_t* in, size_t n, ChirpStartCmd* m) {
  if (n != ChirpStartCmd::kSize) return false;
  WireReader r(in, n);
  ChirpParams& c = m->chirp;
  c.f0_hz = r.f32();
  c.f1_hz = r.f32();
  c.duration_s = r.f32();
  c.amplitude = r.f32();
  c.offset = r.f32();
  c.fade_s = r.f32();
  c.settle_s = r.f32();
  c.sample_rate_hz = r.u32();
  c.decimate = r.u16();
  c.repeat = r.u16();
  return true;
}

size_t encode(const ParamWriteCmd& m, uint8_t* out, size_t cap) {
  if (m.n > kMaxParamChunk || cap < ParamWriteCmd::kMinSize + m.n) return 0;
  WireWriter w(out, cap);
  w.u16(m.offset);
  w.u8(m.n);
  w.bytes(m.bytes.data(), m.n);
  return w.size();
}
bool decode(const uint8_t* in, size_t n, ParamWriteCmd* m) {
  if (n < ParamWriteCmd::kMinSize || n > ParamWriteCmd::kMaxSize) return false;
  WireReader r(in, n);
  m->offset = r.u16();
  m->n = r.u8();
  if (n != ParamWriteCmd::kMinSize + m->n) return false;
  r.bytes(m->bytes.data(), m->n);
  return true;
}

size_t encode(const ParamCommitCmd& m, uint8_t* out, size_t cap) {
  if (!fits<ParamCommitCmd>(cap)) return 0;
  WireWriter w(out, cap);
  w.u16(m.total_length);
  w.u32(m.expected_hash);
  return w.size();
}
bool decode(const uint8_t* in, size_t n, ParamCommitCmd* m) {
  if (n != ParamCommitCmd::kSize) return false;
  WireReader r(in, n);
  m->total_length = r.u16();
  m->expected_hash = r.u32();
  return true;
}

size_t encode(const ParamReadCmd& m, uint8_t* out, size_t cap) {
  if (!fits<ParamReadCmd>(cap)) return 0;
  WireWriter w(out, cap);
  w.u16(m.offset);
  w.u8(m.n);
  return w.size();
}
bool decode(const uint8_t* in, size_t n, ParamReadCmd* m) {
  if (n != ParamReadCmd::kSize) return false;
  WireReader r(in, n);
  m->offset = r.u16();
  m->n = r.u8();
  return true;
}

size_t encode(const RefPointCmd& m, uint8_t* out, size_t cap) {
  if (!fits<RefPointCmd>(cap)) return 0;
  WireWriter w(out, cap);
  w.u8(m.index);
  w.u8(m.count);
  w.f32(m.t_s);
  w.f32(m.r);
  return w.size();
}
bool decode(const uint8_t* in, size_t n, RefPointCmd* m) {
  if (n != RefPointCmd::kSize) return false;
  WireReader r(in, n);
  m->index = r.u8();
  m->count = r.u8();
  m->t_s = r.f32();
  m->r = r.f32();
  return true;
}

size_t encode(const RunStartCmd& m, uint8_t* out, size_t cap) {
  if (!fits<RunStartCmd>(cap)) return 0;
  WireWriter w(out, cap);
  w.u32(m.param_hash);
  w.u8(static_cast<uint8_t>(m.reference.kind));
  w.f32(m.reference.amplitude);
  w.f32(m.reference.frequency_hz);
  w.f32(m.reference.start_s);
  w.f32(m.reference.offset);
  w.f32(m.reference.duration_s);
  w.u16(m.decimate);
  return w.size();
}
bool decode(const uint8_t* in, size_t n, RunStartCmd* m) {
  if (n != RunStartCmd::kSize) return false;
  WireReader r(in, n);
  m->param_hash = r.u32();
  m->reference.kind = static_cast<ReferenceKind>(r.u8());
  m->reference.amplitude = r.f32();
  m->reference.frequency_hz = r.f32();
  m->reference.start_s = r.f32();
  m->reference.offset = r.f32();
  m->reference.duration_s = r.f32();
  m->decimate = r.u16();
  return true;
}

// ---- device -> host -----------------------------------------------------------------------------
size_t encode(const InfoMsg& m, uint8_t* out, size_t cap) {
  if (!fits<InfoMsg>(cap)) return 0;
  WireWriter w(out, cap);
  for (const char c : m.name) w.u8(static_cast<uint8_t>(c));
  w.u8(m.fw_major);
  w.u8(m.fw_minor);
  w.u8(m.fw_patch);
  w.u16(m.protocol_version);
  w.u32(m.schema_hash);
  w.u32(m.max_sample_rate_hz);
  w.f32(m.u_max);
  w.f32(m.y_max);
  w.u16(m.watchdog_ms);
  w.u8(static_cast<uint8_t>(m.state));
  w.u8(static_cast<uint8_t>(m.fault));
  w.u32(m.sample_rate_hz);
  return w.size();
}
bool decode(const uint8_t* in, size_t n, InfoMsg* m) {
  if (n != InfoMsg::kSize) return false;
  WireReader r(in, n);
  for (char& c : m->name) c = static_cast<char>(r.u8());
  m->fw_major = r.u8();
  m->fw_minor = r.u8();
  m->fw_patch = r.u8();
  m->protocol_version = r.u16();
  m->schema_hash = r.u32();
  m->max_sample_rate_hz = r.u32();
  m->u_max = r.f32();
  m->y_max = r.f32();
  m->watchdog_ms = r.u16();
  m->state = static_cast<State>(r.u8());
  m->fault = static_cast<Fault>(r.u8());
  m->sample_rate_hz = r.u32();
  return true;
}

size_t encode(const AckMsg& m, uint8_t* out, size_t cap) {
  if (!fits<AckMsg>(cap)) return 0;
  WireWriter w(out, cap);
  w.u8(static_cast<uint8_t>(m.msg_id));
  w.u32(m.value);
  return w.size();
}
bool decode(const uint8_t* in, size_t n, AckMsg* m) {
  if (n != AckMsg::kSize) return false;
  WireReader r(in, n);
  m->msg_id = static_cast<MsgId>(r.u8());
  m->value = r.u32();
  return true;
}

size_t encode(const NackMsg& m, uint8_t* out, size_t cap) {
  if (!fits<NackMsg>(cap)) return 0;
  WireWriter w(out, cap);
  w.u8(static_cast<uint8_t>(m.msg_id));
  w.u8(static_cast<uint8_t>(m.reason));
  w.u8(m.detail);
  return w.size();
}
bool decode(const uint8_t* in, size_t n, NackMsg* m) {
  if (n != NackMsg::kSize) return false;
  WireReader r(in, n);
  m->msg_id = static_cast<MsgId>(r.u8());
  m->reason = static_cast<Nack>(r.u8());
  m->detail = r.u8();
  return true;
}

size_t encode(const FaultMsg& m, uint8_t* out, size_t cap) {
  if (!fits<FaultMsg>(cap)) return 0;
  WireWriter w(out, cap);
  w.u8(static_cast<uint8_t>(m.code));
  w.u32(m.t_us);
  return w.size();
}
bool decode(const uint8_t* in, size_t n, FaultMsg* m) {
  if (n != FaultMsg::kSize) return false;
  WireReader r(in, n);
  m->code = static_cast<Fault>(r.u8());
  m->t_us = r.u32();
  return true;
}

size_t encode(const ParamDataMsg& m, uint8_t* out, size_t cap) {
  if (m.n > kMaxParamChunk || cap < ParamDataMsg::kMinSize + m.n) return 0;
  WireWriter w(out, cap);
  w.u16(m.offset);
  w.u8(m.n);
  w.bytes(m.bytes.data(), m.n);
  return w.size();
}
bool decode(const uint8_t* in, size_t n, ParamDataMsg* m) {
  if (n < ParamDataMsg::kMinSize || n > ParamDataMsg::kMaxSize) return false;
  WireReader r(in, n);
  m->offset = r.u16();
  m->n = r.u8();
  if (n != ParamDataMsg::kMinSize + m->n) return false;
  r.bytes(m->bytes.data(), m->n);
  return true;
}

size_t encode(const StatsMsg& m, uint8_t* out, size_t cap) {
  if (!fits<StatsMsg>(cap)) return 0;
  WireWriter w(out, cap);
  w.u32(m.frames_received);
  w.u32(m.frames_rejected);
  w.u32(m.replays);
  w.u32(m.frames_sent);
  w.u32(m.replies_dropped);
  w.u32(m.telemetry_dropped);
  w.u32(m.overruns);
  w.u32(m.worst_tick_us);
  w.u32(m.ticks);
  return w.size();
}
bool decode(const uint8_t* in, size_t n, StatsMsg* m) {
  if (n != StatsMsg::kSize) return false;
  WireReader r(in, n);
  m->frames_received = r.u32();
  m->frames_rejected = r.u32();
  m->replays = r.u32();
  m->frames_sent = r.u32();
  m->replies_dropped = r.u32();
  m->telemetry_dropped = r.u32();
  m->overruns = r.u32();
  m->worst_tick_us = r.u32();
  m->ticks = r.u32();
  return true;
}

size_t encode(const TelemetryChirpMsg& m, uint8_t* out, size_t cap) {
  if (!fits<TelemetryChirpMsg>(cap)) return 0;
  WireWriter w(out, cap);
  w.u32(m.seq);
  w.u32(m.t_us);
  w.f32(m.u);
  w.f32(m.y);
  w.u8(m.flags);
  return w.size();
}
bool decode(const uint8_t* in, size_t n, TelemetryChirpMsg* m) {
  if (n != TelemetryChirpMsg::kSize) return false;
  WireReader r(in, n);
  m->seq = r.u32();
  m->t_us = r.u32();
  m->u = r.f32();
  m->y = r.f32();
  m->flags = r.u8();
  return true;
}

size_t encode(const TelemetryRunMsg& m, uint8_t* out, size_t cap) {
  if (!fits<TelemetryRunMsg>(cap)) return 0;
  WireWriter w(out, cap);
  w.u32(m.seq);
  w.u32(m.t_us);
  w.f32(m.r);
  w.f32(m.y);
  w.f32(m.u);
  w.f32(m.u0);
  w.f32(m.u_d);
  w.f32(m.d_e);
  w.f32(m.s2);
  w.u8(m.flags);
  w.u32(m.param_hash);
  return w.size();
}
bool decode(const uint8_t* in, size_t n, TelemetryRunMsg* m) {
  if (n != TelemetryRunMsg::kSize) return false;
  WireReader r(in, n);
  m->seq = r.u32();
  m->t_us = r.u32();
  m->r = r.f32();
  m->y = r.f32();
  m->u = r.f32();
  m->u0 = r.f32();
  m->u_d = r.f32();
  m->d_e = r.f32();
  m->s2 = r.f32();
  m->flags = r.u8();
  m->param_hash = r.u32();
  return true;
}

// ---- names --------------------------------------------------------------------------------------
const char* to_string(MsgId id) {
  switch (id) {
    case MsgId::kHello: return "HELLO";
    case MsgId::kPing: return "PING";
    case MsgId::kStop: return "STOP";
    case MsgId::kClearFault: return "CLEAR_FAULT";
    case MsgId::kSetLimits: return "SET_LIMITS";
    case MsgId::kStatsRead: return "STATS_READ";
    case MsgId::kChirpStart: return "CHIRP_START";
    case MsgId::kParamWrite: return "PARAM_WRITE";
    case MsgId::kParamCommit: return "PARAM_COMMIT";
    case MsgId::kParamRead: return "PARAM_READ";
    case MsgId::kRefPoint: return "REF_POINT";
    case MsgId::kRunStart: return "RUN_START";
    case MsgId::kInfo: return "INFO";
    case MsgId::kAck: return "ACK";
    case MsgId::kNack: return "NACK";
    case MsgId::kFault: return "FAULT";
    case MsgId::kStats: return "STATS";
    case MsgId::kTelemetryChirp: return "TELEMETRY_CHIRP";
    case MsgId::kTelemetryRun: return "TELEMETRY_RUN";
    case MsgId::kParamData: return "PARAM_DATA";
  }
  return "unknown message";
}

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
