// Large jagged outlines shared by the planner tests (tests/core/grasp_test.cc) and the
// planner benchmark (bench/planner_bench.cc): rings whose outer contour is a random star
// polygon, and gear rims. Both keep their local feature size as they grow (rings 4 cm
// wide, vertex spacing ~1 cm with 5 mm of radial noise on the star, gear teeth of pitch
// ~4 cm, 1 cm deep): the radius grows with the number of vertices, so the number of grasps
// grows like it. Deterministic across platforms (splitmix64, explicit 53-bit doubles).
#pragma once

#include <cstdint>

#include "core/geometry/silhouette.h"

namespace binpick::test_support {

/// A ring: outer vertex i at angle 2 pi (i + 0.5 u) / outer_vertices and radius R + 0.005 v
/// (u, v uniform in [0, 1) from the splitmix64 stream `seed`), R = max(min_radius,
/// outer_vertices * 0.01 / (2 pi)); a regular hole of `hole_vertices` vertices at radius
/// R - 0.04. Normalised; outer_vertices + hole_vertices vertices.
core::Silhouette StarRing(int outer_vertices, int hole_vertices, uint64_t seed,
                          double min_radius = 0.0);

/// A spiky random star polygon: vertex i at angle 2 pi (i + u) / vertices and a radius
/// uniform in [r_min, r_max] (u, and the radius, from the splitmix64 stream `seed`), the
/// usual random star-shaped polygon. Unlike the rings, its local feature size shrinks as it
/// grows: long edges pack its area ever more densely. Normalised; `vertices` vertices.
core::Silhouette SpikyStar(int vertices, double r_min, double r_max, uint64_t seed);

/// A gear rim: `teeth` trapezoidal teeth 1 cm deep (4 vertices each, pitch 4 cm at the root
/// radius R = max(min_root, teeth * 0.04 / (2 pi))) and a regular bore of `hole_vertices`
/// vertices at radius R - 0.04. Normalised; 4 teeth + hole_vertices vertices.
core::Silhouette GearRim(int teeth, int hole_vertices, double min_root = 0.0);

}  // namespace binpick::test_support
