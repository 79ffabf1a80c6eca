#include "float_plant.hpp"

#include <cmath>

namespace fw {
namespace {

// exp(M) of a 3x3 matrix by scaling and squaring of a 12-term Taylor series: for the augmented
// ZOH matrix [[A T, B T], [0, 0]] with |A T| < ~1 this is exact to double rounding.
void expm3(const double m[3][3], double out[3][3]) {
  double norm = 0;
  for (int i = 0; i < 3; ++i) {
    double row = 0;
    for (int j = 0; j < 3; ++j) row += std::fabs(m[i][j]);
    norm = row > norm ? row : norm;
  }
  int squarings = 0;
  double scale = 1;
  while (norm * scale > 0.5) {
    scale *= 0.5;
    ++squarings;
  }
  double a[3][3], term[3][3], sum[3][3];
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      a[i][j] = m[i][j] * scale;
      term[i][j] = i == j ? 1.0 : 0.0;
      sum[i][j] = term[i][j];
    }
  for (int k = 1; k <= 12; ++k) {
    double next[3][3];
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) {
        double s = 0;
        for (int l = 0; l < 3; ++l) s += term[i][l] * a[l][j];
        next[i][j] = s / k;
      }
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) {
        term[i][j] = next[i][j];
        sum[i][j] += next[i][j];
      }
  }
  for (int s = 0; s < squarings; ++s) {
    double sq[3][3];
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) {
        double v = 0;
        for (int l = 0; l < 3; ++l) v += sum[i][l] * sum[l][j];
        sq[i][j] = v;
      }
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) sum[i][j] = sq[i][j];
  }
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) out[i][j] = sum[i][j];
}

uint64_t splitmix64(uint64_t* x) {
  uint64_t z = (*x += 0x9E3779B97F4A7C15ULL);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

uint32_t samples_at(double t_s, uint32_t rate_hz) {
  // The first sample at or after t_s, within a nanosecond (the host's edge tolerance).
  const double k = std::ceil((t_s - 1e-9) * static_cast<double>(rate_hz));
  return k <= 0 ? 0u : static_cast<uint32_t>(k);
}

}  // namespace

FloatPlant::FloatPlant(const FloatPlantConfig& c)
    : c_(c),
      u_max_(static_cast<float>(c.u_max)),
      noise_std_(static_cast<float>(c.noise_std)),
      amplitude_(static_cast<float>(c.disturbance_amplitude)) {
  if (c.adc_bits > 0) {
    const double half = std::ldexp(1.0, c.adc_bits - 1);
    q_ = static_cast<float>(c.adc_range / (2.0 * half));
    inv_q_ = static_cast<float>(2.0 * half / c.adc_range);
    half_codes_ = static_cast<float>(half);
  }
  uint64_t x = c.seed;
  s0_ = splitmix64(&x);
  s1_ = splitmix64(&x);
  set_rate(1000);
}

void FloatPlant::set_rate(uint32_t rate_hz) {
  const double t = 1.0 / static_cast<double>(rate_hz);
  const double m[3][3] = {{0, t, 0}, {-c_.a0 * t, -c_.a1 * t, c_.b0 * t}, {0, 0, 0}};
  double e[3][3];
  expm3(m, e);
  ad00_ = static_cast<float>(e[0][0]);
  ad01_ = static_cast<float>(e[0][1]);
  ad10_ = static_cast<float>(e[1][0]);
  ad11_ = static_cast<float>(e[1][1]);
  bd0_ = static_cast<float>(e[0][2]);
  bd1_ = static_cast<float>(e[1][2]);
  d_start_k_ = samples_at(c_.disturbance_start_s, rate_hz);
  d_end_k_ =
      c_.disturbance_duration_s > 0 ? samples_at(c_.disturbance_start_s + c_.disturbance_duration_s, rate_hz) : 0u;
  const double hold = std::round(c_.disturbance_hold_s * static_cast<double>(rate_hz));
  d_hold_k_ = hold < 1 ? 1u : static_cast<uint32_t>(hold);
  d_cycles_per_sample_ = static_cast<float>(c_.disturbance_frequency_hz * t);
}

float FloatPlant::gaussian() {
  // Box-Muller on two 24-bit uniforms from xorshift128+; the second value is kept for the next call.
  if (have_spare_) {
    have_spare_ = false;
    return spare_;
  }
  auto next = [this] {
    uint64_t a = s0_;
    const uint64_t b = s1_;
    s0_ = b;
    a ^= a << 23;
    s1_ = a ^ b ^ (a >> 17) ^ (b >> 26);
    return static_cast<uint32_t>((s1_ + b) >> 40);  // 24 bits
  };
  const float u1 = (static_cast<float>(next()) + 1.0f) * (1.0f / 16777216.0f);  // (0, 1]
  const float u2 = static_cast<float>(next()) * (1.0f / 16777216.0f);
  const float r = std::sqrt(-2.0f * std::log(u1));
  const float a = 6.28318530718f * u2;
  spare_ = r * std::sin(a);
  have_spare_ = true;
  return r * std::cos(a);
}

float FloatPlant::sensor_reading() {
  float y = y_;
  if (noise_std_ > 0.0f) y += noise_std_ * gaussian();
  if (c_.adc_bits > 0) {
    // Round half away from zero as the host's std::round, by truncation after clamping (the FPU's
    // float-to-int conversion truncates; FPv4 has no round instruction, roundf is a library call).
    float code = y * inv_q_;
    if (code < -half_codes_) code = -half_codes_;
    if (code > half_codes_ - 1.0f) code = half_codes_ - 1.0f;
    y = static_cast<float>(static_cast<int32_t>(code + (code >= 0.0f ? 0.5f : -0.5f))) * q_;
  }
  return y;
}

float FloatPlant::measure() { return c_.one_sample_delay ? delayed_ : sensor_reading(); }

void FloatPlant::apply(float u) {
  u_ = std::isfinite(u) ? u : 0.0f;
  if (u_max_ > 0.0f && std::fabs(u_) > u_max_) u_ = std::copysign(u_max_, u_);
}

void FloatPlant::disturbance_on() {
  d_on_ = c_.disturbance_kind != DisturbanceKind::kNone;
  d_k_ = 0;
  d_phase_ = 0;
  d_held_ = 0;
}

void FloatPlant::disturbance_off() { d_on_ = false; }

float FloatPlant::disturbance_now() {
  if (!d_on_) return 0.0f;
  const uint32_t k = d_k_++;
  if (k < d_start_k_ || (d_end_k_ != 0 && k >= d_end_k_)) return 0.0f;
  switch (c_.disturbance_kind) {
    case DisturbanceKind::kNone: return 0.0f;
    case DisturbanceKind::kStep: return amplitude_;
    case DisturbanceKind::kSine: {
      // Phase in cycles accumulated in float and kept in [0, 1): the disturbance is not THE
      // reference signal, a drift of ~1e-3 cycle over a minute does not matter here.
      const float s = std::sin(6.28318530718f * d_phase_);
      d_phase_ += d_cycles_per_sample_;
      d_phase_ -= std::floor(d_phase_);
      return amplitude_ * s;
    }
    case DisturbanceKind::kRandom:
      if ((k - d_start_k_) % d_hold_k_ == 0) d_held_ = gaussian();
      return amplitude_ * d_held_;
  }
  return 0.0f;
}

void FloatPlant::advance() {
  if (c_.one_sample_delay) delayed_ = sensor_reading();
  const float w = u_ + disturbance_now();
  const float y = ad00_ * y_ + ad01_ * v_ + bd0_ * w;
  const float v = ad10_ * y_ + ad11_ * v_ + bd1_ * w;
  y_ = y;
  v_ = v;
}

}  // namespace fw
