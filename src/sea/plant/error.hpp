// Errors of the plant layer: a PlantConfig that cannot describe a physical SEA (non-positive mass,
// non-finite numbers, ADC without a range, ...). The message names the field and what was expected,
// in PlantConfig's field names; the io reader adds the file and JSON key in front.
#pragma once

#include <expected>
#include <string>

namespace sea::plant {

enum class ErrorCode {
  kInvalid,  // a field is out of range or non-finite
};

struct Error {
  ErrorCode code;
  std::string message;
};

template <class T>
using Result = std::expected<T, Error>;

inline std::unexpected<Error> fail(ErrorCode code, std::string message) {
  return std::unexpected<Error>(Error{code, std::move(message)});
}

}  // namespace sea::plant
