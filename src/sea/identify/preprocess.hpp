// Data checks and preprocessing: raw logged signals in, a checked Dataset (dataset.hpp) out.
//
// preprocess() checks, in this order, and stops at the first problem with a one-line message that names
// the source (the file), the line of the offending sample when lines are given, and what was expected:
//   1. u, y, t (and seq when given) have the same length, and every value is finite and at most 1e150 in
//      magnitude (beyond, the fit's sums of squares overflow: a corrupt sample, named by its line);
//   2. time strictly increases, and is uniform: every step within `time_tolerance` (relative) of the mean
//      step (t_last - t_first) / (N - 1);
//   3. when seq is given: it increases by the same step every sample (the logger's decimation), so a jump
//      means lost samples;
//   4. after trimming the first `trim_s` seconds, at least `min_samples` samples remain;
//   5. the input excites: it is not constant, and its power is not all at one frequency (a single sine
//      determines only two parameters of a transfer function: judged by the whole spectrum, so a periodic
//      trajectory whose harmonics stand out of the noise passes, see Excitation); the output is not constant (any model
//      fits a constant output at "100 %"); no sample of u or y stands alone, a million times farther from
//      the median than any other (a corrupt value, named by its line);
// then removes the offsets (estimate | mean | initial | none) from u and y. It does not filter, resample, or fill gaps:
// a log with a hole is an error, not something to patch silently.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "sea/identify/dataset.hpp"
#include "sea/identify/error.hpp"

namespace sea::identify {

// The signals of one log, as read (sea::io::LogSignals carries the same fields).
struct Signals {
  std::vector<double> t, u, y;
  std::vector<double> seq;  // empty: no sequence column
  std::vector<double> r;    // the closed loop's reference (empty: none); checked and trimmed, not offset
  std::vector<int> lines;   // file line of each sample (empty: messages give the sample index instead)
  std::string source;       // file name for messages
};

enum class OffsetRemoval {
  // The levels are parameters of the fit (fit.hpp: y_level, and u_level when the input moves at the
  // first sample, so the log has no rest period to read the rest input from). Preprocessing only
  // subtracts a start value (u[0], the mean of y while u stays at u[0]) to center the data; the fit
  // estimates what is left with its sigma.
  kEstimate,
  kMean,     // subtract the mean of u and of y
  kInitial,  // subtract u[0], and the mean of y over the samples before u first changes (the rest level)
  kNone,
};

struct PreprocessOptions {
  OffsetRemoval offset = OffsetRemoval::kEstimate;
  double trim_s = 0.0;  // seconds dropped from the start (e.g. a settle period with a transient)
  // Relative time-step tolerance. 1 %: a device clock is exact to far better than that, and timestamps
  // printed with 6 decimals at 1 kHz are exact; a lost sample (a 100 % step) or a host-side timestamp
  // with scheduler jitter is caught.
  double time_tolerance = 0.01;
  // Minimum samples after trimming. 100: below that the noise level and the residual tests over 25 lags
  // say little (the 99 % band 2.58/sqrt(N) would be 0.26); the fit itself may ask for more.
  int min_samples = 100;

  // nullopt when usable, else a one-line message naming the bad option.
  std::optional<std::string> validate() const;
};

// Power spread of a signal (see excitation()). A signal is a single frequency when one line holds more than 90 %
// of its power and no other spectral line stands out: a line is a window main lobe that holds at least 0.1 % of
// the power and whose mean bin is 100 times (20 dB) the median bin (the broadband floor of the noise). A pure
// sine with noise or ADC steps has one such line; a square wave (its 3rd harmonic holds 9 % of the power) or a
// trajectory of smooth strokes (the harmonics of its bang-bang shape, ~0.5 %) has several, and each line is two
// equations (gain and phase) for the fit.
struct Excitation {
  double band_lo_hz = 0.0;     // 5 % of the input power (DC excluded) lies below this frequency
  double band_hi_hz = 0.0;     // 95 % lies below this one
  double peak_fraction = 0.0;  // share of the power in the window's main lobe at the strongest frequency
  double peak_hz = 0.0;
  double peak_cycles = 0.0;      // periods of peak_hz in the record
  int lines = 0;                 // spectral lines found (at most kMaxExcitationLines), the strongest first
  double second_line_hz = 0.0;   // the strongest line after the peak's (0 when none)
  double second_fraction = 0.0;  // its share of the power

  // True when the power is at one frequency alone (the refusal of preprocess()). A peak of fewer than 2.5 periods
  // in the record is no line the record resolves (one pulse, a ramp out and back): that is left to the fit's own
  // information (its sigma), not refused here.
  bool single_frequency() const;
};

inline constexpr int kMaxExcitationLines = 8;

struct PreprocessResult {
  Dataset data;
  double u_offset = 0.0;    // subtracted from u
  double y_offset = 0.0;    // subtracted from y
  int trimmed_samples = 0;  // dropped by trim_s
  int first_sample = 0;     // index into the raw signals of data sample 0
  int rest_samples = 0;     // samples before u first changes (1: the input moves at once)
  Excitation excitation;
  Eigen::VectorXd r;  // the reference over the kept samples, as logged (empty: the log has none)
  std::vector<std::string> warnings;
};

// Errors: kBadData (lengths, non-finite or too large value, time not increasing or not uniform, seq gap, an
// isolated corrupt sample), kTooFewSamples, kNotExcited (constant u or y, a single frequency), kInvalidOptions.
Result<PreprocessResult> preprocess(const Signals& signals, const PreprocessOptions& options);

// Where the power of u (mean removed) lies, from a Hann periodogram of the whole record.
Excitation excitation(const Eigen::VectorXd& u, double sample_time_s);

// The single-frequency refusal for a signal `what` ("input u", "reference r"): nullopt when x excites,
// else the one-line message (prefixed by `where`, e.g. "log.csv line 3"); *e gets the spectrum's summary.
std::optional<std::string> single_frequency_refusal(const Eigen::VectorXd& x, double sample_time_s,
                                                    const std::string& where, const char* what, Excitation* e);

// How many samples u stays at u[0] (1 when it changes at the second sample; size() if constant).
Eigen::Index rest_samples(const Eigen::VectorXd& u);

// "estimate" / "mean" / "initial" / "none".
const char* offset_name(OffsetRemoval offset);

}  // namespace sea::identify
