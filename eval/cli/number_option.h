// Decimal numbers given as command-line option values (kept as text by CLI11, so that a bad
// value gets binpick's own message naming the option).
#pragma once

#include <string>

namespace binpick::eval::cli {

/// The finite number `text` (the whole string, as strtod reads it) of option `option`.
/// Throws core::InputError naming the option and the text: "expected a finite number" when
/// it is not one; "out of the range of a normal double" when it overflows or is so small that
/// it would be subnormal (strtod's ERANGE: 1e-310 is not taken for a positive length).
double ParseNumberOption(const std::string& option, const std::string& text);

}  // namespace binpick::eval::cli
