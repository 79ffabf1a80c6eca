#include "sea/device/device.hpp"

#include <cassert>
#include <cmath>
#include <type_traits>

#include "sea/device/crc.hpp"

namespace sea::device {
namespace {

// Commands whose reply is cached so that a retry (same id and seq) is answered without applying it twice
// (MsgKind::kCommand; HELLO, PING, PARAM_READ and STATS_READ are kQuery, executed afresh).
bool is_cached(MsgId id) {
  MsgKind kind{};
  return kind_of(id, &kind) && kind == MsgKind::kCommand;
}

bool is_active(State s) { return s == State::kExciting || s == State::kRunning; }

template <class E>
uint8_t code(E e) {
  return static_cast<uint8_t>(e);
}

// What a command needs of the device's state before its handler runs (checked after the payload decoded):
// kNotActive refuses an exciting or running device (NACK kWrongState); kIdle also refuses a latched fault
// first (NACK kFaultLatched, detail: the fault). Everything else runs in any state.
enum class Needs : uint8_t { kAnyState, kNotActive, kIdle };
template <class M>
constexpr Needs needs() {
  if constexpr (std::is_same_v<M, ChirpStartCmd> || std::is_same_v<M, RunStartCmd>) return Needs::kIdle;
  if constexpr (std::is_same_v<M, SetLimitsCmd> || std::is_same_v<M, ParamWriteCmd> ||
                std::is_same_v<M, ParamCommitCmd> || std::is_same_v<M, RefPointCmd>) {
    return Needs::kNotActive;
  }
  return Needs::kAnyState;
}

}  // namespace

Device::Device(Hal* hal, const DeviceConfig& cfg)
    : hal_(hal),
      cfg_(cfg),
      u_max_(cfg.u_max),
      y_max_(cfg.y_max),
      watchdog_ms_(cfg.watchdog_ms),
      sample_rate_hz_(cfg.default_sample_rate_hz) {
  assert(hal != nullptr);
}

// ---- one handler per command (its state check is needs() above) -------------------------------------
template <class E>
Device::Answer Device::invalid(E e) {
  return Answer{.reason = Nack::kInvalidParam, .detail = code(e)};
}

template <>
Device::Answer Device::on(const Frame& f, const HelloCmd&) {
  cache_valid_ = false;  // a new session starts with HELLO: its sequence numbers start afresh
  ++stats_.sessions;
  InfoMsg info;
  for (size_t i = 0; i < kDeviceNameSize; ++i) info.name[i] = cfg_.name[i];
  info.fw_major = kFirmwareVersionMajor;
  info.fw_minor = kFirmwareVersionMinor;
  info.fw_patch = kFirmwareVersionPatch;
  info.protocol_version = kProtocolVersion;
  info.schema_hash = kSchemaHash;
  info.max_sample_rate_hz = cfg_.max_sample_rate_hz;
  info.u_max = u_max_;
  info.y_max = y_max_;
  info.watchdog_ms = watchdog_ms_;
  info.state = state_;
  info.fault = fault_;
  info.sample_rate_hz = sample_rate_hz_;
  return reply(f, info);
}

template <>
Device::Answer Device::on(const Frame&, const PingCmd&) {
  return ok(static_cast<uint32_t>(code(state_)) | (static_cast<uint32_t>(code(fault_)) << 8));
}

template <>
Device::Answer Device::on(const Frame&, const StopCmd&) {
  if (is_active(state_)) state_ = State::kIdle;
  hal_->write_actuator(0.0f);  // at once, not at the next tick
  return ok();
}

template <>
Device::Answer Device::on(const Frame&, const ClearFaultCmd&) {
  if (state_ == State::kFault) {
    state_ = State::kIdle;
    fault_ = Fault::kNone;
  }
  return ok();
}

template <>
Device::Answer Device::on(const Frame& f, const StatsReadCmd&) {
  return reply(f, static_cast<const StatsMsg&>(stats_));
}

template <>
Device::Answer Device::on(const Frame&, const SetLimitsCmd& m) {
  if (!std::isfinite(m.u_max) || !std::isfinite(m.y_max)) return invalid(LimitsError::kNonFinite);
  if (!(m.u_max > 0.0f) || m.u_max > cfg_.u_max) return invalid(LimitsError::kUMax);
  if (!(m.y_max > 0.0f) || m.y_max > cfg_.y_max) return invalid(LimitsError::kYMax);
  if (m.watchdog_ms < kMinWatchdogMs || m.watchdog_ms > kMaxWatchdogMs) return invalid(LimitsError::kWatchdog);
  u_max_ = m.u_max;
  y_max_ = m.y_max;
  watchdog_ms_ = m.watchdog_ms;
  return ok();
}

template <>
Device::Answer Device::on(const Frame&, const ChirpStartCmd& m) {
  ChirpError e = validate(m.chirp);
  if (e == ChirpError::kOk && m.chirp.sample_rate_hz > cfg_.max_sample_rate_hz) {
    e = ChirpError::kBadSampleRate;
  }
  if (e == ChirpError::kOk && !hal_->set_sample_rate_hz(m.chirp.sample_rate_hz)) {
    e = ChirpError::kBadSampleRate;
  }
  if (e != ChirpError::kOk) return invalid(e);
  sample_rate_hz_ = m.chirp.sample_rate_hz;
  chirp_ = ChirpGenerator(m.chirp);
  sample_count_ = chirp_.sample_count();
  decimate_ = m.chirp.decimate;
  begin_activity(State::kExciting);
  return ok(sample_count_);
}

template <>
Device::Answer Device::on(const Frame&, const ParamWriteCmd& m) {
  if (static_cast<size_t>(m.offset) + m.n > kMaxParamBytes) return invalid(ParamError::kBadLength);
  for (size_t i = 0; i < m.n; ++i) staging_[m.offset + i] = m.bytes[i];
  return ok(static_cast<uint32_t>(m.offset) + m.n);
}

template <>
Device::Answer Device::on(const Frame&, const ParamCommitCmd& m) {
  // Any commit attempt retires the previous set: after a failed upload nothing stale can be run.
  has_params_ = false;
  param_hash_ = 0;
  committed_size_ = 0;
  if (m.total_length == 0 || m.total_length > kMaxParamBytes) return invalid(ParamError::kBadLength);
  const uint32_t hash = crc32_ieee(staging_.data(), m.total_length);
  if (hash != m.expected_hash) return refuse(Nack::kHashMismatch);
  ParamError e = decode(staging_.data(), m.total_length, &params_);
  if (e == ParamError::kOk) e = validate(params_);
  if (e == ParamError::kOk && params_.sample_rate_hz > cfg_.max_sample_rate_hz) {
    e = ParamError::kUnsupportedRate;
  }
  if (e != ParamError::kOk) return invalid(e);
  for (size_t i = 0; i < m.total_length; ++i) committed_[i] = staging_[i];
  committed_size_ = m.total_length;
  param_hash_ = hash;
  has_params_ = true;
  return ok(hash);
}

template <>
Device::Answer Device::on(const Frame& f, const ParamReadCmd& m) {
  if (!has_params_) return refuse(Nack::kNoVerifiedParams);
  if (m.n > kMaxParamChunk || static_cast<size_t>(m.offset) + m.n > committed_size_) {
    return invalid(ParamError::kBadLength);
  }
  ParamDataMsg d;
  d.offset = m.offset;
  d.n = m.n;
  for (size_t i = 0; i < m.n; ++i) d.bytes[i] = committed_[m.offset + i];
  return reply(f, d);
}

template <>
Device::Answer Device::on(const Frame&, const RefPointCmd& m) {
  if (m.count == 0 || m.count > kMaxReferencePoints || m.index >= m.count) return invalid(ReferenceError::kBadTable);
  if (!std::isfinite(m.t_s) || !std::isfinite(m.r)) return invalid(ReferenceError::kNonFinite);
  if (m.count != table_.count) {  // a new table: forget which points arrived
    table_.count = m.count;
    table_received_ = 0;
  }
  table_.points[m.index] = ReferencePoint{m.t_s, m.r};
  table_received_ |= uint64_t{1} << m.index;
  return ok();
}

template <>
Device::Answer Device::on(const Frame&, const RunStartCmd& m) {
  if (!has_params_) return refuse(Nack::kNoVerifiedParams);
  if (m.param_hash != param_hash_) return refuse(Nack::kHashMismatch);
  const uint32_t rate_hz = params_.sample_rate_hz;
  ReferenceError e = validate(m.reference, table_, rate_hz);
  if (e == ReferenceError::kOk && m.decimate == 0) e = ReferenceError::kBadDecimate;
  if (e == ReferenceError::kOk && m.reference.kind == ReferenceKind::kTable) {
    const uint64_t all = table_.count >= 64 ? ~uint64_t{0} : (uint64_t{1} << table_.count) - uint64_t{1};
    if (table_received_ != all) e = ReferenceError::kBadTable;
  }
  if (e == ReferenceError::kOk && (rate_hz > cfg_.max_sample_rate_hz || !hal_->set_sample_rate_hz(rate_hz))) {
    e = ReferenceError::kBadSampleRate;
  }
  if (e != ReferenceError::kOk) return invalid(e);
  sample_rate_hz_ = rate_hz;
  reference_ = m.reference;
  reference_gen_ = ReferenceGenerator(m.reference, rate_hz);
  decimate_ = m.decimate;
  sample_count_ = reference_sample_count(m.reference, rate_hz);
  // The jump detector's tables now, while idle: the run's first tick (controller_reset) stays short.
  controller_prepare(params_, &controller_);
  begin_activity(State::kRunning);
  return ok(param_hash_);
}

// ---- receive ------------------------------------------------------------------------------------
void Device::receive(const uint8_t* data, size_t n) {
  for (size_t i = 0; i < n; ++i) {
    if (!reader_.push(data[i])) continue;
    ++stats_.frames_received;
    last_rx_us_ = hal_->now_us();  // any valid frame from the host feeds the watchdog
    handle(reader_.frame());
  }
  stats_.frames_rejected = reader_.bad_frames();
}

void Device::handle(const Frame& f) {
  if (is_cached(f.id) && cache_valid_ && cache_id_ == f.id && cache_seq_ == f.seq) {
    ++stats_.replays;
    send(cache_frame_.data(), cache_size_, Origin::kReply);
    return;
  }
  switch (dispatch_frame<Direction::kToDevice>(f, [this, &f](const auto& m) { run(f, m); })) {
    case Dispatch::kHandled: return;
    case Dispatch::kUnknownId: nack(f, Nack::kUnknownMsg); return;
    case Dispatch::kBadLength: nack(f, Nack::kBadLength); return;
  }
}

// The state check the command needs, its handler, and the answer (ACK or NACK) unless it replied itself.
template <class M>
void Device::run(const Frame& f, const M& m) {
  if constexpr (needs<M>() == Needs::kIdle) {
    if (state_ == State::kFault) return nack(f, Nack::kFaultLatched, code(fault_));
  }
  if constexpr (needs<M>() != Needs::kAnyState) {
    if (is_active(state_)) return nack(f, Nack::kWrongState);
  }
  const Answer a = on(f, m);
  if (a.replied) return;
  if (a.reason == Nack::kOk) return ack(f, a.value);
  nack(f, a.reason, a.detail);
}

// ---- tick ---------------------------------------------------------------------------------------
void Device::tick() {
  const uint32_t now_us = hal_->now_us();
  const float y = hal_->read_sensor();
  ++stats_.ticks;
  switch (state_) {
    case State::kIdle: {
      hal_->write_actuator(0.0f);
      const Fault f = check(now_us, y, y_max_);
      if (f != Fault::kNone) enter_fault(f, now_us);
      return;
    }
    case State::kFault: hal_->write_actuator(0.0f); return;
    case State::kExciting: tick_exciting(now_us, y); return;
    case State::kRunning: tick_running(now_us, y); return;
  }
}

Fault Device::check(uint32_t now_us, float y, float y_max) const {
  // Unsigned difference: correct across the 2^32 us wrap of the clock.
  if (is_active(state_) && now_us - last_rx_us_ > static_cast<uint32_t>(watchdog_ms_) * uint32_t{1000}) {
    return Fault::kWatchdog;
  }
  if (!std::isfinite(y)) return Fault::kSensor;
  if (std::fabs(y) > y_max) return Fault::kYLimit;
  return Fault::kNone;
}

// The telemetry sample both activities start from: its seq, the time since the activity's first tick, y.
template <class M>
M Device::begin_sample(uint32_t now_us, float y) {
  if (!activity_started_) {
    activity_started_ = true;
    activity_start_us_ = now_us;
  }
  M m;
  m.seq = sample_index_;
  m.t_us = now_us - activity_start_us_;
  m.y = y;
  return m;
}

// A fault at this sample: u = 0 at once, the sample sent flagged, then the FAULT frame.
template <class M>
void Device::fault_sample(M& m, Fault f, uint32_t now_us) {
  hal_->write_actuator(0.0f);
  m.u = 0.0f;
  m.flags = kFlagFault;
  send_message(m, 0);
  enter_fault(f, now_us);
}

// Clamps *u to |u| <= u_max; true if it had to.
bool Device::clamp_to_u_max(float* u) const {
  if (*u <= u_max_ && *u >= -u_max_) return false;
  *u = *u > 0.0f ? u_max_ : -u_max_;
  return true;
}

// Writes the applied u and sends every decimate-th sample and the last; the last ends the activity (u is held
// for this period; the next, idle, tick writes 0).
template <class M>
void Device::end_sample(M& m, float u, bool saturated, bool last) {
  if (saturated) {
    m.flags |= kFlagSaturated;
    ++stats_.saturated_samples;
  }
  hal_->write_actuator(u);
  m.u = u;
  if (last) m.flags |= kFlagLast;
  if (last || sample_index_ % decimate_ == 0) send_message(m, 0);
  ++sample_index_;
  if (last) state_ = State::kIdle;
}

void Device::tick_exciting(uint32_t now_us, float y) {
  auto m = begin_sample<TelemetryChirpMsg>(now_us, y);
  const Fault f = check(now_us, y, y_max_);
  if (f != Fault::kNone) return fault_sample(m, f, now_us);
  float u = chirp_.value(sample_index_);
  const bool saturated = clamp_to_u_max(&u);
  end_sample(m, u, saturated, sample_index_ + 1 >= sample_count_);
}

void Device::tick_running(uint32_t now_us, float y) {
  auto m = begin_sample<TelemetryRunMsg>(now_us, y);
  m.param_hash = param_hash_;
  // The tighter of the device's limit and the parameter set's own.
  const float y_max = params_.y_max < y_max_ ? params_.y_max : y_max_;
  Fault f = check(now_us, y, y_max);
  ControllerOutput out;
  if (f == Fault::kNone) {
    if (sample_index_ == 0) controller_reset(params_, &controller_, y, 0.0f);  // idle held u = 0
    m.r = reference_gen_.value(sample_index_, table_);
    out = controller_step(params_, &controller_, m.r, y);
    if (!std::isfinite(out.u)) f = Fault::kInternal;
  }
  if (f != Fault::kNone) return fault_sample(m, f, now_us);
  float u = out.u;
  const bool clamped = clamp_to_u_max(&u);
  if (clamped) controller_set_applied(&controller_, u);  // the DOB and the observer must see what was applied
  m.u0 = out.u0;
  m.u_d = out.u_d;
  m.d_e = out.d_e;
  m.s2 = out.s2;
  end_sample(m, u, out.saturated || clamped, sample_count_ != 0 && sample_index_ + 1 >= sample_count_);
}

void Device::enter_fault(Fault fault_code, uint32_t now_us) {
  hal_->write_actuator(0.0f);
  state_ = State::kFault;
  fault_ = fault_code;
  FaultMsg m;
  m.code = fault_code;
  m.t_us = now_us - activity_start_us_;
  send_message(m, 0);
}

void Device::begin_activity(State s) {
  state_ = s;
  ++stats_.activities;
  activity_started_ = false;
  sample_index_ = 0;
}

// ---- replies ------------------------------------------------------------------------------------
void Device::ack(const Frame& f, uint32_t value) {
  AckMsg m;
  m.msg_id = f.id;
  m.value = value;
  (void)reply(f, m);
}

void Device::nack(const Frame& f, Nack reason, uint8_t detail) {
  NackMsg m;
  m.msg_id = f.id;
  m.reason = reason;
  m.detail = detail;
  (void)reply(f, m);
}

template <class M>
Device::Answer Device::reply(const Frame& f, const M& m) {
  std::array<uint8_t, kMaxWireFrame> wire;  // encode_message fills what is sent
  const size_t n = encode_message(m, f.seq, wire.data(), wire.size());
  assert(n > 0);
  send(wire.data(), n, Origin::kReply);
  if (is_cached(f.id)) {
    cache_valid_ = true;
    cache_id_ = f.id;
    cache_seq_ = f.seq;
    cache_size_ = static_cast<uint8_t>(n);
    for (size_t i = 0; i < n; ++i) cache_frame_[i] = wire[i];
  }
  return Answer{.replied = true};
}

template <class M>
void Device::send_message(const M& m, uint8_t seq) {
  std::array<uint8_t, kMaxWireFrame> wire;  // encode_message fills what is sent
  const size_t n = encode_message(m, seq, wire.data(), wire.size());
  assert(n > 0);
  send(wire.data(), n, Origin::kDevice);
}

bool Device::send(const uint8_t* wire, size_t n, Origin origin) {
  if (hal_->transmit(wire, n) == n) {
    ++stats_.frames_sent;
    return true;
  }
  ++stats_.frames_dropped;
  if (origin == Origin::kReply) {
    ++stats_.replies_dropped;
  } else {
    ++stats_.telemetry_dropped;
  }
  return false;
}

}  // namespace sea::device
