#include "tests/support/jagged_outlines.h"

#include <algorithm>
#include <cmath>
#include <utility>

namespace binpick::test_support {
namespace {

uint64_t SplitMix(uint64_t* state) {
  uint64_t z = (*state += 0x9e3779b97f4a7c15ULL);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}
double Unit(uint64_t* state) { return static_cast<double>(SplitMix(state) >> 11) * 0x1.0p-53; }

}  // namespace

core::Silhouette StarRing(int outer_vertices, int hole_vertices, uint64_t seed, double min_radius) {
  uint64_t state = seed;
  const double radius = std::max(min_radius, outer_vertices * 0.01 / (2.0 * M_PI));
  core::Contour outer, hole;
  for (int i = 0; i < outer_vertices; ++i) {
    const double a = 2.0 * M_PI * (i + 0.5 * Unit(&state)) / outer_vertices;
    const double r = radius + 0.005 * Unit(&state);
    outer.points.push_back({r * std::cos(a), r * std::sin(a)});
  }
  for (int i = 0; i < hole_vertices; ++i) {
    const double a = 2.0 * M_PI * i / hole_vertices;
    hole.points.push_back({(radius - 0.04) * std::cos(a), (radius - 0.04) * std::sin(a)});
  }
  core::Silhouette s;
  s.contours = {outer, hole};
  return core::NormalizeSilhouette(s);
}

core::Silhouette SpikyStar(int vertices, double r_min, double r_max, uint64_t seed) {
  uint64_t state = seed;
  core::Contour c;
  for (int i = 0; i < vertices; ++i) {
    const double a = 2.0 * M_PI * (i + Unit(&state)) / vertices;
    const double r = r_min + (r_max - r_min) * Unit(&state);
    c.points.push_back({r * std::cos(a), r * std::sin(a)});
  }
  core::Silhouette s;
  s.contours = {c};
  return core::NormalizeSilhouette(s);
}

core::Silhouette GearRim(int teeth, int hole_vertices, double min_root) {
  const double root = std::max(min_root, teeth * 0.04 / (2.0 * M_PI));
  core::Contour c, hole;
  for (int k = 0; k < teeth; ++k) {
    const double w = 2.0 * M_PI / teeth, a = k * w;
    for (const auto& [frac, r] : {std::pair{0.0, root}, std::pair{0.15, root + 0.01},
                                  std::pair{0.45, root + 0.01}, std::pair{0.6, root}}) {
      c.points.push_back({r * std::cos(a + frac * w), r * std::sin(a + frac * w)});
    }
  }
  for (int i = 0; i < hole_vertices; ++i) {
    const double a = 2.0 * M_PI * i / hole_vertices;
    hole.points.push_back({(root - 0.04) * std::cos(a), (root - 0.04) * std::sin(a)});
  }
  core::Silhouette s;
  s.contours = {c, hole};
  return core::NormalizeSilhouette(s);
}

}  // namespace binpick::test_support
