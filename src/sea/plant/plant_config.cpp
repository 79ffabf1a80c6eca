#include "sea/plant/plant_config.hpp"

#include <cmath>
#include <cstdio>
#include <string>

#include "sea/base/format.hpp"

namespace sea::plant {
namespace {

// Returns a message if v is not finite or below lo (or not above lo when strict).
Result<void> check(const char* name, double v, double lo, bool strict) {
  if (!std::isfinite(v)) {
    return fail(ErrorCode::kInvalid, std::string(name) + " is not a finite number");
  }
  if (strict ? !(v > lo) : !(v >= lo)) {
    return fail(ErrorCode::kInvalid, std::string(name) + " is " + strf("%.6g", v) + ": expected a value " +
                                         (strict ? "> " : ">= ") + strf("%.6g", lo));
  }
  return {};
}

}  // namespace

PlantConfig PlantConfig::from_transfer_function(double b0, double a1, double a0) {
  PlantConfig c;
  c.mass_kg = 1.0 / std::abs(b0);
  c.damping_n_s_per_m = a1 * c.mass_kg;
  c.stiffness_n_per_m = a0 * c.mass_kg;
  c.input_gain = 1.0;
  c.output_gain = b0 < 0.0 ? -1.0 : 1.0;
  return c;
}

PlantConfig PlantConfig::paper() { return from_transfer_function(0.6945, 21.57, 49.95); }

Result<void> PlantConfig::validate() const {
  if (auto r = check("mass_kg", mass_kg, 0.0, true); !r) return r;
  if (auto r = check("damping_n_s_per_m", damping_n_s_per_m, 0.0, false); !r) return r;
  if (auto r = check("damping_negative_n_s_per_m", damping_negative_n_s_per_m, 0.0, false); !r) return r;
  if (auto r = check("stiffness_n_per_m", stiffness_n_per_m, 0.0, false); !r) return r;
  if (!std::isfinite(input_gain) || input_gain == 0.0) {
    return fail(ErrorCode::kInvalid, "input_gain must be a finite non-zero number");
  }
  if (!std::isfinite(output_gain) || output_gain == 0.0) {
    return fail(ErrorCode::kInvalid, "output_gain must be a finite non-zero number");
  }
  if (auto r = check("u_max", u_max, 0.0, false); !r) return r;
  if (auto r = check("friction.coulomb_positive", friction.coulomb_positive, 0.0, false); !r) return r;
  if (auto r = check("friction.coulomb_negative", friction.coulomb_negative, 0.0, false); !r) return r;
  if (auto r = check("friction.stiction", friction.stiction, 0.0, false); !r) return r;
  if (auto r = check("friction.stribeck_velocity", friction.stribeck_velocity, 0.0, false); !r) return r;
  if (auto r = check("friction_substep_s", friction_substep_s, 0.0, true); !r) return r;
  if (auto r = check("backlash_m", backlash_m, 0.0, false); !r) return r;
  if (auto r = check("fast_mode_hz", fast_mode_hz, 0.0, false); !r) return r;
  if (fast_mode_hz > 0.0) {
    if (auto r = check("fast_mode_damping", fast_mode_damping, 0.0, true); !r) return r;
  }
  if (auto r = check("noise_std", noise_std, 0.0, false); !r) return r;
  if (auto r = check("drift_std_y_per_sqrt_s", drift_std_y_per_sqrt_s, 0.0, false); !r) return r;
  for (size_t i = 0; i < sensor_steps.size(); ++i) {
    const std::string at = "sensor_steps[" + std::to_string(i) + "]";
    if (auto r = check((at + ".t_s").c_str(), sensor_steps[i].t_s, 0.0, false); !r) return r;
    if (!std::isfinite(sensor_steps[i].size_y)) {
      return fail(ErrorCode::kInvalid, at + ".size_y is not a finite number");
    }
  }
  if (auto r = check("input_delay_s", input_delay_s, 0.0, false); !r) return r;
  if (input_delay_s > kMaxInputDelayS) {
    return fail(ErrorCode::kInvalid, "input_delay_s is " + std::to_string(input_delay_s) + " s: expected at most " +
                                         std::to_string(kMaxInputDelayS) + " s");
  }
  if (adc_bits < 0 || adc_bits > 24) {
    return fail(ErrorCode::kInvalid, "adc_bits is " + std::to_string(adc_bits) + ": expected 0 (off) to 24");
  }
  if (adc_bits > 0) {
    if (auto r = check("adc_range", adc_range, 0.0, true); !r) return r;
  }
  const DisturbanceConfig& d = disturbance;
  if (!std::isfinite(d.amplitude)) {
    return fail(ErrorCode::kInvalid, "disturbance.amplitude is not a finite number");
  }
  if (auto r = check("disturbance.start_s", d.start_s, 0.0, false); !r) return r;
  if (auto r = check("disturbance.duration_s", d.duration_s, 0.0, false); !r) return r;
  if (d.kind == DisturbanceKind::kSine) {
    if (auto r = check("disturbance.frequency_hz", d.frequency_hz, 0.0, true); !r) return r;
  }
  if (d.kind == DisturbanceKind::kRandom) {
    if (auto r = check("disturbance.hold_s", d.hold_s, 0.0, true); !r) return r;
  }
  return {};
}

}  // namespace sea::plant
