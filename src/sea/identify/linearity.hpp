// The linearity check: the same sweep recorded at several amplitudes (sea-chirp --amplitudes, one sweep per
// amplitude, a sweep column in the log) says whether the actuator is linear. For each sweep: the fitted model
// (identify(), the structure and delay of the main fit, so the parameters compare) and the H1 frequency response
// estimate (frf.hpp). Each sweep is compared with the sweep of the largest amplitude (the reference: the best
// signal-to-noise ratio, the least share of friction in what it moves): per parameter the difference in units of
// its combined sigma, z = (theta_k - theta_ref) / sqrt(sigma_k^2 + sigma_ref^2); the model's static gain change;
// the FRF gain difference in dB, averaged over the bins of the reference's excited band where both coherences
// reach min_coherence. The verdict:
//   "linear within noise"  no parameter moves by more than max_sigma sigma;
//   "linear within T %"    some do, but the gain changes by less than gain_tolerance (statistically visible, too
//                          small to matter);
//   "the gain changes with amplitude by X %: a nonlinearity such as friction; try --friction auto" otherwise.
// A friction model can account for such a change (Coulomb friction takes a fixed force off every amplitude, so a
// small sweep moves less than in proportion): LinearityOptions::friction_check receives the per-sweep fits and
// may say so (the hook for sea-identify's --friction; nullptr: the verdict only advises trying it).
//
// What it does not do: fit all sweeps together (the fitter models one record from one initial state; the sweeps
// are separate records), or tell one nonlinearity from another (saturation is visible in the log's counts).
#pragma once

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "sea/identify/friction_fit.hpp"
#include "sea/identify/identify.hpp"

namespace sea::identify {

// The sweeps of a log that holds several (sea-chirp --amplitudes), from its sweep column (one value per sample):
// one Signals per sweep index, in ascending index order, each with source "FILE (sweep K)". Errors: kBadData for
// a sweep value that is not an integer >= 0, or a sweep that appears again after another one began (the rows of a
// sweep must be contiguous; the message names the line), or a column whose length differs from the signals'.
Result<std::vector<Signals>> split_sweeps(const Signals& all, const std::vector<double>& sweep);

// The amplitude a sweep was driven at: half the range of u.
double sweep_amplitude(const Signals& s);

struct SweepFit {
  int sweep = 0;           // index in the log
  double amplitude = 0.0;  // sweep_amplitude()
  IdentifyResult result;   // the fit, its sigma, the FRF
};

struct LinearityOptions {
  double max_sigma = 3.0;        // |z| above this is a significant difference
  double gain_tolerance = 0.02;  // a static gain change (relative) or FRF gain change below this does not matter
  // FRF bins compared: coherence at least this in both sweeps. 0.5, not 0.9: a short or fast sweep's Welch
  // coherence is 0.6-0.8 on a linear plant (2 s, 0.5-20 Hz: each 0.256 s segment sees a moving frequency), and
  // friction lowers it at the small amplitude, which must not hide the very bins that show it.
  double min_coherence = 0.5;
  // Given the per-sweep fits when the gain changes: a line saying whether a friction model accounts for it
  // (nullopt: nothing to say). The verdict line is followed by it.
  std::function<std::optional<std::string>(const std::vector<SweepFit>&)> friction_check;
};

struct SweepComparison {
  int sweep = 0;
  double amplitude = 0.0;
  std::vector<double> value, std, z;  // per transfer-function parameter (names in LinearityResult); z 0 for the ref
  double dc_gain = 0.0;               // the model's G(0)
  double dc_gain_change = 0.0;        // G_k(0) / G_ref(0) - 1
  double frf_gain_db = 0.0;           // mean 20 log10 |H_k / H_ref| over the compared bins
  int frf_bins = 0;                   // bins compared (0: none with enough coherence)
  double max_abs_z = 0.0;
  std::string max_z_name;
};

struct LinearityResult {
  std::vector<SweepFit> fits;  // one per sweep, in sweep order
  int reference = 0;           // index into fits: the largest amplitude
  std::vector<std::string> names;
  std::vector<SweepComparison> rows;  // one per sweep, in sweep order
  bool linear = true;
  double gain_change = 0.0;  // the largest |dc_gain_change| over the sweeps, signed
  int gain_change_sweep = 0;
  std::string verdict;  // one line
  std::optional<std::string> friction_note;

  // The per-amplitude table and the verdict, as sea-identify prints them.
  std::string report() const;
};

// Fits every sweep with `options` (its preprocessing, structure and residual options; options.orders is not
// used: pass the structure and delay of the main fit in options.fit), compares them and gives the verdict.
// `reference_fit`: the main fit, when the caller already fitted the largest-amplitude sweep with these options
// (it is used for that sweep instead of fitting it again). Errors: kInvalidOptions for fewer than two sweeps,
// and those of identify() for a sweep (the message names the sweep).
Result<LinearityResult> check_linearity(const std::vector<Signals>& sweeps, const IdentifyOptions& options,
                                        const LinearityOptions& lo = {}, const IdentifyResult* reference_fit = nullptr);

// The friction_check of sea-identify's --friction (auto, coulomb or stribeck; kNone: nullopt): each sweep's
// linear fit refitted with a friction model (decide_friction on that sweep's data; auto may keep none), then the
// sweeps' linear parameters compared again against the largest-amplitude sweep. One line: whether the friction
// model accounts for the change (every parameter within max_sigma), with the levels found per sweep.
std::optional<std::string> friction_accounts_for(const std::vector<SweepFit>& fits, FrictionChoice choice,
                                                 FrictionSymmetry symmetry, double max_sigma = 3.0);

// Index of the largest-amplitude sweep (the first of equals).
int largest_sweep(const std::vector<Signals>& sweeps);

}  // namespace sea::identify
