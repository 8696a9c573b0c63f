// The geometry of break-point following: the largest unobserved sector, corners put back
// between break points, and the test that a contour is one the planner accepts.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <utility>
#include <vector>

#include "core/silhouette/follower.h"

namespace binpick::core::breakpoint_internal {
namespace {

// Angle in [0, 2 pi).
double Positive(double angle) {
  double a = std::fmod(angle, kTwoPi);
  if (a < 0.0) a += kTwoPi;
  return a;
}

// True when segments [a, b] and [c, d] meet (crossing or touching).
bool SegmentsMeet(const Vec2& a, const Vec2& b, const Vec2& c, const Vec2& d) {
  auto orient = [](const Vec2& p, const Vec2& q, const Vec2& r) {
    const double v = Cross(q - p, r - p);
    return (v > 0.0) - (v < 0.0);
  };
  auto within = [](const Vec2& p, const Vec2& q, const Vec2& r) {
    return std::min(p.x(), q.x()) <= r.x() && r.x() <= std::max(p.x(), q.x()) &&
           std::min(p.y(), q.y()) <= r.y() && r.y() <= std::max(p.y(), q.y());
  };
  const int o1 = orient(a, b, c), o2 = orient(a, b, d), o3 = orient(c, d, a), o4 = orient(c, d, b);
  if (o1 != o2 && o3 != o4) return true;
  return (o1 == 0 && within(a, b, c)) || (o2 == 0 && within(a, b, d)) ||
         (o3 == 0 && within(c, d, a)) || (o4 == 0 && within(c, d, b));
}

}  // namespace

Arc LargestGap(const std::vector<Arc>& arcs) {
  if (arcs.empty()) return {0.0, kTwoPi};
  std::vector<std::pair<double, double>> covered;  // [lo, hi] within [0, 2pi]
  for (const Arc& arc : arcs) {
    if (arc.length >= kTwoPi) return {0.0, 0.0};
    const double lo = Positive(arc.start);
    const double hi = lo + arc.length;
    if (hi <= kTwoPi) {
      covered.push_back({lo, hi});
    } else {
      covered.push_back({lo, kTwoPi});
      covered.push_back({0.0, hi - kTwoPi});
    }
  }
  std::sort(covered.begin(), covered.end());
  // Merge, then look at the gaps between consecutive intervals and around 2pi.
  std::vector<std::pair<double, double>> merged;
  for (const auto& iv : covered) {
    if (!merged.empty() && iv.first <= merged.back().second) {
      merged.back().second = std::max(merged.back().second, iv.second);
    } else {
      merged.push_back(iv);
    }
  }
  Arc best{merged.back().second, merged.front().first + kTwoPi - merged.back().second};
  for (size_t i = 0; i + 1 < merged.size(); ++i) {
    const double gap = merged[i + 1].first - merged[i].second;
    if (gap > best.length) best = {merged[i].second, gap};
  }
  if (best.length < 0.0) best.length = 0.0;
  return best;
}

bool UsableContour(const Contour& c, const std::vector<Contour>& others) {
  const size_t n = c.points.size();
  if (n < (c.closed ? 3u : 2u)) return false;
  if (c.closed) {
    double area2 = 0.0;
    for (size_t i = 0; i < n; ++i) area2 += Cross(c.points[i], c.points[(i + 1) % n]);
    if (std::abs(area2) < 1e-12) return false;
  }
  const size_t edges = c.closed ? n : n - 1;
  for (size_t i = 0; i < edges; ++i) {
    const Vec2 &a = c.points[i], &b = c.points[(i + 1) % n];
    if ((b - a).norm() < 1e-9) return false;
    for (size_t j = i + 1; j < edges; ++j) {
      const bool adjacent = j == i + 1 || (c.closed && i == 0 && j == edges - 1);
      const Vec2 &p = c.points[j], &q = c.points[(j + 1) % n];
      if (adjacent) {
        // Adjacent edges share one vertex; folding back onto each other is a spike.
        const Vec2 u = b - a, v = q - p;
        if (std::abs(Cross(u, v)) <= 1e-12 * u.norm() * v.norm() && u.dot(v) < 0.0) {
          return false;
        }
        continue;
      }
      if (SegmentsMeet(a, b, p, q)) return false;
    }
    for (const Contour& o : others) {
      const size_t m = o.points.size();
      const size_t oe = o.closed ? m : m - 1;
      for (size_t j = 0; j < oe; ++j) {
        if (SegmentsMeet(a, b, o.points[j], o.points[(j + 1) % m])) return false;
      }
    }
  }
  return true;
}

std::vector<Vec2> RefineCorners(const std::vector<Vec2>& p, bool closed, double min_turn,
                                double step) {
  const size_t n = p.size();
  if (min_turn <= 0.0 || n < 6) return p;
  auto at = [&](std::ptrdiff_t i) -> const Vec2& {
    const auto m = static_cast<std::ptrdiff_t>(n);
    return p[static_cast<size_t>(((i % m) + m) % m)];
  };
  auto turn_of = [](const Vec2& u, const Vec2& v) { return std::atan2(Cross(u, v), u.dot(v)); };
  std::vector<Vec2> out;
  const size_t pairs = closed ? n : n - 1;
  for (size_t k = 0; k < n; ++k) {
    out.push_back(p[k]);
    if (k >= pairs) continue;
    const auto i = static_cast<std::ptrdiff_t>(k);
    if (!closed && (i < 2 || k + 3 >= n)) continue;
    const Vec2 &a00 = at(i - 2), &a0 = at(i - 1), &a = at(i), &b = at(i + 1), &b1 = at(i + 2),
               &b2 = at(i + 3);
    const Vec2 u = a - a0, v = b1 - b;
    const double turn = turn_of(u, v);
    if (std::abs(turn) < min_turn) continue;
    if (std::abs(turn_of(a0 - a00, u)) > 0.5 * min_turn ||
        std::abs(turn_of(v, b2 - b1)) > 0.5 * min_turn) {
      continue;
    }
    const double denom = Cross(u, v);
    if (std::abs(denom) < 1e-15) continue;
    const double t = Cross(b - a, v) / denom;  // x = a + t u on the line (a0, a)
    const Vec2 x = a + t * u;
    const double s = (x - b).dot(v) / v.squaredNorm();  // x = b + s v: before b
    if (t <= 0.0 || s >= 0.0) continue;
    if ((x - a).norm() > step || (x - b).norm() > step) continue;
    out.push_back(x);
  }
  return out;
}

double NextFollowStep(double r, double turn, const BreakpointParams& params) {
  const double base = params.follow_step;
  const double longest = params.max_follow_step_ratio * base;
  if (turn > params.corner_min_turn) return base;
  if (turn > 0.5 * params.corner_min_turn) return std::max(base, 0.5 * r);
  return std::min(longest, 2.0 * r);
}

}  // namespace binpick::core::breakpoint_internal
