#include "sim/pick/lift_check.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include "core/checks.h"

namespace binpick::sim {

bool HandFootprint::Covers(const Eigen::Vector2d& p_W, double margin) const {
  const Eigen::Vector2d u(std::cos(theta), std::sin(theta));
  const Eigen::Vector2d n(-u.y(), u.x());
  const Eigen::Vector2d d = p_W - center_W;
  return std::abs(d.dot(u)) <= half_extents.x() + margin &&
         std::abs(d.dot(n)) <= half_extents.y() + margin;
}

std::vector<LiftProbe> SelectLiftProbes(const core::BreakpointResult& search,
                                        const core::Silhouette& outline,
                                        const HandFootprint& hand,
                                        const LiftProbeOptions& options) {
  const Eigen::Vector2d origin = search.origin_W.head<2>();
  const double top_z = search.origin_W.z();
  // Under the hand, the origin is hidden, and what lies round it may be another part.
  if (hand.Covers(origin, options.hand_margin)) return {};
  // The origin's side of the closed contours: inside the outline, or outside them all when
  // only its holes closed, or when the closed one is a neighbour traced beside the origin.
  const bool origin_inside = core::SilhouetteContains(outline, origin);
  std::vector<std::pair<double, LiftProbe>> candidates;
  for (const core::MeasurementRecord& m : search.trace) {
    if (!m.p_WS) continue;
    const Eigen::Vector2d xy = m.target_W;
    const double distance = (xy - origin).norm();
    if (std::abs(m.p_WS->z() - top_z) > options.dz || distance > options.max_distance) continue;
    if (core::SilhouetteContains(outline, xy) != origin_inside) continue;
    if (core::DistanceToOutline(outline, xy) <= options.outline_tolerance) continue;
    if (hand.Covers(xy, options.hand_margin)) continue;
    candidates.push_back({distance, LiftProbe{xy, m.p_WS->z()}});
  }
  // Nearest first; ties (a point measured twice) keep the trace's order.
  std::stable_sort(candidates.begin(), candidates.end(),
                   [](const auto& a, const auto& b) { return a.first < b.first; });
  std::vector<LiftProbe> probes;
  for (const auto& candidate : candidates) {
    if (static_cast<int>(probes.size()) >= options.count) break;
    const LiftProbe& probe = candidate.second;  // a lambda cannot capture a binding in C++17
    // The readings round the origin are dense (the random point, the marches' starts):
    // probes that close would tell one thing several times.
    const bool near = std::any_of(probes.begin(), probes.end(), [&](const LiftProbe& p) {
      return (p.xy_W - probe.xy_W).norm() < options.spacing;
    });
    if (!near) probes.push_back(probe);
  }
  return probes;
}

LiftReading ReadLift(const std::vector<LiftProbe>& probes, double lift,
                     const HeightReading& height) {
  LiftReading reading;
  reading.lift = lift;
  std::vector<std::pair<double, double>> read;  // (old height, change) of each reading
  for (const LiftProbe& probe : probes) {
    const std::optional<double> z = height(probe.xy_W);
    const double change = z ? *z - probe.z_before : 0.0;
    if (z) read.push_back({probe.z_before, change});
    if (!z) {
      ++reading.unread;
    } else if (change >= kRoseFraction * lift) {
      ++reading.rose;
      if (change >= kFullRiseFraction * lift) ++reading.rose_fully;
    } else if (change <= -kRoseFraction * lift) {
      ++reading.left;
    } else if (std::abs(change) <= kStayedTolerance) {
      ++reading.stayed;
    } else {
      ++reading.moved;
      if (change > 0.0) ++reading.moved_up;
    }
  }
  double top = -std::numeric_limits<double>::infinity();
  for (const auto& r : read) top = std::max(top, r.first);
  for (const auto& r : read) {
    if (r.first < top - kTopBand) continue;
    ++reading.top_read;
    if (r.second < -kStayedTolerance) ++reading.top_sank;
  }
  return reading;
}

namespace {

// Most of the probes read at the top sank (a tie is no majority, as for the risen probes).
bool TopSank(const LiftReading& reading) {
  return reading.top_read >= kMinLiftProbesRead && 2 * reading.top_sank > reading.top_read;
}

}  // namespace

LiftVerdict JudgeLift(const LiftReading& reading, bool last_look) {
  const int read = reading.Read();
  if (read < kMinLiftProbesRead) return LiftVerdict::kHolds;
  if (TopSank(reading)) return LiftVerdict::kPutBack;  // a part in the hand cannot sink
  if (2 * reading.rose >= read) {
    // Risen, but most of them by less than kFullRiseFraction of the lift: a part that
    // pivots in the fingers, or one riding on the neighbour the hand lifted from under it.
    // The part in the hand goes on rising with it; another look higher up tells them apart.
    const bool partly = 2 * reading.rose_fully < read;
    return !last_look && partly ? LiftVerdict::kLookAgain : LiftVerdict::kHolds;
  }
  return !last_look && reading.moved_up > 0 ? LiftVerdict::kLookAgain : LiftVerdict::kPutBack;
}

std::function<LiftAnswer(const mjData&, double lift, bool last_look)> MakeLiftCheck(
    std::vector<LiftProbe> probes, LaserSensor* sensor) {
  return [sensor, probes = std::move(probes)](const mjData&, double lift,
                                              bool last_look) -> LiftAnswer {
    sensor->UpdateScene();  // the hand and what it holds have moved
    const LiftReading reading = ReadLift(probes, lift, LaserHeights(sensor));
    LiftAnswer answer{JudgeLift(reading, last_look), ""};
    if (answer.verdict == LiftVerdict::kPutBack) answer.reason = LiftCheckReason(reading);
    return answer;
  };
}

std::string LiftCheckReason(const LiftReading& reading) {
  const std::string fell =
      reading.left > 0 ? ", " + std::to_string(reading.left) + " fell away" : std::string();
  const std::string sank = TopSank(reading)
                               ? ", " + std::to_string(reading.top_sank) + " of the " +
                                     std::to_string(reading.top_read) + " highest sank"
                               : std::string();
  return "lift check: " + std::to_string(reading.rose) + " of the " +
         std::to_string(reading.Read()) + " readings next to the origin rose with the hand" +
         fell + sank + " (lifted " + core::FormatNumber(reading.lift * 1e3, 3) + " mm); put back";
}

}  // namespace binpick::sim
