// The device state machine: what runs on the actuator's microcontroller (and, unchanged, in the
// virtual SEA).
//
// Use: construct one Device with a Hal and a DeviceConfig (it owns no memory outside itself,
// touches no heap and does not call the Hal from its constructor, so it may be a member of the
// object implementing the Hal); feed it the bytes received from the host with receive() in any
// split, and call tick() once per sample period from the sample timer (or the simulated clock) at
// sample_rate_hz(). Call both from the same execution context (or with the timer interrupt masked
// around receive()): the Device is not reentrant.
//
// States: kIdle (u = 0), kExciting (the chirp of CHIRP_START), kRunning (the controller with the
// committed parameter set, RUN_START), kFault (u = 0, latched until CLEAR_FAULT). Each tick reads
// y, checks it, computes u, clamps |u| <= u_max, writes the actuator and emits at most one
// telemetry frame (and one FAULT frame on a fault): bounded time. The watchdog stops an activity
// when no valid host frame arrived for watchdog_ms. Every command is answered (ACK/NACK, INFO,
// PARAM_DATA, STATS) from receive(). The wire spec is README.md.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

#include "sea/device/chirp.hpp"
#include "sea/device/controller.hpp"
#include "sea/device/dispatch.hpp"
#include "sea/device/frame.hpp"
#include "sea/device/hal.hpp"
#include "sea/device/messages.hpp"
#include "sea/device/reference.hpp"
#include "sea/device/schema.hpp"

namespace sea::device {

// Firmware version reported in INFO (kept equal to the toolchain's version by hand: the device core
// cannot see the host's generated version header when it is cross-built).
inline constexpr uint8_t kFirmwareVersionMajor = 0;
inline constexpr uint8_t kFirmwareVersionMinor = 1;
inline constexpr uint8_t kFirmwareVersionPatch = 0;

// SET_LIMITS accepts watchdog periods in this range, and so does every config that sets one (the
// virtual SEA's configs/sim.json, controller.json's limits): one range everywhere.
inline constexpr uint16_t kMinWatchdogMs = 10;
inline constexpr uint16_t kMaxWatchdogMs = 10000;

struct DeviceConfig {
  char name[16] = {};                   // reported in INFO, zero padded
  uint32_t max_sample_rate_hz = 10000;  // CHIRP_START / the parameter set may not ask for more
  float u_max = 1.0f;                   // hardware actuator limit (SET_LIMITS may lower it, never raise it)
  float y_max = 1.0f;                   // hardware output limit (same rule)
  uint16_t watchdog_ms = 100;
  uint32_t default_sample_rate_hz = 1000;  // the Hal's sample timer starts at this rate
};

// Counters for link quality and diagnostics (never reset while the device runs). The StatsMsg part (frames
// received/rejected/sent, replays, replies and telemetry dropped, overruns, worst tick, ticks; protocol.hpp)
// is what STATS_READ sends; the rest stays on the device.
struct DeviceStats : StatsMsg {
  uint32_t sessions = 0;           // HELLOs answered (each starts a host session)
  uint32_t activities = 0;         // chirps and runs started
  uint32_t frames_dropped = 0;     // transmit() did not accept the whole frame (replies + telemetry dropped)
  uint32_t saturated_samples = 0;  // samples where the command hit u_max
};

class Device {
 public:
  Device(Hal* hal, const DeviceConfig& cfg);

  // Bytes from the host, any split; every complete frame is handled (and answered) before this
  // returns.
  void receive(const uint8_t* data, size_t n);
  // One sample period.
  void tick();

  uint32_t sample_rate_hz() const { return sample_rate_hz_; }
  State state() const { return state_; }
  Fault fault() const { return fault_; }
  const DeviceStats& stats() const { return stats_; }
  float u_max() const { return u_max_; }
  float y_max() const { return y_max_; }
  uint16_t watchdog_ms() const { return watchdog_ms_; }
  bool has_verified_params() const { return has_params_; }
  uint32_t param_hash() const { return param_hash_; }  // 0 when there is no committed set

  // Timing that only the caller of tick() can see, kept for STATS: a sample tick that came late
  // (the timer fired while the previous tick still ran; the virtual SEA was not scheduled), and
  // the time one tick() took on the board's own clock. Both are cheap and heap-free; a board that
  // does not measure simply never calls them (STATS then reports 0).
  void note_overrun() { ++stats_.overruns; }
  void note_tick_us(uint32_t us) {
    if (us > stats_.worst_tick_us) stats_.worst_tick_us = us;
  }

 private:
  void handle(const Frame& f);
  // The answer of a command's handler: ACK with value (reason kOk), NACK with reason and detail, or nothing
  // more when the handler sent its own reply (INFO, STATS, PARAM_DATA).
  struct Answer {
    Nack reason = Nack::kOk;
    uint8_t detail = 0;
    uint32_t value = 0;
    bool replied = false;
  };
  static Answer ok(uint32_t value = 0) { return Answer{.value = value}; }
  static Answer refuse(Nack reason) { return Answer{.reason = reason}; }
  template <class E>
  static Answer invalid(E e);  // NACK kInvalidParam, detail e
  template <class M>
  void run(const Frame& f, const M& m);
  // One handler per host -> device message (MsgKind kCommand or kQuery, messages.hpp), run after the state
  // check its command needs (needs(), device.cpp): an explicit specialization each, in device.cpp.
  template <class M>
  Answer on(const Frame& f, const M& m);

  void tick_exciting(uint32_t now_us, float y);
  void tick_running(uint32_t now_us, float y);
  template <class M>
  M begin_sample(uint32_t now_us, float y);
  template <class M>
  void fault_sample(M& m, Fault f, uint32_t now_us);
  bool clamp_to_u_max(float* u) const;
  template <class M>
  void end_sample(M& m, float u, bool saturated, bool last);
  // Returns the fault the sample y (or the watchdog) calls for, kNone if none.
  Fault check(uint32_t now_us, float y, float y_max) const;
  void enter_fault(Fault code, uint32_t now_us);
  void begin_activity(State s);

  void ack(const Frame& f, uint32_t value);
  void nack(const Frame& f, Nack reason, uint8_t detail = 0);
  // Sends the answer to command f (same seq) and keeps it in the reply cache if f is a cached
  // command. Returns Answer{.replied = true}.
  template <class M>
  Answer reply(const Frame& f, const M& m);
  // Device-originated frames (telemetry, FAULT) use seq 0.
  template <class M>
  void send_message(const M& m, uint8_t seq);
  // origin says which DeviceStats drop counter a refused frame goes to.
  enum class Origin : uint8_t { kReply, kDevice };
  bool send(const uint8_t* wire, size_t n, Origin origin);

  Hal* hal_;
  DeviceConfig cfg_;
  State state_ = State::kIdle;
  Fault fault_ = Fault::kNone;
  float u_max_;
  float y_max_;
  uint16_t watchdog_ms_;
  uint32_t sample_rate_hz_;
  DeviceStats stats_{};
  FrameReader reader_{};

  // Reply cache: the last non-read-only command and the bytes of its reply (see README: retries).
  bool cache_valid_ = false;
  MsgId cache_id_{};
  uint8_t cache_seq_ = 0;
  uint8_t cache_size_ = 0;
  std::array<uint8_t, kMaxWireFrame> cache_frame_{};

  // The current activity (exciting or running).
  bool activity_started_ = false;  // false until its first tick, which is sample 0 at t_us = 0
  uint32_t activity_start_us_ = 0;
  uint32_t last_rx_us_ = 0;    // arrival of the last valid host frame
  uint32_t sample_index_ = 0;  // next sample
  uint32_t sample_count_ = 0;  // samples in the activity; 0 = until STOP
  uint16_t decimate_ = 1;
  ChirpGenerator chirp_{};

  // Parameter upload: staged bytes, then the committed (verified) set.
  std::array<uint8_t, kMaxParamBytes> staging_{};
  std::array<uint8_t, kMaxParamBytes> committed_{};
  uint16_t committed_size_ = 0;
  bool has_params_ = false;
  uint32_t param_hash_ = 0;
  ControllerParams params_{};
  ControllerState controller_{};

  // Run reference.
  ReferenceParams reference_{};
  ReferenceGenerator reference_gen_{};  // made at RUN_START: the tick's r, in integer and float only
  ReferenceTable table_{};
  uint64_t table_received_ = 0;  // bit i: point i received since the table's count last changed
};

}  // namespace sea::device
