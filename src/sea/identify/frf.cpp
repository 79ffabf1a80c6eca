#include "sea/identify/frf.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace sea::identify {
namespace {

bool is_power_of_two(int n) { return n > 0 && (n & (n - 1)) == 0; }

Eigen::VectorXd hann(int n) {
  // Periodic Hann (the DFT-even form used for spectral averaging): w_k = 0.5 (1 - cos(2 pi k / n)).
  Eigen::VectorXd w(n);
  for (int k = 0; k < n; ++k) {
    w(k) = 0.5 * (1.0 - std::cos(2.0 * std::numbers::pi * static_cast<double>(k) / static_cast<double>(n)));
  }
  return w;
}

// Windowed, mean-removed segment -> FFT bins 0..L/2.
void segment_spectrum(const Eigen::VectorXd& x, Eigen::Index start, const Eigen::VectorXd& w,
                      std::vector<std::complex<double>>* buf) {
  const Eigen::Index n = w.size();
  const double mean = x.segment(start, n).mean();
  buf->assign(static_cast<std::size_t>(n), {0.0, 0.0});
  for (Eigen::Index k = 0; k < n; ++k) {
    (*buf)[static_cast<std::size_t>(k)] = {(x(start + k) - mean) * w(k), 0.0};
  }
  fft_radix2(buf);
}

int segment_count(Eigen::Index n, int len, int step) { return n < len ? 0 : static_cast<int>((n - len) / step) + 1; }

}  // namespace

void fft_radix2(std::vector<std::complex<double>>* a) {
  auto& v = *a;
  const std::size_t n = v.size();
  for (std::size_t i = 1, j = 0; i < n; ++i) {
    std::size_t bit = n >> 1;
    for (; j & bit; bit >>= 1) j ^= bit;
    j ^= bit;
    if (i < j) std::swap(v[i], v[j]);
  }
  // Twiddles from one table (computed directly, no accumulated rotation error), and the butterflies in
  // real arithmetic: std::complex's operator* checks for inf/NaN through a library call (C99 Annex G)
  // unless -ffast-math, which made the Welch FRF of 60 000 samples five times slower.
  // The Welch loop calls this for every segment at one size, so the table is kept per thread.
  thread_local std::vector<double> wr, wi;
  if (wr.size() != n / 2) {
    wr.resize(n / 2);
    wi.resize(n / 2);
    for (std::size_t k = 0; k < n / 2; ++k) {
      const double angle = -2.0 * std::numbers::pi * static_cast<double>(k) / static_cast<double>(n);
      wr[k] = std::cos(angle);
      wi[k] = std::sin(angle);
    }
  }
  double* d = reinterpret_cast<double*>(v.data());  // std::complex<double> is layout-compatible with double[2]
  for (std::size_t len = 2; len <= n; len <<= 1) {
    const std::size_t half = len / 2;
    const std::size_t stride = n / len;
    for (std::size_t i = 0; i < n; i += len) {
      for (std::size_t k = 0; k < half; ++k) {
        const double c = wr[k * stride], s = wi[k * stride];
        double* e = d + 2 * (i + k);
        double* o = d + 2 * (i + k + half);
        const double tr = o[0] * c - o[1] * s;
        const double ti = o[0] * s + o[1] * c;
        o[0] = e[0] - tr;
        o[1] = e[1] - ti;
        e[0] += tr;
        e[1] += ti;
      }
    }
  }
}

int default_segment_length(Eigen::Index n) {
  int len = 16;
  while (len * 2 <= n / 8 && len < 16384) len *= 2;
  return len;
}

Eigen::VectorXd welch_psd(const Eigen::VectorXd& x, double sample_time_s, int segment_length, double overlap) {
  const int len = segment_length;
  const Eigen::VectorXd w = hann(len);
  const int step = std::max(1, static_cast<int>(std::lround(len * (1.0 - overlap))));
  const int segs = segment_count(x.size(), len, step);
  Eigen::VectorXd p = Eigen::VectorXd::Zero(len / 2 + 1);
  std::vector<std::complex<double>> buf;
  for (int s = 0; s < segs; ++s) {
    segment_spectrum(x, static_cast<Eigen::Index>(s) * step, w, &buf);
    for (int k = 0; k <= len / 2; ++k) p(k) += std::norm(buf[static_cast<std::size_t>(k)]);
  }
  // Scale to a one-sided density: 2 / (fs sum w^2) per segment, averaged.
  const double scale = 2.0 * sample_time_s / (w.squaredNorm() * std::max(1, segs));
  p *= scale;
  p(0) *= 0.5;
  p(len / 2) *= 0.5;
  return p;
}

Result<FrequencyResponseEstimate> estimate_frf(const Eigen::VectorXd& u, const Eigen::VectorXd& y, double sample_time_s,
                                               const FrfOptions& options) {
  if (u.size() != y.size()) {
    return fail(ErrorCode::kBadData,
                "frf: u has " + std::to_string(u.size()) + " samples, y " + std::to_string(y.size()));
  }
  if (!(sample_time_s > 0.0)) return fail(ErrorCode::kBadData, "frf: sample_time_s must be > 0");
  if (options.overlap < 0.0 || options.overlap > 0.9) {
    return fail(ErrorCode::kInvalidOptions, "frf: overlap must be in [0, 0.9]");
  }
  const int len = options.segment_length == 0 ? default_segment_length(u.size()) : options.segment_length;
  if (!is_power_of_two(len) || len < 16) {
    return fail(ErrorCode::kInvalidOptions,
                "frf: segment length " + std::to_string(len) + " is not a power of two >= 16");
  }
  const int step = std::max(1, static_cast<int>(std::lround(len * (1.0 - options.overlap))));
  const int segs = segment_count(u.size(), len, step);
  if (segs < 2) {
    return fail(ErrorCode::kTooFewSamples,
                "frf: " + std::to_string(u.size()) + " samples give fewer than 2 segments of " + std::to_string(len));
  }
  const Eigen::VectorXd w = hann(len);
  const int bins = len / 2;
  Eigen::VectorXd suu = Eigen::VectorXd::Zero(bins);
  Eigen::VectorXd syy = Eigen::VectorXd::Zero(bins);
  Eigen::VectorXcd syu = Eigen::VectorXcd::Zero(bins);
  std::vector<std::complex<double>> bu, by;
  for (int s = 0; s < segs; ++s) {
    const Eigen::Index start = static_cast<Eigen::Index>(s) * step;
    segment_spectrum(u, start, w, &bu);
    segment_spectrum(y, start, w, &by);
    for (int k = 1; k <= bins; ++k) {
      const auto& uk = bu[static_cast<std::size_t>(k)];
      const auto& yk = by[static_cast<std::size_t>(k)];
      suu(k - 1) += std::norm(uk);
      syy(k - 1) += std::norm(yk);
      syu(k - 1) += std::complex<double>(uk.real() * yk.real() + uk.imag() * yk.imag(),
                                         uk.real() * yk.imag() - uk.imag() * yk.real());  // conj(u) y
    }
  }
  FrequencyResponseEstimate out;
  out.segment_length = len;
  out.segments = segs;
  out.f_hz.resize(bins);
  out.h.resize(bins);
  out.coherence.resize(bins);
  const double fs = 1.0 / sample_time_s;
  for (int k = 0; k < bins; ++k) {
    out.f_hz(k) = static_cast<double>(k + 1) * fs / static_cast<double>(len);
    const double denom = suu(k) * syy(k);
    out.h(k) = suu(k) > 0.0 ? syu(k) / suu(k) : std::complex<double>(0.0, 0.0);
    out.coherence(k) = denom > 0.0 ? std::min(1.0, std::norm(syu(k)) / denom) : 0.0;
  }
  const double scale = 2.0 * sample_time_s / (w.squaredNorm() * segs);
  out.suu = suu * scale;
  out.syy = syy * scale;
  out.suu(bins - 1) *= 0.5;  // the Nyquist bin is not doubled in a one-sided density
  out.syy(bins - 1) *= 0.5;
  return out;
}

}  // namespace sea::identify
