#include "sea/device/reference.hpp"

#include <cmath>

namespace sea::device {
namespace {

constexpr double kMaxSamples = 2147483647.0;

bool below_nyquist(float f_hz, uint32_t sample_rate_hz) {
  return f_hz > 0.0f && static_cast<double>(f_hz) < 0.5 * static_cast<double>(sample_rate_hz);
}

float table_value(const ReferenceTable& table, float tau_s) {
  const uint8_t n = table.count;
  if (tau_s <= table.points[0].t_s) return table.points[0].r;
  for (uint8_t i = 1; i < n; ++i) {
    const ReferencePoint& b = table.points[i];
    if (tau_s <= b.t_s) {
      const ReferencePoint& a = table.points[i - 1];
      const float w = (tau_s - a.t_s) / (b.t_s - a.t_s);
      return a.r + w * (b.r - a.r);
    }
  }
  return table.points[n - 1].r;
}

}  // namespace

ReferenceError validate(const ReferenceParams& p, const ReferenceTable& table, uint32_t sample_rate_hz) {
  if (static_cast<uint8_t>(p.kind) > static_cast<uint8_t>(ReferenceKind::kChirp)) {
    return ReferenceError::kBadKind;
  }
  const float floats[] = {p.amplitude,  p.frequency_hz,     p.start_s, p.offset,
                          p.duration_s, p.frequency_end_hz, p.sweep_s};
  for (const float v : floats) {
    if (!std::isfinite(v)) return ReferenceError::kNonFinite;
  }
  if (sample_rate_hz == 0) return ReferenceError::kBadSampleRate;
  if (p.kind == ReferenceKind::kSine || p.kind == ReferenceKind::kSquare) {
    if (!below_nyquist(p.frequency_hz, sample_rate_hz)) return ReferenceError::kBadFrequency;
  }
  if (p.kind == ReferenceKind::kChirp) {
    if (!below_nyquist(p.frequency_hz, sample_rate_hz) || !below_nyquist(p.frequency_end_hz, sample_rate_hz)) {
      return ReferenceError::kBadFrequency;
    }
    const double sweep_samples = static_cast<double>(p.sweep_s) * static_cast<double>(sample_rate_hz);
    if (!(sweep_samples >= 2.0) || sweep_samples > kMaxSamples) return ReferenceError::kBadSweep;
  }
  if (p.start_s < 0.0f) return ReferenceError::kBadStart;
  if (p.duration_s < 0.0f || static_cast<double>(p.duration_s) * static_cast<double>(sample_rate_hz) > kMaxSamples) {
    return ReferenceError::kBadDuration;
  }
  if (p.kind == ReferenceKind::kTable) {
    if (table.count == 0 || table.count > kMaxReferencePoints) return ReferenceError::kBadTable;
    for (uint8_t i = 0; i < table.count; ++i) {
      const ReferencePoint& q = table.points[i];
      if (!std::isfinite(q.t_s) || !std::isfinite(q.r)) return ReferenceError::kNonFinite;
      if (i > 0 && !(q.t_s > table.points[i - 1].t_s)) return ReferenceError::kBadTable;
    }
  }
  return ReferenceError::kOk;
}

ReferenceGenerator::ReferenceGenerator(const ReferenceParams& p, uint32_t sample_rate_hz)
    : p_(p),
      sample_rate_hz_(sample_rate_hz == 0 ? 1 : sample_rate_hz),
      start_q32_(to_samples_q32(static_cast<double>(p.start_s), sample_rate_hz_)) {
  if (p.kind == ReferenceKind::kChirp) {
    sweep_q32_ = to_samples_q32(static_cast<double>(p.sweep_s), sample_rate_hz_);
    if (sweep_q32_ == 0) sweep_q32_ = 1;  // only for an invalid p: keeps value() defined
    phase_ = SweepPhase(p.frequency_hz, p.frequency_end_hz, p.sweep_s, sample_rate_hz_);
  } else if (p.kind == ReferenceKind::kSine || p.kind == ReferenceKind::kSquare) {
    phase_ = SweepPhase(p.frequency_hz, p.frequency_hz, 1.0f, sample_rate_hz_);  // f1 = f0: a sine
  }
}

float ReferenceGenerator::value(uint32_t k, const ReferenceTable& table) const {
  const SamplesQ32 kq = SamplesQ32{k} << 32;
  if (kq < start_q32_) return p_.offset;
  const SamplesQ32 w = kq - start_q32_;  // tau in Q32.32 samples
  switch (p_.kind) {
    case ReferenceKind::kZero: return p_.offset;
    case ReferenceKind::kStep: return p_.offset + p_.amplitude;
    case ReferenceKind::kSine: return p_.offset + p_.amplitude * phase_.sine(w);
    case ReferenceKind::kSquare:
      return phase_.cycles_q64(w) < (uint64_t{1} << 63) ? p_.offset + p_.amplitude : p_.offset - p_.amplitude;
    case ReferenceKind::kTable: return p_.offset + table_value(table, to_seconds(w, sample_rate_hz_));
    case ReferenceKind::kChirp:
      // The sweep repeats: its position is tau modulo T (an integer division, libgcc's, once a sweep is done).
      return p_.offset + p_.amplitude * phase_.sine(w < sweep_q32_ ? w : w % sweep_q32_);
  }
  return p_.offset;
}

float reference_value(const ReferenceParams& p, const ReferenceTable& table, uint32_t sample_rate_hz, double t_s) {
  const double k = std::nearbyint(t_s * static_cast<double>(sample_rate_hz));
  const double last = 4294967295.0;
  return ReferenceGenerator(p, sample_rate_hz)
      .value(!(k > 0.0)  ? 0u
             : k >= last ? ~uint32_t{0}
                         : static_cast<uint32_t>(k),
             table);
}

uint32_t reference_sample_count(const ReferenceParams& p, uint32_t sample_rate_hz) {
  if (!(p.duration_s > 0.0f)) return 0;
  const long long n = std::llround(static_cast<double>(p.duration_s) * static_cast<double>(sample_rate_hz));
  // A positive duration shorter than half a sample is one sample, not "until STOP".
  return n < 1 ? 1u : static_cast<uint32_t>(n);
}

}  // namespace sea::device
