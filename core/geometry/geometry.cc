#include "core/geometry/geometry.h"

namespace binpick::core {

double WrapAngle(double angle) {
  constexpr double kTwoPi = 2.0 * M_PI;
  double wrapped = std::fmod(angle + M_PI, kTwoPi);
  if (wrapped <= 0.0) wrapped += kTwoPi;
  return wrapped - M_PI;
}

}  // namespace binpick::core
