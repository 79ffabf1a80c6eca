// Robust stability of the DOB and the automatic choice of the Q(s) cutoff.
//
// With the true plant P = Pn (1 + Delta), the DOB loop stays stable when ||Delta Q||_inf < 1 (small-gain on the
// multiplicative uncertainty, the standard DOB condition). Delta here covers, at each frequency, the worst of:
// every perturbed plant of the parameter grid (each identified parameter at -k, 0, +k sigma), times the delay
// exp(-j w tau) of the sample-and-hold (T/2) plus the computation and extra delay, times any extra dynamics
// named in the config. The noise budget bounds the sensor noise that reaches d_e: max_w |Q/Pn| times noise_std.
// auto_q_cutoff() finds the highest cutoff (below max_cutoff_hz) with peak |Delta Q| <= 1 - margin and the noise
// within budget, with NLopt (COBYLA on log f), then checks the answer on the grid and backs off if needed.
// It does not discretize (dob_filter.hpp) and does not judge the ISMC part.
#pragma once

#include <string>
#include <vector>

#include "sea/design/error.hpp"
#include "sea/lti/transfer_function.hpp"

namespace sea::design {

struct ParameterSigma {
  std::string name;  // "b0".. (numerator, coefficient of s^i), "a0".. (monic denominator, coefficient of s^i)
  double sigma = 0.0;
};

struct Uncertainty {
  std::vector<lti::TransferFunction> plants;  // perturbed plants (the nominal is not needed here)
  double delay_s = 0.0;                       // total: T/2 + computation + extra
  lti::TransferFunction extra_dynamics;       // empty num/den: none
};

// The grid of plants with each named parameter at -k sigma, 0, +k sigma (3^p plants, p <= 6; beyond that
// only the 2p one-at-a-time corners). Unknown names are ignored.
std::vector<lti::TransferFunction> perturbed_plants(const lti::TransferFunction& nominal,
                                                    const std::vector<ParameterSigma>& sigmas, double k);

// The two "corner" plants used in the prediction table: every parameter moved by +k sigma in the direction that
// lowers the plant's DC gain ("low") and the opposite ("high").
std::vector<std::pair<std::string, lti::TransferFunction>> corner_plants(const lti::TransferFunction& nominal,
                                                                         const std::vector<ParameterSigma>& sigmas,
                                                                         double k);

struct QMargins {
  double cutoff_hz = 0.0;
  double peak_delta_q = 0.0;  // max_w |Delta(jw) Q(jw)|
  double peak_frequency_hz = 0.0;
  double robust_margin = 0.0;  // 1 - peak_delta_q
  double noise_gain = 0.0;     // max_w |Q/Pn|  (u units per y unit)
  double noise_d_e = 0.0;      // noise_gain * noise_std
  bool robust_ok = false;      // peak <= 1 - required margin
  bool noise_ok = false;       // noise_d_e <= budget
};

struct QRequirements {
  double required_margin = 0.3;  // peak |Delta Q| <= 1 - required_margin
  double noise_std = 0.0;        // y units
  double noise_budget = 10.0;    // u units, std of d_e from sensor noise
  double sample_time_s = 0.001;
};

QMargins evaluate_q(const lti::TransferFunction& nominal, int q_order, double cutoff_hz, const Uncertainty& unc,
                    const QRequirements& req);

// Errors: kInvalidOption when even min_cutoff_hz violates the requirements (message names which), kNumerical
// if NLopt fails.
Result<QMargins> auto_q_cutoff(const lti::TransferFunction& nominal, int q_order, const Uncertainty& unc,
                               const QRequirements& req, double min_cutoff_hz, double max_cutoff_hz);

}  // namespace sea::design
