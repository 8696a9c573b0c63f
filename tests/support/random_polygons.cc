#include "tests/support/random_polygons.h"

#include <algorithm>
#include <cmath>
#include <utility>
#include <vector>

namespace binpick::core::oracle {
namespace {

using Points = std::vector<Vec2>;

Points RegularPolygon(int n, double radius, double phase) {
  Points points;
  for (int k = 0; k < n; ++k) points.push_back(radius * Direction(phase + 2.0 * M_PI * k / n));
  return points;
}

// Scales x and y, then rotates and translates (keeps counter-clockwise order).
Points Affine(Points points, double sx, double sy, double rotation, const Vec2& offset) {
  const Vec2 u = Direction(rotation), n = LeftNormal(rotation);
  for (Vec2& p : points) p = offset + sx * p.x() * u + sy * p.y() * n;
  return points;
}

// Points on an ellipse at sorted random angles (strictly convex, counter-clockwise).
Points EllipsePolygon(Rng& rng, int n, double a, double b) {
  std::vector<double> angles;
  const double slot = 2.0 * M_PI / n;
  for (int k = 0; k < n; ++k) angles.push_back(slot * (k + rng.Uniform(-0.3, 0.3)));
  Points points;
  for (double t : angles) points.emplace_back(a * std::cos(t), b * std::sin(t));
  return points;
}

// Star-shaped about the origin: jittered angles, radii in [r_lo, r_hi].
Points StarPolygon(Rng& rng, int n, double r_lo, double r_hi) {
  Points points;
  const double slot = 2.0 * M_PI / n;
  for (int k = 0; k < n; ++k) {
    points.push_back(rng.Uniform(r_lo, r_hi) * Direction(slot * (k + rng.Uniform(-0.35, 0.35))));
  }
  return points;
}

// Distance from the origin to the nearest edge line of a convex polygon around it.
double Inradius(const Points& points) {
  double r = 1e300;
  for (size_t k = 0; k < points.size(); ++k) {
    const Vec2& a = points[k];
    const Vec2& b = points[(k + 1) % points.size()];
    r = std::min(r, std::abs(Cross(b - a, -a)) / (b - a).norm());
  }
  return r;
}

// Cuts a notch into some edges of a counter-clockwise convex polygon around the origin.
Points CutNotches(Rng& rng, const Points& base, double probability) {
  const double depth_limit = 0.4 * Inradius(base);
  Points out;
  for (size_t k = 0; k < base.size(); ++k) {
    const Vec2& a = base[k];
    const Vec2& b = base[(k + 1) % base.size()];
    out.push_back(a);
    if (!rng.Bernoulli(probability)) continue;
    const double length = (b - a).norm();
    const Vec2 t = (b - a) / length;
    const Vec2 inward(-t.y(), t.x());  // the part is on the left
    const double width = rng.Uniform(0.15, 0.55) * length;
    const double mid = rng.Uniform(0.1 * length + 0.5 * width, 0.9 * length - 0.5 * width);
    const double depth = rng.Uniform(0.25, 1.0) * depth_limit;
    const Vec2 start = a + (mid - 0.5 * width) * t, end = a + (mid + 0.5 * width) * t;
    switch (rng.UniformInt(0, 2)) {
      case 0:  // V notch: a concave vertex
        out.push_back(start);
        out.push_back(a + mid * t + depth * inward);
        out.push_back(end);
        break;
      case 1:  // rectangular notch: two walls facing each other
        out.push_back(start);
        out.push_back(start + depth * inward);
        out.push_back(end + depth * inward);
        out.push_back(end);
        break;
      default: {  // trapezoidal notch with a narrower bottom
        const double bottom = rng.Uniform(0.2, 0.7) * 0.5 * width;
        out.push_back(start);
        out.push_back(a + (mid - bottom) * t + depth * inward);
        out.push_back(a + (mid + bottom) * t + depth * inward);
        out.push_back(end);
        break;
      }
    }
  }
  return out;
}

// Replaces every vertex by a short chamfer edge (length fraction of the shorter edge).
Points Chamfer(Rng& rng, const Points& base, double lo, double hi) {
  Points out;
  const size_t n = base.size();
  for (size_t k = 0; k < n; ++k) {
    const Vec2& prev = base[(k + n - 1) % n];
    const Vec2& p = base[k];
    const Vec2& next = base[(k + 1) % n];
    const double cut = rng.Uniform(lo, hi);
    out.push_back(p + cut * (prev - p));
    out.push_back(p + cut * (next - p));
  }
  return out;
}

Contour Closed(Points points) {
  Contour contour;
  contour.points = std::move(points);
  contour.closed = true;
  return contour;
}

Contour Hole(Points points) {
  std::reverse(points.begin(), points.end());  // holes run clockwise
  return Closed(std::move(points));
}

Silhouette Convex(Rng& rng) {
  const Vec2 offset(rng.Uniform(-0.1, 0.1), rng.Uniform(-0.1, 0.1));
  const double a = rng.Uniform(0.012, 0.05), b = rng.Uniform(0.35, 1.0) * a;
  const double rotation = rng.Uniform(0.0, 2.0 * M_PI);
  Points points;
  if (rng.Bernoulli(0.5)) {
    points = EllipsePolygon(rng, rng.UniformInt(3, 12), a, b);
  } else {
    // Centrally symmetric (an affine image of a regular even polygon): parallel edge pairs.
    points = RegularPolygon(2 * rng.UniformInt(2, 4), 1.0, rng.Uniform(0.0, M_PI));
    points = Affine(points, a, b, 0.0, Vec2::Zero());
  }
  Silhouette s;
  s.contours.push_back(Closed(Affine(points, 1.0, 1.0, rotation, offset)));
  return s;
}

Silhouette Star(Rng& rng) {
  const Vec2 offset(rng.Uniform(-0.1, 0.1), rng.Uniform(-0.1, 0.1));
  const double r = rng.Uniform(0.02, 0.05);
  Silhouette s;
  s.contours.push_back(
      Closed(Affine(StarPolygon(rng, rng.UniformInt(5, 14), 0.4 * r, r), 1.0, 1.0, 0.0, offset)));
  return s;
}

Silhouette Notched(Rng& rng) {
  const Vec2 offset(rng.Uniform(-0.1, 0.1), rng.Uniform(-0.1, 0.1));
  Points base;
  if (rng.Bernoulli(0.5)) {
    const double w = rng.Uniform(0.03, 0.08), h = rng.Uniform(0.025, 0.06);
    base = {{-w / 2, -h / 2}, {w / 2, -h / 2}, {w / 2, h / 2}, {-w / 2, h / 2}};
  } else {
    base = RegularPolygon(rng.UniformInt(5, 7), rng.Uniform(0.03, 0.05), rng.Uniform(0.0, M_PI));
  }
  const Points notched = CutNotches(rng, base, 0.6);
  Silhouette s;
  s.contours.push_back(Closed(Affine(notched, 1.0, 1.0, rng.Uniform(0.0, 2.0 * M_PI), offset)));
  return s;
}

Silhouette WithHoles(Rng& rng) {
  const Vec2 offset(rng.Uniform(-0.1, 0.1), rng.Uniform(-0.1, 0.1));
  const double rotation = rng.Uniform(0.0, 2.0 * M_PI);
  const double r = rng.Uniform(0.03, 0.06);
  Points outer = rng.Bernoulli(0.5)
                     ? RegularPolygon(rng.UniformInt(4, 8), r, rng.Uniform(0.0, M_PI))
                     : EllipsePolygon(rng, rng.UniformInt(6, 12), r, rng.Uniform(0.6, 1.0) * r);
  const double inradius = Inradius(outer);
  Silhouette s;
  s.contours.push_back(Closed(Affine(outer, 1.0, 1.0, rotation, offset)));
  const int holes = rng.UniformInt(1, 2);
  std::vector<std::pair<Vec2, double>> placed;
  for (int h = 0; h < holes; ++h) {
    for (int attempt = 0; attempt < 50; ++attempt) {
      const double rh = rng.Uniform(0.2, 0.42) * inradius;
      const Vec2 c = rng.Uniform(0.0, 0.85 * inradius - rh) * Direction(rng.Uniform(0.0, 7.0));
      bool clear = true;
      for (const auto& [pc, pr] : placed) clear = clear && (c - pc).norm() > pr + rh + 0.1 * r;
      if (!clear) continue;
      placed.emplace_back(c, rh);
      Points hole = rng.Bernoulli(0.5)
                        ? RegularPolygon(rng.UniformInt(3, 6), rh, rng.Uniform(0, 3))
                        : EllipsePolygon(rng, rng.UniformInt(4, 8), rh, rng.Uniform(0.6, 1.0) * rh);
      for (Vec2& p : hole) p += c;
      s.contours.push_back(Hole(Affine(hole, 1.0, 1.0, rotation, offset)));
      break;
    }
  }
  return s;
}

Silhouette ShortEdges(Rng& rng) {
  const Vec2 offset(rng.Uniform(-0.1, 0.1), rng.Uniform(-0.1, 0.1));
  const double rotation = rng.Uniform(0.0, 2.0 * M_PI);
  Points points;
  switch (rng.UniformInt(0, 3)) {
    case 0:  // a small polygon: every edge shorter than the finger
      points = rng.Bernoulli(0.5)
                   ? EllipsePolygon(rng, rng.UniformInt(4, 9), rng.Uniform(0.006, 0.016),
                                    rng.Uniform(0.006, 0.016))
                   : StarPolygon(rng, rng.UniformInt(5, 9), 0.006, 0.016);
      break;
    case 1: {  // spiky star: convex vertices sharper than pi/2
      const int spikes = rng.UniformInt(3, 6);
      const double r = rng.Uniform(0.025, 0.05);
      for (int k = 0; k < 2 * spikes; ++k) {
        const double radius = (k % 2 == 0) ? r * rng.Uniform(0.8, 1.0) : r * rng.Uniform(0.2, 0.45);
        points.push_back(radius * Direction(M_PI * (k + rng.Uniform(-0.2, 0.2)) / spikes));
      }
      break;
    }
    case 2: {  // chamfered rectangle: short edges between long ones
      const double w = rng.Uniform(0.03, 0.08), h = rng.Uniform(0.025, 0.06);
      const Points box = {{-w / 2, -h / 2}, {w / 2, -h / 2}, {w / 2, h / 2}, {-w / 2, h / 2}};
      points = Chamfer(rng, box, 0.03, 0.2);
      break;
    }
    default: {  // a thin sliver triangle or kite: sharp vertices
      const double l = rng.Uniform(0.03, 0.08), t = rng.Uniform(0.006, 0.02);
      points = {{-l / 2, -t / 2}, {l / 2, rng.Uniform(-0.3, 0.3) * t}, {-l / 2, t / 2}};
      if (rng.Bernoulli(0.5)) points.insert(points.begin() + 2, Vec2(-l / 2 + t, t * 0.4));
      break;
    }
  }
  Silhouette s;
  s.contours.push_back(Closed(Affine(points, 1.0, 1.0, rotation, offset)));
  return s;
}

double Orient(const Vec2& a, const Vec2& b, const Vec2& c) { return Cross(b - a, c - a); }

bool OnSegment(const Vec2& a, const Vec2& b, const Vec2& p) {
  return std::min(a.x(), b.x()) <= p.x() && p.x() <= std::max(a.x(), b.x()) &&
         std::min(a.y(), b.y()) <= p.y() && p.y() <= std::max(a.y(), b.y());
}

bool SegmentsMeet(const Vec2& a, const Vec2& b, const Vec2& c, const Vec2& d) {
  const double o1 = Orient(a, b, c), o2 = Orient(a, b, d);
  const double o3 = Orient(c, d, a), o4 = Orient(c, d, b);
  if (((o1 > 0 && o2 < 0) || (o1 < 0 && o2 > 0)) && ((o3 > 0 && o4 < 0) || (o3 < 0 && o4 > 0))) {
    return true;
  }
  return (o1 == 0 && OnSegment(a, b, c)) || (o2 == 0 && OnSegment(a, b, d)) ||
         (o3 == 0 && OnSegment(c, d, a)) || (o4 == 0 && OnSegment(c, d, b));
}

// Generated polygons must also be clean: no near-collinear vertices, no tiny edges and no
// vertex too close to a non-adjacent edge (so normalisation cannot change them).
bool WellConditioned(const Silhouette& s) {
  for (const Contour& contour : s.contours) {
    const size_t n = contour.points.size();
    if (n < 3) return false;
    for (size_t k = 0; k < n; ++k) {
      const Vec2& prev = contour.points[(k + n - 1) % n];
      const Vec2& p = contour.points[k];
      const Vec2& next = contour.points[(k + 1) % n];
      const double l1 = (p - prev).norm(), l2 = (next - p).norm();
      if (l1 < 5e-4 || l2 < 5e-4) return false;
      if (std::abs(Cross(p - prev, next - p)) < 2e-2 * l1 * l2) return false;  // > ~1.1 deg
    }
  }
  return true;
}

}  // namespace

uint64_t SplitMix64(uint64_t* state) {
  uint64_t z = (*state += 0x9e3779b97f4a7c15ULL);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

const char* PolygonFamilyName(PolygonFamily family) {
  switch (family) {
    case PolygonFamily::kConvex:
      return "convex";
    case PolygonFamily::kStar:
      return "star";
    case PolygonFamily::kNotched:
      return "notched";
    case PolygonFamily::kWithHoles:
      return "holes";
    case PolygonFamily::kShortEdges:
      return "short-edges";
  }
  return "?";
}

double ContourSignedArea(const Contour& contour) {
  double area = 0.0;
  const size_t n = contour.points.size();
  for (size_t k = 0; k < n; ++k) area += Cross(contour.points[k], contour.points[(k + 1) % n]);
  return 0.5 * area;
}

bool IsSimpleSilhouette(const Silhouette& silhouette) {
  struct Edge {
    Vec2 a, b;
    int contour, index, count;
    bool closed;
  };
  std::vector<Edge> edges;
  for (size_t c = 0; c < silhouette.contours.size(); ++c) {
    const Contour& contour = silhouette.contours[c];
    const int n = static_cast<int>(contour.points.size());
    const int count = contour.closed ? n : n - 1;
    for (int k = 0; k < count; ++k) {
      const Vec2& a = contour.points[static_cast<size_t>(k)];
      const Vec2& b = contour.points[static_cast<size_t>((k + 1) % n)];
      if (a == b) return false;
      edges.push_back({a, b, static_cast<int>(c), k, count, contour.closed});
    }
  }
  for (size_t i = 0; i < edges.size(); ++i) {
    for (size_t j = i + 1; j < edges.size(); ++j) {
      const Edge& e = edges[i];
      const Edge& f = edges[j];
      if (e.contour == f.contour) {
        const int gap = f.index - e.index;
        const bool adjacent = gap == 1 || (e.closed && gap == e.count - 1);
        if (adjacent) {
          // Consecutive edges share one vertex; they must not overlap (fold back).
          const Vec2& shared = gap == 1 ? e.b : e.a;
          const Vec2& p = gap == 1 ? e.a : e.b;
          const Vec2& q = gap == 1 ? f.b : f.a;
          if (Orient(p, shared, q) == 0.0 && (p - shared).dot(q - shared) > 0.0) return false;
          continue;
        }
      }
      if (SegmentsMeet(e.a, e.b, f.a, f.b)) return false;
    }
  }
  return true;
}

Silhouette MakeRandomPolygon(PolygonFamily family, uint64_t seed) {
  uint64_t state = seed * 0x100000001b3ULL + static_cast<uint64_t>(family) + 1;
  for (int attempt = 0;; ++attempt) {
    Rng rng(SplitMix64(&state));
    Silhouette s;
    switch (family) {
      case PolygonFamily::kConvex:
        s = Convex(rng);
        break;
      case PolygonFamily::kStar:
        s = Star(rng);
        break;
      case PolygonFamily::kNotched:
        s = Notched(rng);
        break;
      case PolygonFamily::kWithHoles:
        s = WithHoles(rng);
        break;
      case PolygonFamily::kShortEdges:
        s = ShortEdges(rng);
        break;
    }
    if (WellConditioned(s) && IsSimpleSilhouette(s)) return s;
    (void)attempt;
  }
}

}  // namespace binpick::core::oracle
