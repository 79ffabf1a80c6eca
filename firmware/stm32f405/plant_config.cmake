# Reads configs/sim.json (the virtual SEA's config, the same file sea-sim reads) at configure time with
# CMake's string(JSON) and writes plant_config.hpp: the constants of the plant-in-the-loop build
# (float_plant.hpp). Missing keys take the defaults of src/sea/plant/plant_config.hpp and the virtual
# SEA's device limits (src/sea/sim/virtual_sea.cpp). What the float plant does not model (friction, the
# fast mode) must be off: a config that switches it on stops the configure with the key's name.
#   sea_fw_plant_config(<sim.json> <out header> <seed>)

function(_sea_json_get out json default)
  string(JSON value ERROR_VARIABLE err GET "${json}" ${ARGN})
  if(err)
    set(value "${default}")
  endif()
  set(${out} "${value}" PARENT_SCOPE)
endfunction()

function(_sea_json_number out json default file)
  _sea_json_get(v "${json}" "${default}" ${ARGN})
  if(NOT v MATCHES "^-?[0-9]+(\\.[0-9]*)?([eE][-+]?[0-9]+)?$")
    string(REPLACE ";" "." key "${ARGN}")
    message(FATAL_ERROR "${file}: ${key}: expected a number, got '${v}'")
  endif()
  set(${out} "${v}" PARENT_SCOPE)
endfunction()

function(sea_fw_plant_config sim_json out_header seed)
  file(READ "${sim_json}" j)
  string(JSON type ERROR_VARIABLE err TYPE "${j}")
  if(err OR NOT type STREQUAL "OBJECT")
    message(FATAL_ERROR "${sim_json}: not a JSON object (${err})")
  endif()
  set(f "${sim_json}")
  # Model: num/den, or the physical keys (b0 = g_in g_out / m, a1 = b / m, a0 = k / m).
  string(JSON num_len ERROR_VARIABLE no_num LENGTH "${j}" model num)
  if(NOT no_num)
    if(NOT num_len EQUAL 1)
      message(FATAL_ERROR "${f}: model.num: expected one coefficient [b0]")
    endif()
    string(JSON den_len ERROR_VARIABLE no_den LENGTH "${j}" model den)
    if(no_den OR NOT den_len EQUAL 3)
      message(FATAL_ERROR "${f}: model.den: expected [1, a1, a0] with model.num")
    endif()
    _sea_json_number(n0 "${j}" 0 "${f}" model num 0)
    _sea_json_number(d0 "${j}" 1 "${f}" model den 0)
    _sea_json_number(d1 "${j}" 0 "${f}" model den 1)
    _sea_json_number(d2 "${j}" 0 "${f}" model den 2)
    set(b0 "(${n0}) / (${d0})")
    set(a1 "(${d1}) / (${d0})")
    set(a0 "(${d2}) / (${d0})")
  else()
    _sea_json_number(m "${j}" 1.4398848092152627 "${f}" model mass_kg)
    _sea_json_number(b "${j}" 31.058315334773217 "${f}" model damping_n_s_per_m)
    _sea_json_number(k "${j}" 71.922246220302377 "${f}" model stiffness_n_per_m)
    _sea_json_number(gi "${j}" 1 "${f}" model input_gain_n_per_u)
    _sea_json_number(go "${j}" 1 "${f}" model output_gain_y_per_m)
    set(b0 "(${gi}) * (${go}) / (${m})")
    set(a1 "(${b}) / (${m})")
    set(a0 "(${k}) / (${m})")
  endif()
  _sea_json_number(u_max "${j}" 0 "${f}" actuator u_max)
  _sea_json_number(friction "${j}" 0 "${f}" actuator coulomb_friction_n)
  _sea_json_number(fast "${j}" 0 "${f}" actuator fast_mode_hz)
  if(NOT friction EQUAL 0)
    message(FATAL_ERROR "${f}: actuator.coulomb_friction_n: the firmware's float plant has no friction model (expected 0, got ${friction})")
  endif()
  if(NOT fast EQUAL 0)
    message(FATAL_ERROR "${f}: actuator.fast_mode_hz: the firmware's float plant has no fast mode (expected 0, got ${fast})")
  endif()
  _sea_json_number(input_delay "${j}" 0 "${f}" actuator input_delay_s)
  if(NOT input_delay EQUAL 0)
    message(FATAL_ERROR "${f}: actuator.input_delay_s: the firmware's float plant has no input delay (expected 0, got ${input_delay})")
  endif()
  _sea_json_number(noise "${j}" 0 "${f}" sensor noise_std_y)
  _sea_json_number(bits "${j}" 0 "${f}" sensor adc_bits)
  _sea_json_number(range "${j}" 0 "${f}" sensor adc_range_y)
  _sea_json_get(delay "${j}" OFF sensor one_sample_delay)
  _sea_json_get(kind "${j}" none disturbance kind)
  _sea_json_number(amp "${j}" 0 "${f}" disturbance amplitude)
  _sea_json_number(start "${j}" 0 "${f}" disturbance start_s)
  _sea_json_number(dur "${j}" 0 "${f}" disturbance duration_s)
  _sea_json_number(freq "${j}" 0 "${f}" disturbance frequency_hz)
  _sea_json_number(hold "${j}" 0.01 "${f}" disturbance hold_s)
  _sea_json_get(during "${j}" OFF disturbance during_chirp)
  set(kinds none step sine random)
  list(FIND kinds "${kind}" kind_index)
  if(kind_index LESS 0)
    message(FATAL_ERROR "${f}: disturbance.kind: expected none, step, sine or random, got '${kind}'")
  endif()
  set(kind_enum kNone kStep kSine kRandom)
  list(GET kind_enum ${kind_index} kind_cpp)
  # Device limits: each value <= 0 or missing keeps the virtual SEA's default (u_max 1000 or the
  # plant's saturation, y_max 100 or half the ADC span, 100 ms, 10 kHz).
  _sea_json_number(dev_u "${j}" 0 "${f}" device u_max)
  _sea_json_number(dev_y "${j}" 0 "${f}" device y_max)
  _sea_json_number(dev_wd "${j}" 0 "${f}" device watchdog_ms)
  _sea_json_number(dev_rate "${j}" 0 "${f}" device max_sample_rate_hz)
  if(delay)
    set(delay true)
  else()
    set(delay false)
  endif()
  if(during)
    set(during true)
  else()
    set(during false)
  endif()
  file(CONFIGURE OUTPUT "${out_header}" @ONLY CONTENT
"// Generated by firmware/stm32f405/plant_config.cmake from @sim_json@: do not edit.
#pragma once

#include <cstdint>

#include \"float_plant.hpp\"

namespace fw {

inline constexpr FloatPlantConfig kSimPlant{
    @b0@, @a1@, @a0@,
    @u_max@, @noise@, @bits@, @range@, @delay@,
    DisturbanceKind::@kind_cpp@, @amp@, @start@, @dur@, @freq@, @hold@, @during@,
    @seed@u};

namespace detail {
constexpr float positive_or(double v, double fallback) {
  return static_cast<float>(v > 0 ? v : fallback);
}
}  // namespace detail

inline constexpr float kSimDeviceUMax =
    detail::positive_or(@dev_u@, kSimPlant.u_max > 0 ? kSimPlant.u_max : 1000.0);
inline constexpr float kSimDeviceYMax = detail::positive_or(
    @dev_y@, kSimPlant.adc_bits > 0 && kSimPlant.adc_range > 0 ? kSimPlant.adc_range / 2 : 100.0);
inline constexpr uint16_t kSimWatchdogMs = @dev_wd@ > 0 ? static_cast<uint16_t>(@dev_wd@) : 100;
inline constexpr uint32_t kSimMaxSampleRateHz =
    @dev_rate@ > 0 ? static_cast<uint32_t>(@dev_rate@) : 10000u;

}  // namespace fw
")
endfunction()
