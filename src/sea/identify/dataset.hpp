// The data an identification works on: one input u and one output y sampled at the same uniform
// instants t_k = t0_s + k * sample_time_s, u held constant over each period (zero-order hold, as a
// DAC does). A Dataset is what preprocessing (data checks, trimming, offset removal) hands to the
// fitting code: it is already checked (finite, uniform, equal lengths) and its offsets are already
// removed, so the fitting code only asserts those facts. It owns copies of the signals; it does not
// know file names or column names.
#pragma once

#include <Eigen/Dense>

namespace sea::identify {

struct Dataset {
  Eigen::VectorXd u;     // input applied during period k (held until t_{k+1})
  Eigen::VectorXd y;     // output measured at t_k
  double sample_time_s;  // > 0
  double t0_s = 0.0;     // time of the first sample (for plots; the fit does not use it)

  Eigen::Index size() const { return u.size(); }
};

}  // namespace sea::identify
