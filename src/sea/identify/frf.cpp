#include "sea/identify/frf.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <unsupported/Eigen/FFT>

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

// One FFT engine per thread: Eigen's (kissfft) keeps its twiddles and factorization per length, so the Welch
// loop, one length and many segments, computes them once.
Eigen::FFT<double>& fft_engine() {
  thread_local Eigen::FFT<double> engine(Eigen::FFT<double>::impl_type(), Eigen::FFT<double>::HalfSpectrum);
  return engine;
}

// Windowed, mean-removed segment -> FFT bins 0..L/2. seg is scratch.
void segment_spectrum(const Eigen::VectorXd& x, Eigen::Index start, const Eigen::VectorXd& w, Eigen::VectorXd* seg,
                      Eigen::VectorXcd* spectrum) {
  const Eigen::Index n = w.size();
  const double mean = x.segment(start, n).mean();
  *seg = (x.segment(start, n).array() - mean) * w.array();
  fft_real(*seg, spectrum);
}

int segment_count(Eigen::Index n, int len, int step) { return n < len ? 0 : static_cast<int>((n - len) / step) + 1; }

}  // namespace

void fft_real(const Eigen::VectorXd& x, Eigen::VectorXcd* spectrum) {
  if (x.size() == 0) {
    spectrum->resize(0);
    return;
  }
  fft_engine().fwd(*spectrum, x);
}

int default_segment_length(Eigen::Index n) {
  int len = 16;
  while (2 * static_cast<Eigen::Index>(len) <= n / 8 && len < 16384) len *= 2;
  return len;
}

Eigen::VectorXd welch_psd(const Eigen::VectorXd& x, double sample_time_s, int segment_length, double overlap) {
  const int len = segment_length;
  const Eigen::VectorXd w = hann(len);
  const int step = std::max(1, static_cast<int>(std::lround(len * (1.0 - overlap))));
  const int segs = segment_count(x.size(), len, step);
  Eigen::VectorXd p = Eigen::VectorXd::Zero(len / 2 + 1);
  Eigen::VectorXd seg;
  Eigen::VectorXcd spectrum;
  for (int s = 0; s < segs; ++s) {
    segment_spectrum(x, static_cast<Eigen::Index>(s) * step, w, &seg, &spectrum);
    p += spectrum.cwiseAbs2();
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
  Eigen::VectorXd seg;
  Eigen::VectorXcd bu, by;
  for (int s = 0; s < segs; ++s) {
    const Eigen::Index start = static_cast<Eigen::Index>(s) * step;
    segment_spectrum(u, start, w, &seg, &bu);
    segment_spectrum(y, start, w, &seg, &by);
    // Whole-vector sums (Eigen vectorizes them; an element loop over std::complex spilled each value through
    // the stack and took as long as the FFTs).
    const auto uk = bu.segment(1, bins).array();
    const auto yk = by.segment(1, bins).array();
    suu.array() += uk.abs2();
    syy.array() += yk.abs2();
    syu.array() += uk.conjugate() * yk;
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
