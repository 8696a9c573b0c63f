// Break-point following, steps i) and iii): the measurements, the origin (the highest of
// the random points), a march from it until a break, the bisection that locates the break,
// and the limits the chains already found put on the next march.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "core/geometry/polyline_approximation.h"
#include "core/silhouette/follower.h"

namespace binpick::core::breakpoint_internal {

std::optional<double> Follower::MeasureZ(const Vec2& target, MeasurementKind kind) {
  if (Exhausted()) return std::nullopt;
  const std::optional<Vec3> p = sensor_.Measure(target);
  ++result_.measurements;
  result_.trace.push_back({target, p, kind});
  if (!p || !p->allFinite()) return std::nullopt;
  return p->z();
}

std::optional<double> Follower::MeasureRetry(const Vec2& target, const Vec2& aside,
                                             MeasurementKind kind) {
  if (auto z = MeasureZ(target, kind)) return z;
  return MeasureZ(aside, kind);
}

void Follower::NoWorkpiece(const std::string& reason) {
  result_.status = BreakpointStatus::kNoWorkpiece;
  result_.reason = reason;
  result_.chains.clear();
  result_.silhouette.contours.clear();
}

// Step i): the highest of n random points of the region.
// Random draws that land in excluded areas or by the wall are not measured; this many
// per point at most (an exclusion covering nearly the whole region ends the search).
constexpr int kMaxDrawsPerPoint = 20;

bool Follower::ChooseOrigin() {
  std::optional<Vec3> best;
  const Vec2 size = region_.max_W - region_.min_W;
  const auto on_floor = [&]() {
    return region_.floor_z && best && best->z() < *region_.floor_z + params_.dz;
  };
  const int most = std::max(params_.num_random_points, params_.max_random_points);
  int draws = 0;
  for (int i = 0; i < most && !Exhausted() && draws < kMaxDrawsPerPoint * most; ++i) {
    if (i >= params_.num_random_points && !on_floor()) break;
    Vec2 target;
    do {
      target = region_.min_W + Vec2(Random01() * size.x(), Random01() * size.y());
    } while (Bounding(target) && ++draws < kMaxDrawsPerPoint * most);
    if (Bounding(target)) break;
    const auto z = MeasureZ(target, MeasurementKind::kRandom);
    if (z && (!best || *z > best->z())) best = Vec3(target.x(), target.y(), *z);
  }
  if (!best) return false;
  origin_ = *best;
  return true;
}

// Step iii): from the origin along `angle` until a jump larger than dz, at most `limit`.
// A drop is detected against the previous reading and, so that a mixed return on the
// edge cannot split the step in two small ones, against the one before.
Follower::MarchResult Follower::March(double angle, double limit) {
  MarchResult out;
  const Vec2 o = origin_.head<2>();
  const Vec2 u = Direction(angle);
  struct Sample {
    Vec2 p;
    double z;
  };
  std::vector<Sample> recent{{o, origin_.z()}};
  for (int k = 1; k * params_.march_step <= limit && !Exhausted(); ++k) {
    const Vec2 p = o + (k * params_.march_step) * u;
    const auto z = MeasureZ(p, MeasurementKind::kMarch);
    if (!z) continue;
    const Sample& a = recent.back();
    if (*z > a.z + params_.dz && Bounding(p)) {
      // The wall (or an excluded part): the edge of the part is where the march meets it.
      out.outcome = Outcome::kBreak;
      out.top = a.p;
      out.top_z = a.z;
      out.bottom = p;
      out.bottom_z = *z;
      return out;
    }
    if (*z > a.z + params_.dz) {
      out.outcome = Outcome::kHigher;
      out.higher = Vec3(p.x(), p.y(), *z);
      return out;
    }
    const Sample* top = nullptr;
    if (*z < a.z - params_.dz) {
      top = &a;
    } else if (recent.size() >= 2 && *z < recent[recent.size() - 2].z - params_.dz) {
      top = &recent[recent.size() - 2];
    }
    if (top) {
      out.outcome = Outcome::kBreak;
      out.top = top->p;
      out.top_z = top->z;
      out.bottom = p;
      out.bottom_z = *z;
      return out;
    }
    recent.push_back({p, *z});
    if (recent.size() > 2) recent.erase(recent.begin());
  }
  return out;
}

// Bisection between a top and a bottom position until closer than the accuracy.
Located Follower::Bisect(Vec2 top, double top_z, Vec2 bottom, double top_ref) {
  Located out;
  out.top_z = top_z;
  while ((bottom - top).norm() > params_.bisection_accuracy && !Exhausted()) {
    const Vec2 mid = 0.5 * (top + bottom);
    const Vec2 aside = top + 0.4 * (bottom - top);
    const auto z = MeasureRetry(mid, aside, MeasurementKind::kBisect);
    // No return, or a higher surface, counts as "not our top".
    if (z && Classify(*z, top_ref) == Side::kTop) {
      top = mid;
      out.top_z = *z;
    } else {
      bottom = mid;
    }
  }
  out.point = 0.5 * (top + bottom);
  return out;
}

bool Follower::NearKnownChain(const Vec2& p, double tolerance) const {
  for (const BreakChain& chain : result_.chains) {
    const size_t n = chain.points.size();
    for (size_t i = 0; i < n; ++i) {
      const size_t j = i + 1 < n ? i + 1 : (chain.closed ? 0 : i);
      if (DistanceToSegment(p, chain.points[i], chain.points[j]) <= tolerance) return true;
    }
  }
  return false;
}

// Distance along the ray from the origin to the first known chain farther than one
// follow step, minus a margin so the march does not find that break again; max_distance
// when none is crossed.
double Follower::RayLimitAtChains(double angle) const {
  const Vec2 o = origin_.head<2>();
  const Vec2 u = Direction(angle);
  double limit = params_.max_distance;
  for (const BreakChain& chain : result_.chains) {
    const size_t n = chain.points.size();
    const size_t edges = chain.closed ? n : n - 1;
    for (size_t i = 0; i < edges; ++i) {
      const Vec2& a = chain.points[i];
      const Vec2& b = chain.points[(i + 1) % n];
      const Vec2 ab = b - a;
      const double denom = Cross(u, ab);
      if (std::abs(denom) < 1e-15) continue;
      const double t = Cross(a - o, ab) / denom;  // along the ray
      const double s = Cross(a - o, u) / denom;   // along the edge
      // Crossings right at the origin (an origin on the edge) do not count.
      if (t > params_.follow_step && s >= 0.0 && s <= 1.0) {
        limit = std::min(limit, t - params_.march_step);
      }
    }
  }
  return limit;
}

}  // namespace binpick::core::breakpoint_internal
