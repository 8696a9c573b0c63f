// Seeded generators of simple random silhouettes for the grasp property tests.
//
// Every polygon is produced already normalised (outer contours counter-clockwise, holes
// clockwise, no duplicate or collinear vertices, no crossing edges), in metres, with
// features sized for the default-ish test grasper (finger length 0.03 m). The stream is
// deterministic across platforms: splitmix64 and an explicit 53-bit mapping to doubles.
#pragma once

#include <cstdint>
#include <string>

#include "core/geometry/silhouette.h"

namespace binpick::core::oracle {

/// splitmix64 step: the next 64-bit value of the stream `state`.
uint64_t SplitMix64(uint64_t* state);

/// A small explicit random stream.
class Rng {
 public:
  explicit Rng(uint64_t seed) : state_(seed) {}
  double Uniform01() { return static_cast<double>(SplitMix64(&state_) >> 11) * 0x1.0p-53; }
  double Uniform(double lo, double hi) { return lo + (hi - lo) * Uniform01(); }
  /// Integer in [lo, hi].
  int UniformInt(int lo, int hi) {
    return lo + static_cast<int>(SplitMix64(&state_) % static_cast<uint64_t>(hi - lo + 1));
  }
  bool Bernoulli(double p) { return Uniform01() < p; }

 private:
  uint64_t state_;
};

enum class PolygonFamily {
  kConvex,      ///< random convex polygons, half of them centrally symmetric (parallel edges).
  kStar,        ///< star-shaped about a point, random radii.
  kNotched,     ///< convex base with V, rectangular and trapezoidal notches cut into edges.
  kWithHoles,   ///< convex outer contour with one or two convex holes.
  kShortEdges,  ///< edges shorter than the finger and vertices sharper than pi/2.
};

const char* PolygonFamilyName(PolygonFamily family);

/// The polygon of `family` for `seed` (rejection-sampled until simple; deterministic).
Silhouette MakeRandomPolygon(PolygonFamily family, uint64_t seed);

/// True when no two edges of the silhouette cross or touch except consecutive edges of
/// one closed or open contour at their shared vertex, and no edge is degenerate.
bool IsSimpleSilhouette(const Silhouette& silhouette);

/// Signed area of a closed contour (> 0 counter-clockwise).
double ContourSignedArea(const Contour& contour);

}  // namespace binpick::core::oracle
