// Nonparametric frequency response: the H1 estimate H(f) = S_yu(f) / S_uu(f) with the coherence
// gamma^2(f) = |S_yu|^2 / (S_uu S_yy), from Welch-averaged periodograms (Hann window, 50 % overlap, each
// segment's mean removed). It needs no model, so it is drawn beside the fitted model's Bode plot: where
// they disagree and the coherence is high, the model structure is wrong; where the coherence is low, the
// data says little (poor excitation or noise) and neither curve is to be trusted.
//
// H1 is unbiased by output noise and biased low by input noise; the input here is the commanded (applied)
// u, which is noise free. The segment length sets the resolution (fs / L) against the variance (more
// segments); the default is the largest power of two <= N / 8, so at least 15 segments are averaged.
// What it does not do: windows other than Hann, detrending beyond the mean, confidence bands on H.
#pragma once

#include <Eigen/Dense>
#include <complex>

#include "sea/identify/error.hpp"

namespace sea::identify {

struct FrfOptions {
  int segment_length = 0;  // power of two >= 16; 0 = automatic (see above), capped at 16384
  double overlap = 0.5;    // fraction in [0, 0.9]
};

struct FrequencyResponseEstimate {
  Eigen::VectorXd f_hz;       // bin frequencies k fs / L, k = 1 .. L/2 (DC left out)
  Eigen::VectorXcd h;         // H1 estimate at f_hz
  Eigen::VectorXd coherence;  // in [0, 1]
  Eigen::VectorXd suu;        // one-sided input PSD (u^2 / Hz)
  Eigen::VectorXd syy;        // one-sided output PSD (y^2 / Hz)
  int segment_length = 0;
  int segments = 0;
};

// Errors: kTooFewSamples (fewer than 2 segments of 16 samples), kInvalidOptions (segment length not a power
// of two or longer than the data, overlap out of range), kBadData (lengths differ, sample_time_s <= 0).
Result<FrequencyResponseEstimate> estimate_frf(const Eigen::VectorXd& u, const Eigen::VectorXd& y, double sample_time_s,
                                               const FrfOptions& options = {});

// One-sided Welch PSD of x at the bins k fs / L, k = 0 .. L/2 (DC included, mean removed per segment).
// segment_length must be a power of two <= x.size(). Used by the excitation check.
Eigen::VectorXd welch_psd(const Eigen::VectorXd& x, double sample_time_s, int segment_length, double overlap = 0.5);

// The automatic segment length for n samples.
int default_segment_length(Eigen::Index n);

// Forward DFT of a real sequence, X_k = sum_n x_n e^{-2 pi i k n / N} (unscaled), for k = 0 .. N/2 (the other
// bins are their conjugates); *spectrum is resized to N/2 + 1. Any length N: Eigen's FFT (kissfft) factors N
// into 2, 3, 4 and 5 and is O(N log N) for such lengths, but O(N p) for a large prime factor p, so callers
// that choose the length take a power of two.
void fft_real(const Eigen::VectorXd& x, Eigen::VectorXcd* spectrum);

}  // namespace sea::identify
