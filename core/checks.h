// Checks of numbers a user supplies, shared by core/ and io/: validators that throw
// InputError naming the field and the offending value, the one number formatter of error
// messages, and the constant pi.
#pragma once

#include <cmath>
#include <string>

namespace binpick::core {

inline constexpr double kPi = 3.14159265358979323846;

/// The shortest text that reads back (std::strtod) to the same double: "0.1", "-2",
/// "1e-09", "nan", "-inf". With `significant_digits` > 0, printf's "%.*g" instead (for
/// texts pinned by recorded results).
std::string FormatNumber(double value, int significant_digits = 0);

/// How a validator words its message: prefix + field + rule + ", got " + the value, e.g.
/// {"grasper ", " must be finite and > 0"} for "grasper max_opening must be finite and > 0,
/// got -1". The message is built only on failure.
struct CheckWording {
  const char* prefix;
  const char* rule;
};

/// Throws InputError(prefix + field + rule + ", got " + text).
[[noreturn]] void ThrowCheckFailed(const CheckWording& wording, const char* field,
                                   const std::string& text);

/// `value` finite and > 0, else throws (NaN and infinities fail).
inline void RequirePositive(double value, const char* field, const CheckWording& wording) {
  if (!(std::isfinite(value) && value > 0.0)) ThrowCheckFailed(wording, field, FormatNumber(value));
}

/// `value` finite and >= 0, else throws.
inline void RequireNonNegative(double value, const char* field, const CheckWording& wording) {
  if (!(std::isfinite(value) && value >= 0.0)) {
    ThrowCheckFailed(wording, field, FormatNumber(value));
  }
}

/// `value` >= `lo`, else throws InputError(prefix + field + " must be >= " + lo + ", got " +
/// value).
void RequireAtLeast(int value, int lo, const char* field, const char* prefix);

}  // namespace binpick::core
