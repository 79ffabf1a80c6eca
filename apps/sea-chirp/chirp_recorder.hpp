// sea-chirp's recorder: turns chirp telemetry into log rows and keeps the numbers of the closing summary
// (samples, gaps, achieved rate, u and y range, saturation, deviation of u from the planned chirp).
#pragma once

#include <cstdint>
#include <limits>
#include <string>

#include "common/device_log.hpp"
#include "sea/device/chirp.hpp"
#include "sea/device/protocol.hpp"

namespace sea::chirp_app {

struct RecorderStats {
  uint64_t samples = 0;
  uint64_t saturated = 0;
  double u_min = std::numeric_limits<double>::infinity();
  double u_max = -std::numeric_limits<double>::infinity();
  double y_min = std::numeric_limits<double>::infinity();
  double y_max = -std::numeric_limits<double>::infinity();
  double t_first_s = 0.0;
  double t_last_s = 0.0;
  double max_u_deviation = 0.0;  // over samples that were not saturated
  double max_u_deviation_t_s = 0.0;
  double max_t_error_s = 0.0;  // |t - seq / rate|: the device clock against its sample index
  bool done = false;           // the last sample (flag) arrived
  bool fault_flag = false;
};

class ChirpRecorder {
 public:
  // `log` nullptr: the statistics only (the probes of --amplitude auto). `sweep` >= 0: each row ends with this
  // sweep index (the log of --amplitudes, whose header has the sweep column).
  ChirpRecorder(apps::DeviceLog* log, const device::ChirpParams& params, int sweep = -1)
      : log_(log), params_(params), sweep_(sweep) {}

  // Writes one row; false once the log cannot be written (the error is the log's write_error()).
  bool add(const device::TelemetryChirpMsg& m);
  const RecorderStats& stats() const { return stats_; }
  // Samples the device will produce in all (round((settle + repeat T) fs)).
  uint64_t planned_samples() const { return device::chirp_sample_count(params_); }
  // Achieved logged rate (rows per second of device time).
  double achieved_rate_hz() const;

 private:
  apps::DeviceLog* log_;
  device::ChirpParams params_;
  int sweep_ = -1;
  RecorderStats stats_;
  uint64_t wraps_ = 0;  // t_us wraps every 2^32 us (~71.6 min)
  uint32_t last_t_us_ = 0;
};

}  // namespace sea::chirp_app
