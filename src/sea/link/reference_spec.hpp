// The run reference as a user writes it on the command line (`--reference`), and as the device gets it.
//
//   step:A[@t0]       r = A from t0 seconds (default 0) into the run          (step:1@0.5)
//   sine:A,f[@t0]     r = A sin(2 pi f (t - t0)) from t0                        (sine:0.5,2)
//   square:A,f[@t0]   r = +A for the first half of each period 1/f, -A for the second half, from t0
//   chirp:A,f0,f1,T[@t0]  r = A sin(2 pi (f0 s + (f1 - f0) s^2 / (2 T))) from t0, s = (t - t0) modulo T: a
//                     linear sweep from f0 to f1 Hz in T seconds, repeated until the run ends  (chirp:0.5,0.5,5,4)
//   zero              r = 0 (the paper's disturbance test; the default)
//   file:PATH         a piecewise-linear reference read from a CSV (columns t, r) by the app
//
// parse_reference_spec() turns the text into device::ReferenceParams (kind, amplitude, frequencies, sweep, start);
// for `file:` it only records the path: reading CSV is the io layer's job, so the app reads the file and
// hands the samples to fit_reference_table(), which makes the device's table of at most
// device::kMaxReferencePoints points. A longer file is not truncated: the table keeps the first and last
// sample and adds, one at a time, the sample where the piecewise-linear table is furthest from the file
// (a greedy Douglas-Peucker), so steps and corners survive and the worst deviation is reported.
// Nothing here talks to a device (controller_upload.hpp sends the table).
#pragma once

#include <cstddef>
#include <span>
#include <string>
#include <vector>

#include "sea/device/reference.hpp"
#include "sea/link/error.hpp"

namespace sea::link {

struct ReferenceSpec {
  device::ReferenceParams params{};  // duration_s is left 0: the run's duration is a separate option
  std::string file;                  // `file:` only: the CSV path; params.kind is kTable then
  std::string text;                  // the spec as given, for the log's metadata
};

// Errors: kInvalid naming the spec, the bad part (by name: A, f, f0, f1, T, the start time) and what was
// expected (unknown kind, a missing or non-numeric value, a non-finite number, a frequency or sweep time <= 0,
// start < 0, an empty file path). Frequencies against Nyquist need the sample rate: device::validate().
Result<ReferenceSpec> parse_reference_spec(const std::string& text);

struct ReferenceTableFit {
  device::ReferenceTable table{};
  std::size_t source_points = 0;  // samples in the file
  double max_error = 0.0;         // worst |table(t) - file(t)| over the file's samples (0 if all kept)
  bool resampled = false;         // true when the file had more points than the table holds
};

// Builds the device table from samples t_s (strictly increasing, >= 0) and r, at most max_points
// (<= device::kMaxReferencePoints) points. Errors: kInvalid for no samples, different lengths, a
// non-finite value, a negative or non-increasing time (the message names the 1-based sample index).
Result<ReferenceTableFit> fit_reference_table(std::span<const double> t_s, std::span<const double> r,
                                              std::size_t max_points = device::kMaxReferencePoints);

// One line for people: "step 1 at 0.5 s", "sine 0.5 at 2 Hz from 0 s", "table of 64 points",
// "chirp 0.5 from 0.5 to 5 Hz in 4 s, repeated".
std::string describe(const device::ReferenceParams& p, const device::ReferenceTable& table);

}  // namespace sea::link
