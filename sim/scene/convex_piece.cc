// The checks and preparation of one convex piece of a workpiece: welded vertices, a closed
// and outward surface, its hull where it is not convex, box detection, volume and moment.
#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "core/checks.h"
#include "core/errors.h"
#include "sim/scene/workpiece_steps.h"

namespace binpick::sim::workpiece_internal {
namespace {

using core::Vec3;

// Signed volume and first moment of a closed triangle mesh (divergence theorem).
void VolumeAndCentroid(const ConvexPiece& piece, double* volume, Vec3* moment) {
  *volume = 0.0;
  *moment = Vec3::Zero();
  for (const auto& t : piece.triangles) {
    const Vec3& a = piece.vertices[t[0]];
    const Vec3& b = piece.vertices[t[1]];
    const Vec3& c = piece.vertices[t[2]];
    const double v = a.dot(b.cross(c)) / 6.0;
    *volume += v;
    *moment += v * (a + b + c) / 4.0;
  }
}

bool IsConvex(const ConvexPiece& piece, double tolerance) {
  for (const auto& t : piece.triangles) {
    const Vec3& a = piece.vertices[t[0]];
    Vec3 normal = (piece.vertices[t[1]] - a).cross(piece.vertices[t[2]] - a);
    const double len = normal.norm();
    if (len <= 1e-15) continue;  // degenerate triangle: no plane to test
    normal /= len;
    for (const Vec3& v : piece.vertices) {
      if (normal.dot(v - a) > tolerance) return false;
    }
  }
  return true;
}

// Merges coincident vertices (STL repeats every corner) and drops unused ones.
void WeldVertices(ConvexPiece* piece, double tolerance) {
  std::vector<Vec3> unique;
  std::vector<int> remap(piece->vertices.size());
  const double cell = std::max(tolerance, 1e-15);
  std::map<std::array<long long, 3>, std::vector<int>> grid;
  for (size_t i = 0; i < piece->vertices.size(); ++i) {
    const Vec3& v = piece->vertices[i];
    const std::array<long long, 3> key = {std::llround(v.x() / cell), std::llround(v.y() / cell),
                                          std::llround(v.z() / cell)};
    int found = -1;
    for (long long dx = -1; dx <= 1 && found < 0; ++dx)
      for (long long dy = -1; dy <= 1 && found < 0; ++dy)
        for (long long dz = -1; dz <= 1 && found < 0; ++dz) {
          auto it = grid.find({key[0] + dx, key[1] + dy, key[2] + dz});
          if (it == grid.end()) continue;
          for (int u : it->second) {
            if ((unique[u] - v).norm() <= tolerance) {
              found = u;
              break;
            }
          }
        }
    if (found < 0) {
      found = static_cast<int>(unique.size());
      unique.push_back(v);
      grid[key].push_back(found);
    }
    remap[i] = found;
  }
  std::vector<std::array<int, 3>> triangles;
  for (const auto& t : piece->triangles) {
    const std::array<int, 3> r = {remap[t[0]], remap[t[1]], remap[t[2]]};
    if (r[0] == r[1] || r[1] == r[2] || r[0] == r[2]) continue;
    triangles.push_back(r);
  }
  piece->vertices = std::move(unique);
  piece->triangles = std::move(triangles);
}

// Why the piece's triangles do not bound a solid, or "" when they do: every edge of a
// closed, consistently oriented surface is used by exactly two triangles, once in each
// direction. A hole, a fin or a flipped triangle leaves the volume, the mass and the
// inside of the piece undefined.
std::string ClosedSurfaceDefect(const ConvexPiece& piece) {
  std::map<std::pair<int, int>, int> directed;
  for (const auto& t : piece.triangles) {
    for (int k = 0; k < 3; ++k) ++directed[{t[k], t[(k + 1) % 3]}];
  }
  const auto point = [&piece](int i) {
    const Vec3& v = piece.vertices[static_cast<size_t>(i)];
    std::ostringstream s;
    s.precision(6);
    s << "(" << v.x() << ", " << v.y() << ", " << v.z() << ")";
    return s.str();
  };
  // The edge is named only once it is found at fault (formatting every edge's coordinates
  // cost more than the test itself).
  const auto name = [&point](const std::pair<int, int>& edge) {
    return "edge " + point(edge.first) + "-" + point(edge.second) + " m";
  };
  for (const auto& [edge, count] : directed) {
    if (count > 1) {
      return name(edge) + " is used by " + std::to_string(count) +
             " triangles in the same direction (a flipped triangle, or more than two "
             "triangles on one edge)";
    }
    if (directed.count({edge.second, edge.first}) == 0) {
      return name(edge) + " has a triangle on one side only (the surface has a hole)";
    }
  }
  return "";
}

// A piece that is exactly a rectangular box: 8 vertices v0 + {0,1}e1 + {0,1}e2 + {0,1}e3.
void DetectBox(ConvexPiece* piece, double tolerance) {
  const auto& v = piece->vertices;
  if (v.size() != 8) return;
  // Three mutually orthogonal edges from v0 (the nearest neighbours need not be edges:
  // a face diagonal can be shorter than the longest edge).
  const double ortho = 1e-6;
  Vec3 e1, e2, e3;
  bool found_edges = false;
  for (int a = 1; a < 8 && !found_edges; ++a)
    for (int b = a + 1; b < 8 && !found_edges; ++b)
      for (int c = b + 1; c < 8 && !found_edges; ++c) {
        const Vec3 x = v[a] - v[0], y = v[b] - v[0], z = v[c] - v[0];
        const double lx = x.norm(), ly = y.norm(), lz = z.norm();
        if (lx <= tolerance || ly <= tolerance || lz <= tolerance) continue;
        if (std::abs(x.dot(y)) <= ortho * lx * ly && std::abs(x.dot(z)) <= ortho * lx * lz &&
            std::abs(y.dot(z)) <= ortho * ly * lz) {
          e1 = x, e2 = y, e3 = z;
          found_edges = true;
        }
      }
  if (!found_edges) return;
  const double l1 = e1.norm(), l2 = e2.norm(), l3 = e3.norm();
  for (int mask = 0; mask < 8; ++mask) {
    const Vec3 corner = v[0] + ((mask & 1) ? e1 : Vec3::Zero()) + ((mask & 2) ? e2 : Vec3::Zero()) +
                        ((mask & 4) ? e3 : Vec3::Zero());
    bool found = false;
    for (const Vec3& w : v) found = found || (w - corner).norm() <= tolerance;
    if (!found) return;
  }
  Eigen::Matrix3d axes;
  axes.col(0) = e1 / l1;
  axes.col(1) = e2 / l2;
  axes.col(2) = axes.col(0).cross(axes.col(1));
  piece->is_box = true;
  piece->box_center = v[0] + 0.5 * (e1 + e2 + e3);
  piece->box_half_size = Vec3(0.5 * l1, 0.5 * l2, 0.5 * l3);
  piece->box_orientation = Eigen::Quaterniond(axes).normalized();
}

// Keeps only the vertices the triangles use (the hull may drop interior ones).
void DropUnusedVertices(ConvexPiece* piece) {
  std::vector<int> used(piece->vertices.size(), -1);
  std::vector<Vec3> kept;
  for (auto& t : piece->triangles) {
    for (int& i : t) {
      if (used[i] < 0) used[i] = static_cast<int>(kept.size()), kept.push_back(piece->vertices[i]);
      i = used[i];
    }
  }
  piece->vertices = std::move(kept);
}

}  // namespace

// Checks one piece (finite, solid, closed), orients it outwards, replaces a non-convex
// piece by its hull (with a warning in part->warnings), detects boxes; adds its volume
// and first moment.
void PreparePiece(ConvexPiece* piece, const std::string& label, bool single, Workpiece* part,
                  double* total_volume, Vec3* total_moment) {
  for (const Vec3& v : piece->vertices) {
    core::ThrowUnless(v.allFinite(), label + ": vertex coordinate is NaN or infinite");
  }
  const double extent = Extent(piece->vertices);
  const double tolerance = 1e-6 * extent;
  WeldVertices(piece, 1e-9 * extent);
  const auto hull = ConvexHull3(piece->vertices);
  core::ThrowUnless(!hull.empty(), label + ": the piece is flat or degenerate (zero volume)");
  const std::string defect = ClosedSurfaceDefect(*piece);
  core::ThrowUnless(defect.empty(), label + ": not a closed surface: " + defect +
                                        "; repair the mesh (each piece must be watertight)");

  double volume = 0.0;
  Vec3 moment;
  VolumeAndCentroid(*piece, &volume, &moment);
  if (volume < 0.0) {  // faces point inwards: flip them
    for (auto& t : piece->triangles) std::swap(t[1], t[2]);
    volume = -volume;
    moment = -moment;
  }
  if (!IsConvex(*piece, tolerance)) {
    ConvexPiece hull_piece;
    hull_piece.vertices = piece->vertices;
    hull_piece.triangles = hull;
    double hull_volume = 0.0;
    VolumeAndCentroid(hull_piece, &hull_volume, &moment);
    part->warnings.push_back(
        label +
        " is not convex: MuJoCo collides its convex hull, so the hull is used for "
        "collision, sensing, mass and outline (mesh volume " +
        FormatDouble(volume * 1e6) + " cm^3, hull " + FormatDouble(hull_volume * 1e6) + " cm^3)" +
        (single ? "; split the part into convex meshes (one per object) for its true shape"
                : "; split this mesh into convex meshes"));
    *piece = std::move(hull_piece);
    volume = hull_volume;
  }
  DropUnusedVertices(piece);
  core::ThrowUnless(volume > 1e-12 * extent * extent * extent + 0.0,
                    label + ": the piece has zero volume");
  DetectBox(piece, tolerance);
  *total_volume += volume;
  *total_moment += moment;
}

// A piece repeated (the same vertices again) counts its volume and mass twice, and the
// union of its outline with itself left the top-view outline empty (boost::geometry on
// coincident polygons; found by mesh_fuzz).
void CheckNoRepeatedPieces(const Workpiece& part, const std::vector<std::string>& names,
                           const std::string& path) {
  std::map<std::vector<std::array<double, 3>>, size_t> seen;
  for (size_t k = 0; k < part.pieces.size(); ++k) {
    std::vector<std::array<double, 3>> key;
    for (const Vec3& v : part.pieces[k].vertices) key.push_back({v.x(), v.y(), v.z()});
    std::sort(key.begin(), key.end());
    const auto [it, first] = seen.emplace(std::move(key), k);
    core::ThrowUnless(first, path + ": mesh '" + names[k] + "' (piece " + std::to_string(k) +
                                 ") repeats mesh '" + names[it->second] + "' (piece " +
                                 std::to_string(it->second) +
                                 "): the same vertices twice; each piece may appear once");
  }
}

}  // namespace binpick::sim::workpiece_internal
