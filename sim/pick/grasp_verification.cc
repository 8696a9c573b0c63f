#include "sim/pick/grasp_verification.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "core/checks.h"
#include "core/geometry/polyline_approximation.h"
#include "sim/pick/execution.h"
#include "sim/pick/gripper_model.h"
#include "sim/sensor/laser_sensor.h"

namespace binpick::sim {

HeightReading LaserHeights(LaserSensor* sensor) {
  return [sensor](const Eigen::Vector2d& xy) -> std::optional<double> {
    if (const auto p = sensor->Measure(xy)) return p->z();
    return std::nullopt;
  };
}

namespace {

std::string Mm(double metres) { return core::FormatNumber(metres * 1e3, 3) + " mm"; }

// Within `margin` of a hole of the silhouette (a closed contour turning clockwise) or inside it.
bool InHole(const core::Silhouette& silhouette, const Eigen::Vector2d& p, double margin) {
  for (const core::Contour& c : silhouette.contours) {
    if (!c.closed || c.points.size() < 3 || core::SignedArea(c) >= 0.0) continue;
    if (core::ContourContains(c, p)) return true;
    for (size_t i = 0; i < c.points.size(); ++i) {
      if (core::DistanceToSegment(p, c.points[i], c.points[(i + 1) % c.points.size()]) <= margin)
        return true;
    }
  }
  return false;
}

// Whether the part's surface rises more than dz above `floor_z` within kBoreReach of `at`,
// on both sides across the walk's direction `along`: the gap is a pocket of one part.
bool ClosedAcross(const Eigen::Vector2d& at, const Eigen::Vector2d& along, double floor_z,
                  double dz, const HeightReading& height) {
  const Eigen::Vector2d across(-along.y(), along.x());
  for (const double side : {-1.0, 1.0}) {
    bool closed = false;
    for (double d = kWalkStep; d <= kBoreReach + 1e-9 && !closed; d += kWalkStep) {
      const std::optional<double> z = height(at + side * d * across);
      closed = z && *z > floor_z + dz;
    }
    if (!closed) return false;
  }
  return true;
}

// The reason a walk from `from` (height from_z) to `to` finds a gap, "" if it finds none.
std::string GapOnWalk(const core::Silhouette& silhouette, const Eigen::Vector2d& from,
                      double from_z, const Eigen::Vector2d& to, double dz,
                      const HeightReading& height) {
  const double length = (to - from).norm();
  if (length < kWalkStep) return "";
  const Eigen::Vector2d along = (to - from) / length;
  const int steps = static_cast<int>(std::ceil(length / kWalkStep));
  std::vector<Eigen::Vector2d> at{from};
  std::vector<double> z{from_z};
  for (int i = 1; i <= steps; ++i) {
    const Eigen::Vector2d p = from + (length * i / steps) * along;
    if (InHole(silhouette, p, kHoleMargin)) continue;
    if (const std::optional<double> reading = height(p)) {
      at.push_back(p);
      z.push_back(*reading);
    }
  }
  // Each reading's depth below the lower of the highest readings before and after it.
  const size_t n = z.size();
  std::vector<double> before(n, -INFINITY), after(n, -INFINITY);
  for (size_t i = 1; i < n; ++i) before[i] = std::max(before[i - 1], z[i - 1]);
  for (size_t i = n - 1; i-- > 0;) after[i] = std::max(after[i + 1], z[i + 1]);
  // Every run of readings deeper than dz is one gap: its deepest reading decides.
  for (size_t i = 0; i < n; ++i) {
    if (std::min(before[i], after[i]) - z[i] <= dz) continue;
    size_t deepest = i;
    for (; i < n && std::min(before[i], after[i]) - z[i] > dz; ++i) {
      if (z[i] < z[deepest]) deepest = i;
    }
    const double depth = std::min(before[deepest], after[deepest]) - z[deepest];
    if (!ClosedAcross(at[deepest], along, z[deepest], dz, height)) {
      return "a gap " + Mm(depth) + " deep at " + Mm((at[deepest] - from).norm()) +
             " from the origin";
    }
  }
  return "";
}

}  // namespace

void ReadingCache::Remember(const Eigen::Vector2d& xy, std::optional<double> z) {
  if (!reusable_ || reusable_(xy)) readings_.push_back({xy, z});
}

std::optional<double> ReadingCache::At(const Eigen::Vector2d& xy) {
  const std::optional<double> z = measure_(xy);
  ++(charged_ == ReadingPurpose::kLanding    ? measured_.landing
     : charged_ == ReadingPurpose::kContacts ? measured_.contacts
     : charged_ == ReadingPurpose::kPalm     ? measured_.palm
                                            : measured_.heights);
  Remember(xy, z);
  return z;
}

PointsByCheck ReadingsByCheck(const ReadingCache& cache, std::int64_t sensor_points) {
  PointsByCheck points = cache.measured();
  points.lift = sensor_points - points.Total();
  return points;
}

std::optional<double> ReadingCache::Near(const Eigen::Vector2d& xy, double radius) {
  const Reading* nearest = nullptr;
  double best = radius * radius;
  for (const Reading& r : readings_) {
    const double d2 = (r.xy - xy).squaredNorm();
    if (d2 <= best) {
      best = d2;
      nearest = &r;
    }
  }
  return nearest != nullptr ? nearest->z : At(xy);
}

HeightReading ReadingCache::Within(double radius) {
  return [this, radius](const Eigen::Vector2d& xy) { return Near(xy, radius); };
}

std::string PalmObstruction(const GripperDef& gripper, const core::Grasp& grasp, double tip_z,
                            const HeightReading& height, double spacing) {
  LandingZone footprint;
  footprint.center_W = grasp.center;
  footprint.theta = grasp.theta;
  footprint.half_size = PalmHalfExtents(gripper) + Eigen::Vector2d::Constant(kPalmCheckMargin);
  footprint.spacing = spacing;
  const double limit = tip_z + gripper.finger_depth - kPalmCheckClearance;
  for (const Eigen::Vector2d& p : core::FarthestFirst(footprint.SamplePoints())) {
    if (const std::optional<double> z = height(p); z && *z > limit) {
      return "something " + Mm(*z - limit) + " above the palm's bottom under its footprint";
    }
  }
  return "";
}

std::string GapToContacts(const core::Silhouette& silhouette, const Eigen::Vector3d& origin,
                          const core::Grasp& grasp, double dz, double inset,
                          const HeightReading& height) {
  for (size_t k = 0; k < grasp.contacts.size(); ++k) {
    const core::Segment2& contact = grasp.contacts[k];
    const Eigen::Vector2d mid = 0.5 * (contact.a + contact.b);
    const Eigen::Vector2d to_center = grasp.center - mid;
    const double length = to_center.norm();
    const Eigen::Vector2d target =
        length > inset ? Eigen::Vector2d(mid + to_center * (inset / length)) : mid;
    const std::string gap = GapOnWalk(silhouette, origin.head<2>(), origin.z(), target, dz, height);
    if (!gap.empty()) return "contact " + std::to_string(k + 1) + ": " + gap;
  }
  return "";
}

}  // namespace binpick::sim
