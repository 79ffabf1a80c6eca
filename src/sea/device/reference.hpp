// The reference r(t) the controller follows in the RUN state.
//
// Kinds (RUN_START's `kind` byte): zero, step, sine, square, table, chirp. For every kind r = offset
// before start_s; after it, with tau = t - start_s:
//   zero:   offset
//   step:   offset + amplitude
//   sine:   offset + amplitude sin(2 pi f tau)
//   square: offset + amplitude for the first half of each period 1/f, offset - amplitude for
//           the second half
//   table:  offset + piecewise-linear interpolation of the uploaded points (t_s, r) at tau,
//           holding the first value before the first point and the last value after the last
//           one (amplitude is not used)
//   chirp:  offset + amplitude sin(2 pi (f0 s + (f1 - f0) s^2 / (2 T))), f0 = frequency_hz,
//           f1 = frequency_end_hz, T = sweep_s, s = tau modulo T: the sweep repeats back to back
//           until the run ends (a closed-loop excitation for re-identification: the periodic sweeps
//           can be averaged, and the loop never idles while the log is still recording)
// The run lasts duration_s (0 = until STOP). ReferenceGenerator::value(k) is the formula: like the
// chirp (chirp.hpp) it works from the sample index in integer and Q32.32 / Q0.64 fixed point and
// float, so the sample tick needs no double and nothing drifts over a long run. The table is filled by
// REF_POINT commands before RUN_START; it holds at most kMaxReferencePoints points.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <tuple>

#include "sea/device/chirp.hpp"
#include "sea/device/wire_fields.hpp"

namespace sea::device {

inline constexpr size_t kMaxReferencePoints = 64;

enum class ReferenceKind : uint8_t { kZero = 0, kStep = 1, kSine = 2, kSquare = 3, kTable = 4, kChirp = 5 };

struct ReferenceParams {
  ReferenceKind kind = ReferenceKind::kZero;
  float amplitude = 0.0f;
  float frequency_hz = 0.0f;  // sine, square, chirp's f0: > 0 and below Nyquist
  float start_s = 0.0f;       // >= 0
  float offset = 0.0f;
  float duration_s = 0.0f;        // >= 0; 0 runs until STOP
  float frequency_end_hz = 0.0f;  // chirp's f1: > 0 and below Nyquist (other kinds: not used)
  float sweep_s = 0.0f;           // chirp's T: one sweep, at least two samples (other kinds: not used)

  // In wire order (RUN_START carries them in place, the schema lists them without a prefix).
  static constexpr auto kFields = std::tuple{field("kind", &ReferenceParams::kind),
                                             field("amplitude", &ReferenceParams::amplitude),
                                             field("frequency_hz", &ReferenceParams::frequency_hz),
                                             field("start_s", &ReferenceParams::start_s),
                                             field("offset", &ReferenceParams::offset),
                                             field("duration_s", &ReferenceParams::duration_s),
                                             field("frequency_end_hz", &ReferenceParams::frequency_end_hz),
                                             field("sweep_s", &ReferenceParams::sweep_s)};
};

struct ReferencePoint {
  float t_s = 0.0f;
  float r = 0.0f;
};

struct ReferenceTable {
  std::array<ReferencePoint, kMaxReferencePoints> points{};
  uint8_t count = 0;  // points in use; t_s strictly increasing
};

enum class ReferenceError : uint8_t {
  kOk = 0,
  kBadKind,        // kind byte not one of the six
  kNonFinite,      // a float is NaN or infinite
  kBadFrequency,   // sine/square frequency, chirp f0 or f1 <= 0 or at/above Nyquist
  kBadStart,       // start_s < 0
  kBadDuration,    // duration_s < 0 or the run would exceed 2^31 samples
  kBadTable,       // table kind with no points, points missing, or t_s not strictly increasing
  kBadSampleRate,  // the parameter set's sample rate is zero
  kBadDecimate,    // RUN_START decimate == 0
  kBadSweep,       // chirp sweep_s shorter than two samples or longer than 2^31 samples
};

const char* to_string(ReferenceError e);

ReferenceError validate(const ReferenceParams& p, const ReferenceTable& table, uint32_t sample_rate_hz);

// Per-sample reference on the device clock: value(k, table) is r at sample k, t = k / fs. The
// constructor (RUN_START) uses double; value() integer and float only. Sample k is before the start
// while k < start_s fs (exactly, in Q32.32 samples), and tau = (k - start_s fs) / fs.
class ReferenceGenerator {
 public:
  ReferenceGenerator() = default;
  // p valid for sample_rate_hz (validate()).
  ReferenceGenerator(const ReferenceParams& p, uint32_t sample_rate_hz);

  float value(uint32_t k, const ReferenceTable& table) const;

 private:
  ReferenceParams p_{};
  uint32_t sample_rate_hz_ = 1;
  SamplesQ32 start_q32_ = 0;
  SamplesQ32 sweep_q32_ = 1;  // chirp: one sweep
  SweepPhase phase_{};        // sine, square (f1 = f0), chirp
};

// r at t_s seconds since the start of the run: the generator's sample nearest to t_s * fs (the host's
// plot and checks; every log time is k / fs). p and table must be valid.
float reference_value(const ReferenceParams& p, const ReferenceTable& table, uint32_t sample_rate_hz, double t_s);

// Samples in a run of duration_s at sample_rate_hz: round(duration_s * fs), at least 1 for any
// positive duration; 0 when duration_s == 0 (the run has no end).
uint32_t reference_sample_count(const ReferenceParams& p, uint32_t sample_rate_hz);

}  // namespace sea::device
