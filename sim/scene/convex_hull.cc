// The 3-D convex hull of a point set (incremental; the meshes of parts are small): the
// collision shape MuJoCo uses for a mesh, so a non-convex piece is replaced by it.
#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <utility>
#include <vector>

#include "sim/scene/workpiece.h"
#include "sim/scene/workpiece_steps.h"

namespace binpick::sim {
namespace {

using core::Vec3;

struct HullFace {
  std::array<int, 3> v;
  Vec3 normal;
  double offset = 0.0;  // normal . x = offset on the plane
  bool alive = true;
};

HullFace MakeFace(const std::vector<Vec3>& p, int a, int b, int c) {
  HullFace f;
  f.v = {a, b, c};
  f.normal = (p[b] - p[a]).cross(p[c] - p[a]);
  const double len = f.normal.norm();
  if (len > 0.0) f.normal /= len;
  f.offset = f.normal.dot(p[a]);
  return f;
}

}  // namespace

namespace workpiece_internal {

double Extent(const std::vector<Vec3>& points) {
  Vec3 lo = points[0], hi = points[0];
  for (const Vec3& p : points) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  return (hi - lo).norm();
}

}  // namespace workpiece_internal

std::vector<std::array<int, 3>> ConvexHull3(const std::vector<Vec3>& p) {
  using workpiece_internal::Extent;
  const int n = static_cast<int>(p.size());
  if (n < 4) return {};
  const double eps = 1e-9 * std::max(Extent(p), 1e-12);
  // Initial tetrahedron: two far points, the farthest from their line, the farthest
  // from their plane.
  int i0 = 0, i1 = -1, i2 = -1, i3 = -1;
  double best = eps;
  for (int i = 1; i < n; ++i) {
    if ((p[i] - p[i0]).norm() > best) best = (p[i] - p[i0]).norm(), i1 = i;
  }
  if (i1 < 0) return {};
  best = eps * Extent(p);
  for (int i = 0; i < n; ++i) {
    const double d = (p[i] - p[i0]).cross(p[i1] - p[i0]).norm();
    if (d > best) best = d, i2 = i;
  }
  if (i2 < 0) return {};
  const Vec3 nrm = (p[i1] - p[i0]).cross(p[i2] - p[i0]).normalized();
  best = eps;
  for (int i = 0; i < n; ++i) {
    const double d = std::abs(nrm.dot(p[i] - p[i0]));
    if (d > best) best = d, i3 = i;
  }
  if (i3 < 0) return {};

  std::vector<HullFace> faces;
  auto add_oriented = [&](int a, int b, int c, int inside) {
    HullFace f = MakeFace(p, a, b, c);
    if (f.normal.dot(p[inside]) - f.offset > 0.0) f = MakeFace(p, a, c, b);
    faces.push_back(f);
  };
  add_oriented(i0, i1, i2, i3);
  add_oriented(i0, i1, i3, i2);
  add_oriented(i0, i2, i3, i1);
  add_oriented(i1, i2, i3, i0);

  for (int q = 0; q < n; ++q) {
    if (q == i0 || q == i1 || q == i2 || q == i3) continue;
    // Faces that see q; their boundary (edges not shared by two visible faces) is the horizon.
    std::map<std::pair<int, int>, int> edge_count;
    bool any = false;
    for (HullFace& f : faces) {
      if (!f.alive || f.normal.dot(p[q]) - f.offset <= eps) continue;
      any = true;
      f.alive = false;
      for (int k = 0; k < 3; ++k) ++edge_count[{f.v[k], f.v[(k + 1) % 3]}];
    }
    if (!any) continue;
    for (const auto& [edge, count] : edge_count) {
      (void)count;
      // A horizon edge (a, b) has no visible twin (b, a); the new face keeps its direction.
      if (edge_count.count({edge.second, edge.first}) != 0) continue;
      faces.push_back(MakeFace(p, edge.first, edge.second, q));
    }
    faces.erase(
        std::remove_if(faces.begin(), faces.end(), [](const HullFace& f) { return !f.alive; }),
        faces.end());
  }
  std::vector<std::array<int, 3>> out;
  out.reserve(faces.size());
  for (const HullFace& f : faces) out.push_back(f.v);
  return out;
}

}  // namespace binpick::sim
