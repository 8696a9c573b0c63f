#include "core/checks.h"

#include <charconv>
#include <cstdio>

#include "core/errors.h"

namespace binpick::core {

std::string FormatNumber(double value, int significant_digits) {
  char buffer[64];
  if (significant_digits > 0) {
    std::snprintf(buffer, sizeof buffer, "%.*g", significant_digits, value);
    return buffer;
  }
  // to_chars spells NaN and the infinities as printf does ("nan", "-nan", "inf").
  const std::to_chars_result r = std::to_chars(buffer, buffer + sizeof buffer, value);
  return std::string(buffer, r.ptr);
}

void ThrowCheckFailed(const CheckWording& wording, const char* field, const std::string& text) {
  throw InputError(std::string(wording.prefix) + field + wording.rule + ", got " + text);
}

void RequireAtLeast(int value, int lo, const char* field, const char* prefix) {
  if (value >= lo) return;
  throw InputError(std::string(prefix) + field + " must be >= " + std::to_string(lo) + ", got " +
                   std::to_string(value));
}

}  // namespace binpick::core
