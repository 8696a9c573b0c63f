#include "eval/cli/number_option.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>

#include "core/errors.h"

namespace binpick::eval::cli {

double ParseNumberOption(const std::string& option, const std::string& text) {
  errno = 0;
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  const int error = errno;
  core::ThrowUnless(!text.empty() && end && *end == '\0' && (std::isfinite(v) || error == ERANGE),
                    "option " + option + ": expected a finite number, got '" + text + "'");
  core::ThrowUnless(error != ERANGE,
                    "option " + option + ": '" + text + "' is out of the range of a normal double");
  return v;
}

}  // namespace binpick::eval::cli
