#include "sea/device/chirp.hpp"

#include <cmath>

namespace sea::device {
namespace {

constexpr float kTwoPi = 6.28318530717958647692f;
constexpr float kPi = 3.14159265358979323846f;
// Keeps the sample index and t_us (microseconds) far from 32-bit overflow trouble in the
// arithmetic.
constexpr double kMaxSamples = 2147483647.0;

double total_time_s(const ChirpParams& p) {
  return static_cast<double>(p.settle_s) + static_cast<double>(p.repeat) * static_cast<double>(p.duration_s);
}

// Raised-cosine window: 0 at the ends of the sweep, 1 in between (1 everywhere when fade_s == 0).
float fade_weight(const ChirpParams& p, float tau_s) {
  if (p.fade_s <= 0.0f) return 1.0f;
  const float from_end = p.duration_s - tau_s;
  const float edge = tau_s < from_end ? tau_s : from_end;
  if (edge >= p.fade_s) return 1.0f;
  if (edge <= 0.0f) return 0.0f;
  return 0.5f * (1.0f - std::cos(kPi * edge / p.fade_s));
}

// floor(x e / 2^32) for a signed 64-bit x and a 32-bit fraction e, from two 32 x 32-bit products (no
// 128-bit arithmetic on a 32-bit core). x = hi 2^32 + lo with 0 <= lo < 2^32.
int64_t mul_q32(int64_t x, uint32_t e) {
  const int64_t hi = x >> 32;  // arithmetic shift
  const uint64_t lo = static_cast<uint64_t>(x) & 0xFFFFFFFFu;
  return hi * static_cast<int64_t>(e) + static_cast<int64_t>((lo * e) >> 32);
}

// floor(x e / 2^32) for an unsigned 64-bit x, modulo 2^64.
uint64_t mul_q32(uint64_t x, uint32_t e) { return (x >> 32) * e + (((x & 0xFFFFFFFFu) * e) >> 32); }

}  // namespace

SamplesQ32 to_samples_q32(double seconds, uint32_t sample_rate_hz) {
  const double x = seconds * static_cast<double>(sample_rate_hz) * 0x1p32;
  if (!(x > 0.0)) return 0;
  if (x >= 0x1p64) return ~SamplesQ32{0};
  return static_cast<SamplesQ32>(std::nearbyint(x));
}

float to_seconds(SamplesQ32 w, uint32_t sample_rate_hz) {
  const float whole = static_cast<float>(static_cast<uint32_t>(w >> 32));
  const float part = static_cast<float>(static_cast<uint32_t>(w)) * 0x1p-32f;
  return (whole + part) / static_cast<float>(sample_rate_hz);
}

SweepPhase::SweepPhase(float f0_hz, float f1_hz, float sweep_s, uint32_t sample_rate_hz) {
  const double fs = static_cast<double>(sample_rate_hz);
  const double f0 = static_cast<double>(f0_hz);
  const double a = f0 / fs;
  const double b = (static_cast<double>(f1_hz) - f0) / (2.0 * static_cast<double>(sweep_s) * fs * fs);
  // |a| < 1/2 below Nyquist; |b| < 1/2 is the caller's contract (a sweep of at least two samples).
  a_q64_ = std::fabs(a) < 0.5 ? static_cast<uint64_t>(static_cast<int64_t>(a * 0x1p64)) : 0;
  // b in Q0.96: b_q64_ = floor(b 2^64) and b_low_ its next 32 bits (b m^2 has up to 2^64 m^2, so 2^-64
  // alone would cost 2^-64 m^2 cycles: 0.25 at 2^31 samples; both parts are exact from b's double).
  const double b_scaled = std::fabs(b) < 0.5 ? b * 0x1p64 : 0.0;
  double b_floor = std::floor(b_scaled);
  double low = (b_scaled - b_floor) * 0x1p32;
  if (low >= 0x1p32) {
    // A tiny negative b (within an ulp below a whole Q0.64 step) rounds its fraction up to a whole step: carry it
    // (found by tests/fuzz/device_receive: the conversion of 2^32 to uint32_t was undefined behaviour).
    b_floor += 1.0;
    low = 0.0;
  }
  b_q64_ = static_cast<int64_t>(b_floor);
  b_low_ = static_cast<uint32_t>(low);
}

uint64_t SweepPhase::cycles_q64(SamplesQ32 w) const {
  // w = m + e 2^-32: a w + b w^2 = a m + a e + b m^2 + 2 b m e + b e^2, each term modulo one cycle.
  const uint64_t m = w >> 32;
  const auto e = static_cast<uint32_t>(w);
  const auto b = static_cast<uint64_t>(b_q64_);
  const int64_t be = mul_q32(b_q64_, e);  // b e, Q0.64
  const uint64_t m2 = m * m;              // exact: m < 2^32
  return a_q64_ * m + mul_q32(a_q64_, e) + b * m2 + mul_q32(m2, b_low_) + static_cast<uint64_t>(be) * (2u * m) +
         static_cast<uint64_t>(mul_q32(be, e));
}

float SweepPhase::sine(SamplesQ32 w) const {
  // The top 32 bits of the fraction, rounded to float in [0, 1] (1 only within 2^-25 of a whole cycle).
  const float cycles = static_cast<float>(static_cast<uint32_t>(cycles_q64(w) >> 32)) * 0x1p-32f;
  return std::sin(kTwoPi * cycles);
}

ChirpError validate(const ChirpParams& p) {
  const float floats[] = {p.f0_hz, p.f1_hz, p.duration_s, p.amplitude, p.offset, p.fade_s, p.settle_s};
  for (const float v : floats) {
    if (!std::isfinite(v)) return ChirpError::kNonFinite;
  }
  if (p.sample_rate_hz == 0) return ChirpError::kBadSampleRate;
  const double nyquist_hz = 0.5 * static_cast<double>(p.sample_rate_hz);
  if (p.f0_hz < 0.0f || p.f1_hz < 0.0f || static_cast<double>(p.f0_hz) >= nyquist_hz ||
      static_cast<double>(p.f1_hz) >= nyquist_hz) {
    return ChirpError::kBadFrequency;
  }
  if (!(p.duration_s > 0.0f) || static_cast<double>(p.duration_s) * static_cast<double>(p.sample_rate_hz) < 2.0) {
    return ChirpError::kBadDuration;
  }
  if (p.amplitude < 0.0f) return ChirpError::kBadAmplitude;
  if (p.fade_s < 0.0f || 2.0f * p.fade_s > p.duration_s) return ChirpError::kBadFade;
  if (p.settle_s < 0.0f) return ChirpError::kBadSettle;
  if (p.decimate == 0) return ChirpError::kBadDecimate;
  if (p.repeat == 0) return ChirpError::kBadRepeat;
  if (total_time_s(p) * static_cast<double>(p.sample_rate_hz) > kMaxSamples) return ChirpError::kTooLong;
  return ChirpError::kOk;
}

float chirp_value(const ChirpParams& p, double t_s) {
  const double k = std::nearbyint(t_s * static_cast<double>(p.sample_rate_hz));
  const double last = 4294967295.0;
  return ChirpGenerator(p).value(!(k > 0.0) ? 0u : k >= last ? ~uint32_t{0} : static_cast<uint32_t>(k));
}

uint32_t chirp_sample_count(const ChirpParams& p) {
  return static_cast<uint32_t>(std::llround(total_time_s(p) * static_cast<double>(p.sample_rate_hz)));
}

ChirpGenerator::ChirpGenerator(const ChirpParams& p)
    : p_(p),
      count_(chirp_sample_count(p)),
      settle_q32_(to_samples_q32(static_cast<double>(p.settle_s), p.sample_rate_hz)),
      sweep_q32_(to_samples_q32(static_cast<double>(p.duration_s), p.sample_rate_hz)),
      phase_(p.f0_hz, p.f1_hz, p.duration_s, p.sample_rate_hz) {
  if (sweep_q32_ == 0) sweep_q32_ = 1;  // only for an invalid p: keeps value() defined
}

float ChirpGenerator::value(uint32_t k) const {
  const SamplesQ32 kq = SamplesQ32{k} << 32;
  if (kq < settle_q32_) return p_.offset;
  SamplesQ32 w = kq - settle_q32_;  // Q32.32 samples since the first sweep began
  if (w >= sweep_q32_) {
    const uint64_t sweep = w / sweep_q32_;  // an integer division (libgcc), in the later sweeps only
    if (sweep >= p_.repeat) return p_.offset;
    w -= sweep * sweep_q32_;
  }
  const float tau_s = to_seconds(w, p_.sample_rate_hz);
  return p_.offset + fade_weight(p_, tau_s) * p_.amplitude * phase_.sine(w);
}

}  // namespace sea::device
