#include "chirp_recorder.hpp"

#include <algorithm>
#include <cmath>

namespace sea::chirp_app {

bool ChirpRecorder::add(const device::TelemetryChirpMsg& m) {
  if (stats_.samples > 0 && m.t_us < last_t_us_) ++wraps_;
  last_t_us_ = m.t_us;
  // Divided, not multiplied by 1e-6: k * 1000 us / 1e6 is then the double nearest k / 1000 exactly.
  const double t_s = (static_cast<double>(wraps_) * 4294967296.0 + m.t_us) / 1e6;
  const double u = m.u;
  const double y = m.y;
  if (stats_.samples == 0) stats_.t_first_s = t_s;
  stats_.t_last_s = t_s;
  ++stats_.samples;
  stats_.u_min = std::min(stats_.u_min, u);
  stats_.u_max = std::max(stats_.u_max, u);
  stats_.y_min = std::min(stats_.y_min, y);
  stats_.y_max = std::max(stats_.y_max, y);
  const double planned_t_s = static_cast<double>(m.seq) / params_.sample_rate_hz;
  stats_.max_t_error_s = std::max(stats_.max_t_error_s, std::abs(t_s - planned_t_s));
  if ((m.flags & device::kFlagSaturated) != 0) {
    ++stats_.saturated;
  } else if ((m.flags & device::kFlagFault) == 0) {
    // The planned u at this sample: the same function and the same t = k / fs the device uses.
    const double planned = device::chirp_value(params_, planned_t_s);
    const double dev = std::abs(u - planned);
    if (dev > stats_.max_u_deviation) {
      stats_.max_u_deviation = dev;
      stats_.max_u_deviation_t_s = t_s;
    }
  }
  if ((m.flags & device::kFlagLast) != 0) stats_.done = true;
  if ((m.flags & device::kFlagFault) != 0) stats_.fault_flag = true;
  if (log_ == nullptr) return true;
  if (sweep_ >= 0) return log_->row({static_cast<double>(m.seq), t_s, u, y, static_cast<double>(sweep_)});
  return log_->row({static_cast<double>(m.seq), t_s, u, y});
}

double ChirpRecorder::achieved_rate_hz() const {
  if (stats_.samples < 2 || stats_.t_last_s <= stats_.t_first_s) return 0.0;
  return static_cast<double>(stats_.samples - 1) / (stats_.t_last_s - stats_.t_first_s);
}

}  // namespace sea::chirp_app
