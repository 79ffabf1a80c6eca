// The linear chirp excitation used for system identification, and the fixed-point sweep phase that the
// chirp and the run's references (reference.hpp) share.
//
// u(t) = offset                                        during the settle time, 0 <= t < settle_s,
//        offset + w(tau) A sin(2 pi (f0 tau + (f1 - f0) tau^2 / (2 T)))
//                                                      during each of `repeat` sweeps,
//        offset                                        after the last sweep,
// with tau the time since the start of the current sweep, T = duration_s, and w a raised-cosine
// fade-in over the first fade_s and fade-out over the last fade_s of every sweep (w = 1 when fade_s
// = 0). Sweeps follow each other back to back. The device writes u = 0 once the excitation is over
// (the activity has chirp_sample_count() samples, sample k at t = k / sample_rate_hz).
//
// ChirpGenerator::value(k) is THE formula: the device calls it per sample, and chirp_value() (the host's
// check of a log, the planned u of a plot) calls it for the sample nearest to t. The sample tick uses
// integer and float arithmetic only (the Cortex-M4F's FPU is single precision, double would be
// software): time is the sample index, positions are Q32.32 samples (uint64_t, 2^-32 of a sample), and
// the phase is Q0.64 cycles modulo one, computed exactly from the index with 64-bit modular products
// (SweepPhase), so nothing accumulates and a sweep of 2^31 samples ends as precisely as it starts. Only
// the constructors (at CHIRP_START / RUN_START, outside the tick) use double.
#pragma once

#include <cstdint>
#include <tuple>

#include "sea/device/wire_fields.hpp"

namespace sea::device {

// A position or a length in samples as Q32.32 fixed point: value * 2^32.
using SamplesQ32 = uint64_t;

// seconds * fs in Q32.32, rounded; negative -> 0, beyond 2^62 samples saturates there. Uses double (setup).
SamplesQ32 to_samples_q32(double seconds, uint32_t sample_rate_hz);

// w / fs in seconds, float (for the fade and the reference table).
float to_seconds(SamplesQ32 w, uint32_t sample_rate_hz);

// The phase of a linear sweep, phi(tau) = f0 tau + (f1 - f0) tau^2 / (2 T) cycles (a sine when f1 = f0),
// at a position w = m + e samples into the sweep (m the integer part, e the fraction): in samples phi =
// a w + b w^2 with a = f0 / fs, b = (f1 - f0) / (2 T fs^2). a is held as Q0.64 (a * 2^64), b as Q0.96
// (two's complement), and every product is taken modulo 2^64 of a cycle, which keeps exactly the
// fractional cycles: a m + b m^2 mod 1 is exact for the coefficients held, and the terms of e are 64 x
// 32-bit products. The error is that of a and b in double (relative 2^-53 of the phase) plus ~2^-32 of
// a cycle: below 1e-6 cycles over the longest sweep the device allows (2^31 samples at 10 kHz,
// 5e8 cycles) and below 1e-9 after 600 s at 1 kHz (tests/device/chirp_test.cpp, against long double).
class SweepPhase {
 public:
  SweepPhase() = default;
  // |f1 - f0| / (2 T fs^2) must be below 1/2 (any valid chirp or reference: T is at least two samples).
  SweepPhase(float f0_hz, float f1_hz, float sweep_s, uint32_t sample_rate_hz);

  // The fractional cycles at w, in units of 2^-64 cycle. w < 2^63.
  uint64_t cycles_q64(SamplesQ32 w) const;
  // sin(2 pi phi(w)), the phase reduced to [0, 1) cycles before the float sine.
  float sine(SamplesQ32 w) const;

 private:
  uint64_t a_q64_ = 0;  // f0 / fs cycles per sample, * 2^64
  int64_t b_q64_ = 0;   // (f1 - f0) / (2 T fs^2) cycles per sample^2: floor(b * 2^64) (negative: falling)
  uint32_t b_low_ = 0;  // and the next 32 bits of b * 2^64
};

struct ChirpParams {
  float f0_hz = 0.1f;        // start frequency
  float f1_hz = 20.0f;       // end frequency (below Nyquist)
  float duration_s = 10.0f;  // T: length of one sweep
  float amplitude = 1.0f;    // A (actuator units), >= 0
  float offset = 0.0f;       // added throughout (actuator units)
  float fade_s = 0.0f;       // raised-cosine fade in/out at each end of a sweep, 0 <= fade_s <= T / 2
  float settle_s = 0.0f;     // time at `offset` before the first sweep
  uint32_t sample_rate_hz = 1000;
  // Telemetry every `decimate`-th sample (>= 1); the last sample is always sent.
  uint16_t decimate = 1;
  uint16_t repeat = 1;  // number of sweeps (>= 1)

  // In wire order (CHIRP_START carries them in place, the schema lists them without a prefix).
  static constexpr auto kFields =
      std::tuple{field("f0_hz", &ChirpParams::f0_hz),           field("f1_hz", &ChirpParams::f1_hz),
                 field("duration_s", &ChirpParams::duration_s), field("amplitude", &ChirpParams::amplitude),
                 field("offset", &ChirpParams::offset),         field("fade_s", &ChirpParams::fade_s),
                 field("settle_s", &ChirpParams::settle_s),     field("sample_rate_hz", &ChirpParams::sample_rate_hz),
                 field("decimate", &ChirpParams::decimate),     field("repeat", &ChirpParams::repeat)};
};

enum class ChirpError : uint8_t {
  kOk = 0,
  kNonFinite,      // a float field is NaN or infinite
  kBadSampleRate,  // sample_rate_hz is 0 (the device also uses it for "above the device's maximum")
  kBadFrequency,   // f0 or f1 negative, or at/above Nyquist (sample_rate_hz / 2)
  kBadDuration,    // duration_s <= 0, or shorter than two samples
  kBadAmplitude,   // amplitude < 0
  kBadFade,        // fade_s < 0 or 2 fade_s > duration_s
  kBadSettle,      // settle_s < 0
  kBadDecimate,    // decimate == 0
  kBadRepeat,      // repeat == 0
  kTooLong,        // more than 2^31 samples
};

const char* to_string(ChirpError e);

ChirpError validate(const ChirpParams& p);

// Samples in the whole activity: round((settle_s + repeat * duration_s) * sample_rate_hz). p must
// be valid.
uint32_t chirp_sample_count(const ChirpParams& p);

// Planned u at time t_s (seconds since the start of the activity): the generator's sample nearest to
// t_s * fs (the device only makes samples; every log time is k / fs). p must be valid.
float chirp_value(const ChirpParams& p, double t_s);

// Per-sample generator on the device clock: value(k) is u at sample k, t = k / fs. The constructor
// (CHIRP_START) uses double; value() integer and float only. Sample k is in the settle time while
// k < settle_s fs, then in sweep j = floor((k - settle_s fs) / (T fs)) at w = k - settle_s fs - j T fs
// samples (all in Q32.32, so a settle or sweep that is not a whole number of samples still starts at
// the first sample at or after its exact time, and the sweep's phase counts from that exact time).
class ChirpGenerator {
 public:
  ChirpGenerator() = default;
  explicit ChirpGenerator(const ChirpParams& p);

  float value(uint32_t k) const;
  uint32_t sample_count() const { return count_; }
  const ChirpParams& params() const { return p_; }

 private:
  ChirpParams p_{};
  uint32_t count_ = 0;
  SamplesQ32 settle_q32_ = 0;
  SamplesQ32 sweep_q32_ = 1;
  SweepPhase phase_{};
};

}  // namespace sea::device
