// Top-view outlines of posed parts: the union of the projected convex hulls of the pieces.
// Boost.Geometry is header-only; GCC reports false maybe-uninitialized warnings from
// inside it at -O3, so they are silenced for this file only.
#if !defined(__clang__)
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif

#include <algorithm>
#include <boost/geometry.hpp>
#include <boost/geometry/geometries/multi_polygon.hpp>
#include <boost/geometry/geometries/point_xy.hpp>
#include <boost/geometry/geometries/polygon.hpp>
#include <cmath>

#include "sim/scene/workpiece.h"

namespace binpick::sim {
namespace {

namespace bg = boost::geometry;
using core::Vec3;
using BgPoint = bg::model::d2::point_xy<double>;
// Counter-clockwise, open rings: the project's silhouette convention.
using BgPolygon = bg::model::polygon<BgPoint, false, false>;
using BgMultiPolygon = bg::model::multi_polygon<BgPolygon>;

// 2-D convex hull (Andrew's monotone chain), counter-clockwise, no repeated point.
std::vector<core::Vec2> Hull2(std::vector<core::Vec2> pts) {
  std::sort(pts.begin(), pts.end(), [](const core::Vec2& a, const core::Vec2& b) {
    return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y());
  });
  if (pts.size() < 3) return pts;
  std::vector<core::Vec2> hull(2 * pts.size());
  size_t k = 0;
  for (size_t i = 0; i < pts.size(); ++i) {
    while (k >= 2 && core::Cross(hull[k - 1] - hull[k - 2], pts[i] - hull[k - 2]) <= 0.0) --k;
    hull[k++] = pts[i];
  }
  for (size_t i = pts.size() - 1, t = k + 1; i-- > 0;) {
    while (k >= t && core::Cross(hull[k - 1] - hull[k - 2], pts[i] - hull[k - 2]) <= 0.0) --k;
    hull[k++] = pts[i];
  }
  hull.resize(k - 1);
  return hull;
}

// Drops repeated and collinear points of a closed ring (unions leave them on shared edges).
std::vector<core::Vec2> Simplify(const std::vector<core::Vec2>& ring) {
  std::vector<core::Vec2> pts = ring;
  bool changed = true;
  while (changed && pts.size() > 3) {
    changed = false;
    for (size_t i = 0; i < pts.size() && pts.size() > 3; ++i) {
      const core::Vec2& a = pts[(i + pts.size() - 1) % pts.size()];
      const core::Vec2& b = pts[i];
      const core::Vec2& c = pts[(i + 1) % pts.size()];
      const double scale = (c - a).squaredNorm();
      if ((b - a).squaredNorm() < 1e-20 || std::abs(core::Cross(b - a, c - a)) <= 1e-12 * scale) {
        pts.erase(pts.begin() + static_cast<long>(i));
        changed = true;
        break;
      }
    }
  }
  return pts;
}

}  // namespace

core::Silhouette TopViewOutline(const Workpiece& part, const Vec3& p_WP,
                                const Eigen::Quaterniond& q_WP) {
  const Eigen::Matrix3d R = q_WP.normalized().toRotationMatrix();
  BgMultiPolygon acc;
  for (const ConvexPiece& piece : part.pieces) {
    std::vector<core::Vec2> projected;
    projected.reserve(piece.vertices.size());
    for (const Vec3& v : piece.vertices) {
      const Vec3 w = R * v + p_WP;
      projected.emplace_back(w.x(), w.y());
    }
    const std::vector<core::Vec2> hull = Hull2(projected);
    if (hull.size() < 3) continue;
    BgPolygon poly;
    for (const core::Vec2& q : hull) poly.outer().emplace_back(q.x(), q.y());
    if (bg::area(poly) <= 1e-12) continue;  // seen exactly edge-on
    BgMultiPolygon merged;
    bg::union_(acc, poly, merged);
    acc = std::move(merged);
  }
  core::Silhouette out;
  for (const BgPolygon& poly : acc) {
    core::Contour outer;
    for (const BgPoint& q : poly.outer()) outer.points.emplace_back(q.x(), q.y());
    outer.points = Simplify(outer.points);
    out.contours.push_back(std::move(outer));
    for (const auto& inner : poly.inners()) {
      core::Contour hole;
      for (const BgPoint& q : inner) hole.points.emplace_back(q.x(), q.y());
      hole.points = Simplify(hole.points);
      if (hole.points.size() >= 3) out.contours.push_back(std::move(hole));
    }
  }
  return out;
}

}  // namespace binpick::sim
