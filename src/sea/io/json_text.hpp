// Parsing JSON text without exceptions: where io's readers (JsonReader, json_reader.hpp) turn text into an
// nlohmann::json. A syntax error or a number too large for a double comes back as a value, with the same text
// nlohmann's exception would carry, instead of being thrown: a bad file is an expected outcome of a reader,
// and a thrown exception costs more than the parse itself (the fuzz targets feed mostly bad text).
#pragma once

#include <cstddef>
#include <nlohmann/json_fwd.hpp>
#include <optional>
#include <string>

namespace sea::io {

struct JsonTextError {
  std::string what;  // nlohmann's message, e.g. "[json.exception.parse_error.101] parse error at line 1, ..."
  std::size_t byte;  // 1-based, just past the offending character (nlohmann's parse_error::byte)
  bool syntax;       // true: a parse_error (the text is not JSON); false: e.g. out_of_range.406 (1e99999)
  std::optional<std::string> duplicate_key;  // a key that repeats in one object: its dotted path ("chirp.f0_hz")
};

// Parses all of `text` (trailing non-space is an error) into `out`; nullopt on success. A key that appears
// twice in one object is an error (duplicate_key set, `byte` just past the second one's opening quote): JSON
// leaves its meaning open, and nlohmann would keep the last value silently.
std::optional<JsonTextError> parse_json_text(const std::string& text, nlohmann::json& out);

// A key as JSON writes it, without the quotes ("nom\\nal" for a key with a newline): for error messages,
// which stay one line whatever the key holds.
std::string json_key_text(const std::string& key);

}  // namespace sea::io
