// Errors a user can cause. Thrown with the offending values in the message; only the
// command line catches them, prints one line and exits non-zero.
#pragma once

#include <stdexcept>
#include <string>

namespace binpick::core {

/// Bad input: a malformed file, an out-of-range number, a degenerate polygon, NaN.
class InputError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

/// Always-on check for conditions a user can cause. Throws InputError(message).
inline void ThrowUnless(bool condition, const std::string& message) {
  if (!condition) throw InputError(message);
}

}  // namespace binpick::core
