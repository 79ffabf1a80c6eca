#include "sea/identify/preprocess.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <utility>
#include <vector>

#include "sea/base/format.hpp"
#include "sea/identify/frf.hpp"

namespace sea::identify {
namespace {

// A single sine leaves ~all of its power in the main lobe of the Hann window. A chirp or noise spreads it:
// a 60 s 0.1-20 Hz chirp puts well under 5 % in any main lobe, a 1 s chirp over 1-15 Hz under 40 %.
constexpr double kSingleFrequencyFraction = 0.9;
// A second spectral line counts when its main lobe holds this share of the power and its mean bin stands this far
// above the median bin (the broadband floor). 1e-3: the quantization harmonics of a 12-bit ADC reading a sine are
// near 1e-7 and a Hann sidelobe 6 bins out below 1e-5, while the 3rd harmonic of a square wave holds 9 % and the
// harmonics of a trajectory of bang-bang strokes a few 1e-3 (tests/identify/preprocess_test.cpp). 100 (20 dB): the
// largest 5-bin lobe of white noise over 32768 bins is below 5 times the median.
constexpr double kLineFraction = 1e-3;
constexpr double kLineAboveFloor = 100.0;

// The largest magnitude a sample may have. The fit squares samples and sums the squares over the record
// (1e150^2 = 1e300 leaves room for 1e8 samples below DBL_MAX = 1.8e308); a value beyond it is no measurement
// but a corrupt sample, and would end in an overflow reported as a fit that "does not excite" the model.
constexpr double kMaxSampleMagnitude = 1e150;

// A sample this many times farther from the median than any other sample of its signal is an isolated
// corrupt value (a bit flip in an exponent, a sentinel such as 9.9e37 from a logger): a continuous signal's
// largest and second-largest excursions are neighbours, a real actuator has no 120 dB jump in one sample.
constexpr double kIsolatedSampleRatio = 1e6;

// "log.csv line 57" or "log.csv sample 55".
std::string at(const Signals& s, std::size_t i) {
  std::string prefix = s.source.empty() ? std::string("data") : s.source;
  if (i < s.lines.size()) return prefix + " line " + std::to_string(s.lines[i]);
  return prefix + " sample " + std::to_string(i);
}

// The index of a sample of `x` that stands alone (kIsolatedSampleRatio), or -1.
Eigen::Index isolated_sample(const Eigen::VectorXd& x) {
  if (x.size() < 3) return -1;
  std::vector<double> sorted(x.data(), x.data() + x.size());
  const auto mid = sorted.begin() + static_cast<std::ptrdiff_t>(sorted.size() / 2);
  std::nth_element(sorted.begin(), mid, sorted.end());
  const double median = *mid;
  Eigen::Index worst = -1;
  double largest = 0.0;
  double second = 0.0;
  for (Eigen::Index k = 0; k < x.size(); ++k) {
    const double d = std::abs(x(k) - median);
    if (d > largest) {
      second = largest;
      largest = d;
      worst = k;
    } else if (d > second) {
      second = d;
    }
  }
  // second == 0: every other sample at the median, a constant signal with one step (judged elsewhere).
  return second > 0.0 && largest > kIsolatedSampleRatio * second ? worst : -1;
}

}  // namespace

Eigen::Index rest_samples(const Eigen::VectorXd& u) {
  Eigen::Index rest = 1;
  while (rest < u.size() && u(rest) == u(0)) ++rest;
  return std::min<Eigen::Index>(rest, u.size());
}

const char* offset_name(OffsetRemoval offset) {
  switch (offset) {
    case OffsetRemoval::kEstimate: return "estimate";
    case OffsetRemoval::kMean: return "mean";
    case OffsetRemoval::kInitial: return "initial";
    case OffsetRemoval::kNone: return "none";
  }
  return "none";
}

std::optional<std::string> PreprocessOptions::validate() const {
  if (!std::isfinite(trim_s) || trim_s < 0.0) return "trim: must be >= 0 s, got " + strf("%.9g", trim_s);
  if (!(time_tolerance > 0.0 && time_tolerance < 0.5)) {
    return "time tolerance: must be in (0, 0.5), got " + strf("%.9g", time_tolerance);
  }
  if (min_samples < 16) return "min samples: must be >= 16, got " + std::to_string(min_samples);
  return std::nullopt;
}

Excitation excitation(const Eigen::VectorXd& u, double sample_time_s) {
  Excitation e;
  if (u.size() < 32) return e;
  // One Hann-windowed periodogram of the whole record, zero padded to a power of two: the finest
  // resolution the data allows (fs / N), so a chirp spreads over many bins even in a short record while
  // a sine stays in the window's main lobe. Welch averaging would trade that resolution for variance,
  // which a share-of-power test does not need. The padding keeps the FFT O(N log N) whatever the log's length
  // (a prime length costs O(N^2), see fft_real()).
  std::size_t len = 1;
  while (len < static_cast<std::size_t>(u.size())) len <<= 1;
  const double mean = u.mean();
  Eigen::VectorXd windowed = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(len));
  const double n = static_cast<double>(u.size());
  for (Eigen::Index k = 0; k < u.size(); ++k) {
    const double w = 0.5 * (1.0 - std::cos(2.0 * std::numbers::pi * static_cast<double>(k) / n));
    windowed(k) = (u(k) - mean) * w;
  }
  Eigen::VectorXcd spectrum;
  fft_real(windowed, &spectrum);
  // Bin 0 (DC) is left out; bins 1..len/2.
  const Eigen::Index bins = static_cast<Eigen::Index>(len / 2);
  const Eigen::VectorXd ac = spectrum.tail(bins).cwiseAbs2();
  const double total = ac.sum();
  if (!(total > 0.0)) return e;
  const double df = 1.0 / (sample_time_s * static_cast<double>(len));
  // The Hann main lobe is +-2 bins of fs / N wide; zero padding to len >= N widens it in bins by len / N.
  const Eigen::Index lobe = static_cast<Eigen::Index>(std::ceil(2.0 * static_cast<double>(len) / n)) + 1;
  Eigen::Index peak = 0;
  ac.maxCoeff(&peak);
  const Eigen::Index lo = std::max<Eigen::Index>(0, peak - lobe);
  const Eigen::Index hi = std::min<Eigen::Index>(ac.size() - 1, peak + lobe);
  e.peak_fraction = ac.segment(lo, hi - lo + 1).sum() / total;
  e.peak_hz = static_cast<double>(peak + 1) * df;
  e.peak_cycles = e.peak_hz * n * sample_time_s;
  e.lines = 1;
  {
    // The other lines: the strongest bin outside the lines found so far (and their sidelobes, +-6 bins of fs / N),
    // while its main lobe holds kLineFraction and stands kLineAboveFloor above the median bin.
    std::vector<double> sorted(ac.data(), ac.data() + ac.size());
    const auto mid = sorted.begin() + static_cast<std::ptrdiff_t>(sorted.size() / 2);
    std::nth_element(sorted.begin(), mid, sorted.end());
    const double floor = *mid;
    const Eigen::Index guard = static_cast<Eigen::Index>(std::ceil(6.0 * static_cast<double>(len) / n)) + lobe;
    Eigen::VectorXd masked = ac;
    auto mask = [&](Eigen::Index c) {
      const Eigen::Index a = std::max<Eigen::Index>(0, c - guard);
      const Eigen::Index b = std::min<Eigen::Index>(masked.size() - 1, c + guard);
      masked.segment(a, b - a + 1).setConstant(-1.0);
    };
    mask(peak);
    while (e.lines < kMaxExcitationLines) {
      Eigen::Index c = 0;
      if (!(masked.maxCoeff(&c) > 0.0)) break;
      const Eigen::Index a = std::max<Eigen::Index>(0, c - lobe);
      const Eigen::Index b = std::min<Eigen::Index>(ac.size() - 1, c + lobe);
      const double power = ac.segment(a, b - a + 1).sum();
      if (power < kLineFraction * total || power / static_cast<double>(b - a + 1) < kLineAboveFloor * floor) break;
      if (e.lines == 1) {
        e.second_line_hz = static_cast<double>(c + 1) * df;
        e.second_fraction = power / total;
      }
      ++e.lines;
      mask(c);
    }
  }
  double cum = 0.0;
  bool have_lo = false;
  for (Eigen::Index k = 0; k < ac.size(); ++k) {
    cum += ac(k);
    if (!have_lo && cum >= 0.05 * total) {
      e.band_lo_hz = static_cast<double>(k + 1) * df;
      have_lo = true;
    }
    if (cum >= 0.95 * total) {
      e.band_hi_hz = static_cast<double>(k + 1) * df;
      break;
    }
  }
  return e;
}

bool Excitation::single_frequency() const {
  return peak_fraction > kSingleFrequencyFraction && lines <= 1 && peak_cycles >= 2.5;
}

std::optional<std::string> single_frequency_refusal(const Eigen::VectorXd& x, double sample_time_s,
                                                    const std::string& where, const char* what, Excitation* e) {
  *e = excitation(x, sample_time_s);
  if (!e->single_frequency()) return std::nullopt;
  return where + ": " + what + " has " + strf("%.9g", std::round(100.0 * e->peak_fraction)) + " % of its power near " +
         strf("%.9g", e->peak_hz) +
         " Hz and no other spectral line; a single frequency cannot identify a transfer function (use a chirp, "
         "noise, or a periodic signal with harmonics such as a square wave)";
}

Result<PreprocessResult> preprocess(const Signals& s, const PreprocessOptions& options) {
  if (auto bad = options.validate()) return fail(ErrorCode::kInvalidOptions, *bad);
  const std::string src = s.source.empty() ? std::string("data") : s.source;
  const std::size_t n = s.t.size();
  if (s.u.size() != n || s.y.size() != n || (!s.seq.empty() && s.seq.size() != n) ||
      (!s.r.empty() && s.r.size() != n)) {
    return fail(ErrorCode::kBadData, src + ": t, u, y (and seq, r) must have the same length; got " +
                                         std::to_string(n) + ", " + std::to_string(s.u.size()) + ", " +
                                         std::to_string(s.y.size()));
  }
  if (n < 2) {
    return fail(ErrorCode::kTooFewSamples, (n == 1 ? at(s, 0) : src) + ": the log ends after " + std::to_string(n) +
                                               " samples; at least " + std::to_string(options.min_samples) +
                                               " are needed");
  }
  for (std::size_t i = 0; i < n; ++i) {
    const double vals[] = {s.t[i], s.u[i], s.y[i], s.r.empty() ? 0.0 : s.r[i]};
    const char* names[] = {"t", "u", "y", "r"};
    for (int c = 0; c < 4; ++c) {
      if (!std::isfinite(vals[c])) {
        return fail(ErrorCode::kBadData, at(s, i) + ": " + names[c] + " is not a finite number");
      }
      if (std::abs(vals[c]) > kMaxSampleMagnitude) {
        return fail(ErrorCode::kBadData, at(s, i) + ": " + names[c] + " = " + strf("%.9g", vals[c]) +
                                             " is too large to be a sample (|value| above " +
                                             strf("%.0g", kMaxSampleMagnitude) +
                                             " would overflow the fit); a corrupt value? fix or trim the log");
      }
    }
  }
  // 1. Time strictly increasing.
  for (std::size_t i = 1; i < n; ++i) {
    if (!(s.t[i] > s.t[i - 1])) {
      return fail(ErrorCode::kBadData, at(s, i) + ": time " + (s.t[i] == s.t[i - 1] ? "repeats" : "goes backwards") +
                                           " (t = " + strf("%.9g", s.t[i]) + " after " + strf("%.9g", s.t[i - 1]) +
                                           ")");
    }
  }
  // 2. Sequence gaps before uniformity: a lost sample also breaks uniform time, and "3 samples lost" says
  // more than "time step 4 ms".
  if (!s.seq.empty()) {
    const double step = s.seq[1] - s.seq[0];
    if (!(step >= 1.0)) {
      return fail(ErrorCode::kBadData, at(s, 1) + ": seq does not increase (" + strf("%.9g", s.seq[1]) + " after " +
                                           strf("%.9g", s.seq[0]) + ")");
    }
    for (std::size_t i = 1; i < n; ++i) {
      const double d = s.seq[i] - s.seq[i - 1];
      if (d != step) {
        if (d > step) {
          return fail(ErrorCode::kBadData, at(s, i) + ": sequence gap, seq jumps from " + strf("%.9g", s.seq[i - 1]) +
                                               " to " + strf("%.9g", s.seq[i]) + " (" + strf("%.9g", d / step - 1.0) +
                                               " samples lost)");
        }
        return fail(ErrorCode::kBadData, at(s, i) + ": seq out of order (" + strf("%.9g", s.seq[i]) + " after " +
                                             strf("%.9g", s.seq[i - 1]) + ")");
      }
    }
  }
  // 3. Uniform time.
  const double dt = (s.t[n - 1] - s.t[0]) / static_cast<double>(n - 1);
  for (std::size_t i = 1; i < n; ++i) {
    const double step = s.t[i] - s.t[i - 1];
    if (std::abs(step - dt) > options.time_tolerance * dt) {
      return fail(ErrorCode::kBadData, at(s, i) + ": non-uniform time step " + strf("%.9g", step) + " s (mean step " +
                                           strf("%.9g", dt) + " s, tolerance " +
                                           strf("%.9g", 100.0 * options.time_tolerance) + " %)");
    }
  }
  // 4. Trim, then enough samples.
  std::size_t first = 0;
  while (first < n && s.t[first] - s.t[0] < options.trim_s - 0.5 * dt) ++first;
  const std::size_t kept = n - first;
  if (kept < static_cast<std::size_t>(options.min_samples)) {
    return fail(ErrorCode::kTooFewSamples,
                at(s, n - 1) + ": the log ends after " + std::to_string(kept) + " samples" +
                    (first > 0 ? " (after trimming " + strf("%.9g", options.trim_s) + " s)" : std::string()) +
                    "; at least " + std::to_string(options.min_samples) + " are needed");
  }
  PreprocessResult out;
  out.first_sample = static_cast<int>(first);
  out.trimmed_samples = static_cast<int>(first);
  Dataset& d = out.data;
  d.sample_time_s = dt;
  d.t0_s = s.t[first];
  d.u = Eigen::Map<const Eigen::VectorXd>(s.u.data() + first, static_cast<Eigen::Index>(kept));
  d.y = Eigen::Map<const Eigen::VectorXd>(s.y.data() + first, static_cast<Eigen::Index>(kept));
  // 5. Excitation.
  const double umax = d.u.maxCoeff();
  const double umin = d.u.minCoeff();
  if (umax - umin <= 1e-12 * std::max(1.0, std::abs(umax))) {
    return fail(ErrorCode::kNotExcited, at(s, first) + ": input u is constant (" + strf("%.9g", umin) +
                                            ") over the whole record; nothing to identify");
  }
  const double ymax = d.y.maxCoeff();
  const double ymin = d.y.minCoeff();
  if (ymax - ymin <= 1e-12 * std::max(1.0, std::abs(ymax))) {
    // Any model fits a constant output "perfectly" (G = 0, a fit of 100 % with a zero residual): refused.
    return fail(ErrorCode::kNotExcited, at(s, first) + ": output y is constant (" + strf("%.9g", ymin) +
                                            ") over the whole record: the output never responded to the input "
                                            "(sensor not connected, or the wrong column?); nothing to identify");
  }
  const std::pair<const Eigen::VectorXd*, const char*> signals[] = {{&d.u, "u"}, {&d.y, "y"}};
  for (const auto& [x, name] : signals) {
    const Eigen::Index k = isolated_sample(*x);
    if (k >= 0) {
      const std::size_t raw = first + static_cast<std::size_t>(k);
      return fail(ErrorCode::kBadData, at(s, raw) + ": " + name + " = " + strf("%.9g", (*x)(k)) + " is more than " +
                                           strf("%.0g", kIsolatedSampleRatio) +
                                           " times farther from the median than any other sample: a corrupt "
                                           "value? fix or trim the log");
    }
  }
  if (auto refused = single_frequency_refusal(d.u, dt, at(s, first), "input u", &out.excitation)) {
    return fail(ErrorCode::kNotExcited, *refused);
  }
  if (!s.r.empty()) {
    out.r = Eigen::Map<const Eigen::VectorXd>(s.r.data() + first, static_cast<Eigen::Index>(kept));
  }
  // Offsets.
  out.rest_samples = static_cast<int>(rest_samples(d.u));
  switch (options.offset) {
    case OffsetRemoval::kEstimate:
      out.u_offset = d.u(0);
      out.y_offset = d.y.head(out.rest_samples).mean();
      break;
    case OffsetRemoval::kMean:
      out.u_offset = d.u.mean();
      out.y_offset = d.y.mean();
      break;
    case OffsetRemoval::kInitial: {
      out.u_offset = d.u(0);
      out.y_offset = d.y.head(out.rest_samples).mean();
      if (out.rest_samples == 1) {
        out.warnings.push_back(
            "offset 'initial': the input changes at the first sample, so the output "
            "offset is y[0] alone (noisy); a settle period before the excitation helps");
      }
      break;
    }
    case OffsetRemoval::kNone: break;
  }
  d.u.array() -= out.u_offset;
  d.y.array() -= out.y_offset;
  return out;
}

}  // namespace sea::identify
