#include "core/geometry/polyline_approximation.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <string>
#include <utility>

#include "core/checks.h"
#include "core/errors.h"

namespace binpick::core {
namespace {

// Marks in `keep` the points of (first, last) needed to stay within tolerance of the
// chord first-last, recursively (explicit stack: chains can be long).
void MarkDouglasPeucker(const std::vector<Vec2>& points, size_t first, size_t last,
                        double tolerance, std::vector<bool>& keep) {
  std::vector<std::pair<size_t, size_t>> stack{{first, last}};
  while (!stack.empty()) {
    const auto [lo, hi] = stack.back();
    stack.pop_back();
    if (hi <= lo + 1) continue;
    double worst = -1.0;
    size_t worst_index = lo;
    for (size_t i = lo + 1; i < hi; ++i) {
      const double dist = DistanceToSegment(points[i], points[lo], points[hi]);
      if (dist > worst) {
        worst = dist;
        worst_index = i;
      }
    }
    if (worst > tolerance) {
      keep[worst_index] = true;
      stack.push_back({lo, worst_index});
      stack.push_back({worst_index, hi});
    }
  }
}

// Indices kept by ApproximatePolyline.
std::vector<size_t> KeptIndices(const std::vector<Vec2>& points, double tolerance, bool closed);

// Total least-squares line through points[lo..hi] (indices modulo n): a point on it and
// its unit direction, oriented from points[lo] towards points[hi].
struct Line {
  Vec2 point;
  Vec2 dir;
};

Line FitLine(const std::vector<Vec2>& points, size_t lo, size_t hi) {
  const size_t n = points.size();
  const size_t count = (hi + n - lo) % n + 1;
  Vec2 mean = Vec2::Zero();
  for (size_t k = 0; k < count; ++k) mean += points[(lo + k) % n];
  mean /= static_cast<double>(count);
  double sxx = 0.0, sxy = 0.0, syy = 0.0;
  for (size_t k = 0; k < count; ++k) {
    const Vec2 d = points[(lo + k) % n] - mean;
    sxx += d.x() * d.x();
    sxy += d.x() * d.y();
    syy += d.y() * d.y();
  }
  // Principal axis of the 2x2 scatter matrix.
  const double angle = 0.5 * std::atan2(2.0 * sxy, sxx - syy);
  Vec2 dir(std::cos(angle), std::sin(angle));
  if (dir.dot(points[hi % n] - points[lo % n]) < 0.0) dir = -dir;
  return {mean, dir};
}

Vec2 Project(const Line& line, const Vec2& p) {
  return line.point + (p - line.point).dot(line.dir) * line.dir;
}

}  // namespace

std::vector<Vec2> FitPolyline(const std::vector<Vec2>& points, double tolerance, bool closed,
                              double max_shift) {
  RequireNonNegative(max_shift, "max shift", {"polyline ", " must be finite and >= 0"});
  const std::vector<size_t> kept = KeptIndices(points, tolerance, closed);
  const size_t m = kept.size();
  if (m < (closed ? 3u : 2u)) return ApproximatePolyline(points, tolerance, closed);
  // Edge k spans kept[k] .. kept[k + 1] (cyclically for a closed chain).
  const size_t edges = closed ? m : m - 1;
  std::vector<Line> lines;
  for (size_t k = 0; k < edges; ++k) lines.push_back(FitLine(points, kept[k], kept[(k + 1) % m]));
  const double min_sin = std::sin(3.0 * M_PI / 180.0);
  std::vector<Vec2> out;
  for (size_t k = 0; k < m; ++k) {
    const Vec2& fallback = points[kept[k]];
    if (!closed && k == 0) {
      out.push_back(Project(lines.front(), fallback));
      continue;
    }
    if (!closed && k == m - 1) {
      out.push_back(Project(lines.back(), fallback));
      continue;
    }
    const Line& a = lines[(k + edges - 1) % edges];
    const Line& b = lines[k % edges];
    const double denom = Cross(a.dir, b.dir);
    if (std::abs(denom) < min_sin) {
      out.push_back(fallback);
      continue;
    }
    const double t = Cross(b.point - a.point, b.dir) / denom;
    const Vec2 x = a.point + t * a.dir;
    out.push_back((x - fallback).norm() <= max_shift ? x : fallback);
  }
  return out;
}

double DistanceToSegment(const Vec2& p, const Vec2& a, const Vec2& b) {
  const Vec2 ab = b - a;
  const double len2 = ab.squaredNorm();
  if (len2 <= 0.0) return (p - a).norm();
  const double t = std::clamp((p - a).dot(ab) / len2, 0.0, 1.0);
  return (p - (a + t * ab)).norm();
}

namespace {
std::vector<size_t> KeptIndices(const std::vector<Vec2>& points, double tolerance, bool closed) {
  RequireNonNegative(tolerance, "tolerance", {"polyline ", " must be finite and >= 0"});
  for (size_t i = 0; i < points.size(); ++i) {
    ThrowUnless(points[i].allFinite(), "polyline point " + std::to_string(i) + " is not finite");
  }
  const size_t n = points.size();
  std::vector<size_t> out;
  if (n < (closed ? 3u : 2u)) {
    for (size_t i = 0; i < n; ++i) out.push_back(i);
    return out;
  }

  std::vector<bool> keep(n, false);
  keep[0] = true;
  if (!closed) {
    keep[n - 1] = true;
    MarkDouglasPeucker(points, 0, n - 1, tolerance, keep);
  } else {
    // Split the ring at the point farthest from the first one, then treat the two
    // halves as open chains; the first point closes the second half.
    size_t far = 1;
    for (size_t i = 1; i < n; ++i) {
      if ((points[i] - points[0]).squaredNorm() > (points[far] - points[0]).squaredNorm()) {
        far = i;
      }
    }
    keep[far] = true;
    MarkDouglasPeucker(points, 0, far, tolerance, keep);
    std::vector<Vec2> tail(points.begin() + static_cast<std::ptrdiff_t>(far), points.end());
    tail.push_back(points[0]);
    std::vector<bool> keep_tail(tail.size(), false);
    MarkDouglasPeucker(tail, 0, tail.size() - 1, tolerance, keep_tail);
    for (size_t i = 1; i + 1 < tail.size(); ++i) {
      if (keep_tail[i]) keep[far + i] = true;
    }
    // A triangle at least: add the point farthest from the chord 0-far if needed.
    size_t kept = 0;
    for (bool k : keep) kept += k ? 1 : 0;
    if (kept < 3) {
      double worst = 0.0;
      size_t worst_index = 0;
      for (size_t i = 1; i < n; ++i) {
        if (i == far) continue;
        const double dist = DistanceToSegment(points[i], points[0], points[far]);
        if (dist > worst) {
          worst = dist;
          worst_index = i;
        }
      }
      if (worst > 0.0) keep[worst_index] = true;
    }
  }
  for (size_t i = 0; i < n; ++i) {
    if (keep[i]) out.push_back(i);
  }
  return out;
}
}  // namespace

std::vector<Vec2> ApproximatePolyline(const std::vector<Vec2>& points, double tolerance,
                                      bool closed) {
  std::vector<Vec2> out;
  for (size_t i : KeptIndices(points, tolerance, closed)) out.push_back(points[i]);
  return out;
}

}  // namespace binpick::core
