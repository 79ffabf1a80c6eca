// Errors of the lti layer. Most lti functions take numbers the program already trusts (a model that
// was fitted or validated) and treat bad input as a programmer error (assert). The few that take
// numbers straight from a person or a file (make_transfer_function) validate them and return
// Result<T> instead, with a one-line message that says which argument was wrong and what was
// expected.
#pragma once

#include <expected>
#include <string>

namespace sea::lti {

enum class ErrorCode {
  kInvalid,    // a coefficient list is empty, holds a non-finite number, or describes an improper
               // model
  kNumerical,  // a computation failed numerically (singular matrix, eigen solver did not converge)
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

}  // namespace sea::lti
