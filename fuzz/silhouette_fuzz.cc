// Fuzzes the silhouette reader and the planner behind `binpick grasps`: any input must
// either be rejected with core::InputError or give grasps, never crash or hang.
#include <cstddef>
#include <cstdint>
#include <string>

#include "core/errors.h"
#include "core/planner/grasp.h"
#include "io/silhouette_io.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const binpick::core::Silhouette raw = binpick::io::ParseSilhouetteJson(text, "fuzz.json");
    size_t vertices = 0;
    for (const auto& contour : raw.contours) vertices += contour.points.size();
    if (vertices > 200) return 0;  // keeps each run fast; size is not what is fuzzed here
    const binpick::core::Silhouette silhouette = binpick::core::NormalizeSilhouette(raw);
    binpick::core::FindGrasps(silhouette, binpick::core::Grasper{});
  } catch (const binpick::core::InputError&) {
  }
  return 0;
}
