#include "core/geometry/silhouette.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "core/checks.h"
#include "core/errors.h"
#include "core/geometry/polyline_approximation.h"
#include "core/geometry/segment_grid.h"

namespace binpick::core {
namespace {

std::string PointText(const Vec2& p) {
  return "(" + FormatNumber(p.x()) + ", " + FormatNumber(p.y()) + ")";
}

std::string Where(int contour, int point) {
  return "contour " + std::to_string(contour) + " point " + std::to_string(point);
}

// Removes consecutive duplicates and collinear interior points (repeats until stable).
// Throws on a polyline that doubles back on itself (a zero-width spike).
std::vector<Vec2> Simplify(const std::vector<Vec2>& in, bool closed, int contour_index,
                           double tolerance) {
  // Keep the original indices for messages.
  std::vector<int> index(in.size());
  for (size_t i = 0; i < in.size(); ++i) index[i] = static_cast<int>(i);
  std::vector<Vec2> pts;
  std::vector<int> ids;
  for (size_t i = 0; i < in.size(); ++i) {
    if (!pts.empty() && (in[i] - pts.back()).norm() <= tolerance) continue;
    pts.push_back(in[i]);
    ids.push_back(index[i]);
  }
  if (closed) {
    while (pts.size() > 1 && (pts.front() - pts.back()).norm() <= tolerance) {
      pts.pop_back();
      ids.pop_back();
    }
  }
  bool changed = true;
  while (changed && pts.size() >= 3) {
    changed = false;
    const size_t n = pts.size();
    std::vector<char> drop(n, 0);
    const size_t first = closed ? 0 : 1;
    const size_t last = closed ? n : n - 1;
    for (size_t i = first; i < last; ++i) {
      if (i > 0 && drop[i - 1]) continue;  // judge against kept neighbours next round
      const Vec2& prev = pts[(i + n - 1) % n];
      const Vec2& next = pts[(i + 1) % n];
      const Vec2 d0 = pts[i] - prev, d1 = next - pts[i];
      const double cross = Cross(d0, d1);
      if (std::abs(cross) > 1e-12 * d0.norm() * d1.norm()) continue;
      if (!(d0.dot(d1) > 0.0)) {
        throw InputError("silhouette " + Where(contour_index, ids[i]) + " " + PointText(pts[i]) +
                         ": the polyline doubles back on itself");
      }
      drop[i] = 1;
      changed = true;
    }
    if (!changed) break;
    std::vector<Vec2> kept;
    std::vector<int> kept_ids;
    for (size_t i = 0; i < n; ++i) {
      if (drop[i]) continue;
      kept.push_back(pts[i]);
      kept_ids.push_back(ids[i]);
    }
    pts.swap(kept);
    ids.swap(kept_ids);
  }
  return pts;
}

// Proper or touching intersection of two closed segments. The boxes are compared first:
// for nearly collinear, disjoint segments the rounded orientation signs alone can claim a
// crossing; a claimed crossing is confirmed by the intersection parameters.
bool SegmentsIntersect(const Segment2& s, const Segment2& t) {
  const Box2 bs = SegmentBox(s), bt = SegmentBox(t);
  if (bs.hi.x() < bt.lo.x() || bt.hi.x() < bs.lo.x() || bs.hi.y() < bt.lo.y() ||
      bt.hi.y() < bs.lo.y()) {
    return false;
  }
  const auto orient = [](const Vec2& a, const Vec2& b, const Vec2& c) {
    const double v = Cross(b - a, c - a);
    return (v > 0.0) - (v < 0.0);
  };
  const auto on_segment = [](const Vec2& a, const Vec2& b, const Vec2& p) {
    return std::min(a.x(), b.x()) <= p.x() && p.x() <= std::max(a.x(), b.x()) &&
           std::min(a.y(), b.y()) <= p.y() && p.y() <= std::max(a.y(), b.y());
  };
  const int o1 = orient(s.a, s.b, t.a), o2 = orient(s.a, s.b, t.b);
  const int o3 = orient(t.a, t.b, s.a), o4 = orient(t.a, t.b, s.b);
  if (o1 != o2 && o3 != o4 && o1 != 0 && o2 != 0 && o3 != 0 && o4 != 0) {
    const Vec2 r = s.b - s.a, q = t.b - t.a;
    const double denominator = Cross(r, q);
    if (denominator == 0.0) return false;
    const double a = Cross(t.a - s.a, q) / denominator, b = Cross(t.a - s.a, r) / denominator;
    return a >= -1e-12 && a <= 1.0 + 1e-12 && b >= -1e-12 && b <= 1.0 + 1e-12;
  }
  if (o1 == 0 && on_segment(s.a, s.b, t.a)) return true;
  if (o2 == 0 && on_segment(s.a, s.b, t.b)) return true;
  if (o3 == 0 && on_segment(t.a, t.b, s.a)) return true;
  if (o4 == 0 && on_segment(t.a, t.b, s.b)) return true;
  return false;
}

}  // namespace

double SignedArea(const Contour& contour) {
  // Relative to the first point: the cross products of absolute coordinates cancel
  // catastrophically far from the origin (a 1 cm triangle at 1e6 m got the wrong sign).
  const auto& p = contour.points;
  if (p.empty()) return 0.0;
  double twice = 0.0;
  for (size_t i = 1, n = p.size(); i + 1 < n; ++i) twice += Cross(p[i] - p[0], p[i + 1] - p[0]);
  return 0.5 * twice;
}

bool ContourContains(const Contour& contour, const Vec2& q) {
  const auto& p = contour.points;
  bool inside = false;
  for (size_t i = 0, n = p.size(), j = n - 1; i < n; j = i++) {
    if ((p[i].y() > q.y()) != (p[j].y() > q.y())) {
      const double x =
          p[j].x() + (q.y() - p[j].y()) * (p[i].x() - p[j].x()) / (p[i].y() - p[j].y());
      if (q.x() < x) inside = !inside;
    }
  }
  return inside;
}

bool SilhouetteContains(const Silhouette& silhouette, const Vec2& p) {
  bool inside = false;
  for (const Contour& contour : silhouette.contours) {
    if (contour.closed && ContourContains(contour, p)) inside = !inside;
  }
  return inside;
}

bool HasClosedContour(const Silhouette& silhouette) {
  return std::any_of(silhouette.contours.begin(), silhouette.contours.end(),
                     [](const Contour& c) { return c.closed; });
}

bool OnPartSide(const Silhouette& traced, const Vec2& p) {
  return std::all_of(traced.contours.begin(), traced.contours.end(), [&](const Contour& c) {
    return !c.closed || ContourContains(c, p) == (SignedArea(c) > 0.0);
  });
}

double DistanceToOutline(const Silhouette& silhouette, const Vec2& p) {
  double nearest = std::numeric_limits<double>::infinity();
  for (const Contour& contour : silhouette.contours) {
    const size_t n = contour.points.size();
    if (n == 0) continue;
    const size_t edges = contour.closed ? n : n - 1;
    for (size_t i = 0; i < edges; ++i) {
      nearest = std::min(nearest,
                         DistanceToSegment(p, contour.points[i], contour.points[(i + 1) % n]));
    }
  }
  return nearest;
}

namespace {

// Throws naming the two edges when polylines of `out` cross: every pair of non-adjacent
// edges tested through a grid.
void ThrowOnCrossing(const Silhouette& out) {
  std::vector<Segment2> edges;
  std::vector<std::pair<int, int>> owner;  // (contour, first vertex)
  for (size_t c = 0; c < out.contours.size(); ++c) {
    const auto& p = out.contours[c].points;
    const size_t n = p.size();
    const size_t m = out.contours[c].closed ? n : n - 1;
    for (size_t i = 0; i < m; ++i) {
      edges.push_back({p[i], p[(i + 1) % n]});
      owner.emplace_back(static_cast<int>(c), static_cast<int>(i));
    }
  }
  const SegmentGrid grid(edges, SegmentGrid::SuggestCellSize(edges));
  for (int e = 0; e < static_cast<int>(edges.size()); ++e) {
    // Plain locals, not a structured binding: C++17 lambdas cannot capture bindings.
    const int ce = owner[e].first, ie = owner[e].second;
    const auto& contour = out.contours[ce];
    const int n = static_cast<int>(contour.points.size());
    grid.ForEachCandidate(SegmentBox(edges[e]), [&](int f) {
      if (f <= e) return;
      const auto [cf, jf] = owner[f];
      if (cf == ce) {
        // Consecutive edges share a vertex (collinear overlaps were rejected above).
        if (jf == ie + 1) return;
        if (contour.closed && ie == 0 && jf == n - 1) return;
      }
      if (!SegmentsIntersect(edges[e], edges[f])) return;
      throw InputError("silhouette: contour " + std::to_string(ce) + " edge " + std::to_string(ie) +
                       " " + PointText(edges[e].a) + "-" + PointText(edges[e].b) +
                       " crosses contour " + std::to_string(cf) + " edge " + std::to_string(jf) +
                       " " + PointText(edges[f].a) + "-" + PointText(edges[f].b));
    });
  }
}

// A closed contour inside an odd number of others is a hole (clockwise), else counter-
// clockwise: reversed where it runs the other way.
void OrientContours(Silhouette* out) {
  for (size_t c = 0; c < out->contours.size(); ++c) {
    Contour& contour = out->contours[c];
    if (!contour.closed) continue;
    int depth = 0;
    for (size_t k = 0; k < out->contours.size(); ++k) {
      if (k == c || !out->contours[k].closed) continue;
      if (ContourContains(out->contours[k], contour.points[0])) ++depth;
    }
    const bool want_ccw = depth % 2 == 0;
    if ((SignedArea(contour) > 0.0) != want_ccw) {
      std::reverse(contour.points.begin(), contour.points.end());
    }
  }
}

}  // namespace

Silhouette NormalizeSilhouette(const Silhouette& input) {
  ThrowUnless(!input.contours.empty(), "silhouette: no contours");
  // 1. Finite coordinates and the overall scale (for the duplicate tolerance).
  double scale = 0.0;
  for (size_t c = 0; c < input.contours.size(); ++c) {
    const auto& pts = input.contours[c].points;
    for (size_t i = 0; i < pts.size(); ++i) {
      if (!(std::isfinite(pts[i].x()) && std::isfinite(pts[i].y()))) {
        throw InputError("silhouette " + Where(static_cast<int>(c), static_cast<int>(i)) +
                         ": coordinate is not finite " + PointText(pts[i]));
      }
      scale = std::max(scale, pts[i].cwiseAbs().maxCoeff());
    }
  }
  const double tolerance = 1e-12 * std::max(scale, 1e-3);

  // 2. Duplicates, collinear points, size and area per contour.
  Silhouette out;
  for (size_t c = 0; c < input.contours.size(); ++c) {
    const Contour& in = input.contours[c];
    const int ci = static_cast<int>(c);
    Contour contour;
    contour.closed = in.closed;
    contour.points = Simplify(in.points, in.closed, ci, tolerance);
    const size_t need = in.closed ? 3 : 2;
    ThrowUnless(contour.points.size() >= need,
                "silhouette contour " + std::to_string(c) + ": " +
                    std::to_string(contour.points.size()) + " distinct non-collinear points, a " +
                    (in.closed ? std::string("closed contour needs at least 3")
                               : std::string("open chain needs at least 2")));
    out.contours.push_back(std::move(contour));
  }

  // 3. Crossing polylines (ThrowOnCrossing).
  ThrowOnCrossing(out);

  // 4. Zero area (after the crossing test, which explains a figure-eight better).
  for (size_t c = 0; c < out.contours.size(); ++c) {
    if (!out.contours[c].closed) continue;
    ThrowUnless(std::abs(SignedArea(out.contours[c])) > tolerance * tolerance,
                "silhouette contour " + std::to_string(c) + ": zero area");
  }

  // 5. Orientation: a closed contour inside an odd number of others is a hole (OrientContours).
  OrientContours(&out);
  return out;
}

AreaMoments ComputeAreaMoments(const Silhouette& silhouette) {
  // Green's theorem over every closed contour; holes run clockwise and subtract.
  double a = 0.0, sx = 0.0, sy = 0.0, sxx = 0.0, syy = 0.0, sxy = 0.0;
  for (const auto& contour : silhouette.contours) {
    if (!contour.closed) continue;
    const auto& p = contour.points;
    for (size_t i = 0, n = p.size(); i < n; ++i) {
      const Vec2& q0 = p[i];
      const Vec2& q1 = p[(i + 1) % n];
      const double c = Cross(q0, q1);
      a += c;
      sx += (q0.x() + q1.x()) * c;
      sy += (q0.y() + q1.y()) * c;
      sxx += (q0.x() * q0.x() + q0.x() * q1.x() + q1.x() * q1.x()) * c;
      syy += (q0.y() * q0.y() + q0.y() * q1.y() + q1.y() * q1.y()) * c;
      sxy +=
          (q0.x() * q1.y() + 2.0 * q0.x() * q0.y() + 2.0 * q1.x() * q1.y() + q1.x() * q0.y()) * c;
    }
  }
  AreaMoments m;
  m.area = 0.5 * a;
  if (!(std::abs(m.area) > 0.0)) return m;
  m.centroid = Vec2(sx, sy) / (3.0 * a);
  const double ixx_origin = syy / 12.0;  // integral of y^2
  const double iyy_origin = sxx / 12.0;  // integral of x^2
  const double ixy_origin = sxy / 24.0;  // integral of x*y
  m.ixx = ixx_origin - m.area * m.centroid.y() * m.centroid.y();
  m.iyy = iyy_origin - m.area * m.centroid.x() * m.centroid.x();
  m.ixy = ixy_origin - m.area * m.centroid.x() * m.centroid.y();
  // Axis of least inertia: maximises the spread of x' = cos*x + sin*y, i.e. the major
  // eigenvector of [[iyy, ixy], [ixy, ixx]] (iyy = integral of x^2).
  m.principal_axis = 0.5 * std::atan2(2.0 * m.ixy, m.iyy - m.ixx);
  return m;
}

}  // namespace binpick::core
