// configs/chirp.json: the excitation sea-chirp sends (sea::device::ChirpParams) plus the names and units of
// u and y for the log, as a file a person edits. Same convention as configs/sim.json
// (plant_config_json.hpp): "_doc" objects beside the keys document them, keys starting with '_' are ignored,
// any other unknown key is an error, every key is optional (a missing key keeps the default below).
//
//   {"format": "sea-chirp", "version": 1,
//    "chirp": {"f0_hz": 0.1, "f1_hz": 20, "duration_s": 60, "amplitude": 200, "offset": 0,
//              "fade_s": 1, "settle_s": 1, "rate_hz": 1000, "decimate": 1, "repeat": 1},
//    "signals": {"u_name": "motor force command", "u_unit": "N", "y_name": "spring deflection",
//                "y_unit": "sensor units"},
//    "link": {"baud": 921600}}
//
// The chirp is only parsed here, not judged: sea::device::validate() (the device's own check) decides
// what is valid, so host and device never disagree. Errors: kFileNotFound, kParse (line and column),
// kInvalid (the file and the dotted key, e.g. "configs/chirp.json: key 'chirp.decimate': expected an
// integer 1..65535, got 0").
#pragma once

#include <cstdint>
#include <string>

#include "sea/device/chirp.hpp"
#include "sea/io/error.hpp"

namespace sea::io {

inline constexpr const char* kChirpConfigFormat = "sea-chirp";

struct ChirpConfig {
  device::ChirpParams chirp = default_chirp();
  std::string u_name = "u";
  std::string u_unit = "";
  std::string y_name = "y";
  std::string y_unit = "";
  uint32_t baud = 921600;

  // The built-in defaults, equal to configs/chirp.json: 0.1-20 Hz over 60 s at 1 kHz, amplitude 200
  // (the paper's plant: y about 2.8 at low frequency, a third of y_max 9, a quarter of u_max 800), 1 s
  // settle, 1 s fades.
  static device::ChirpParams default_chirp();
};

Result<ChirpConfig> read_chirp_config(const std::string& path);
Result<ChirpConfig> parse_chirp_config(const std::string& text, const std::string& origin);

}  // namespace sea::io
