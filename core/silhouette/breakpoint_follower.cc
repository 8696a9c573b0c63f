// FollowBreakpoints: the Follower's run (the restarts onto a higher part and the outcome),
// the check of its parameters, and the disc around a result.
#include "core/silhouette/breakpoint_follower.h"

#include <algorithm>
#include <string>
#include <vector>

#include "core/checks.h"
#include "core/errors.h"
#include "core/silhouette/follower.h"

namespace binpick::core {
namespace breakpoint_internal {
namespace {

// Numbers in the no-workpiece reasons: 6 significant digits, as the trial records pinned by
// the golden results have them.
std::string ReasonNumber(double x) { return FormatNumber(x, 6); }

}  // namespace

BreakpointResult Follower::Run() {
  ValidateBreakpointParams(params_);
  ThrowUnless(region_.min_W.allFinite() && region_.max_W.allFinite() &&
                  (region_.max_W - region_.min_W).minCoeff() >= 0.0,
              "search region must be finite with min <= max");

  if (!ChooseOrigin()) {
    NoWorkpiece("no return from any of the " + std::to_string(params_.num_random_points) +
                " random points");
    return result_;
  }
  for (;;) {
    result_.origin_W = origin_;
    result_.chains.clear();
    higher_.reset();
    const Vec2 o = origin_.head<2>();
    if (region_.floor_z && origin_.z() < *region_.floor_z + params_.dz) {
      NoWorkpiece("the origin is at floor height (z = " + ReasonNumber(origin_.z()) + ")");
      return result_;
    }
    if (OutsideInterior(o)) {
      NoWorkpiece("the origin (" + ReasonNumber(o.x()) + ", " + ReasonNumber(o.y()) +
                  ") is on the bin wall");
      return result_;
    }

    MarchAround(o);  // steps ii)-vi)
    if (higher_ && result_.restarts < params_.max_restarts) {
      // A part lies over this one: move onto it and start again.
      ++result_.restarts;
      origin_ = *higher_;
      continue;
    }
    break;
  }

  if (result_.chains.empty()) {
    NoWorkpiece("no break within d = " + ReasonNumber(params_.max_distance) +
                " m of the origin: it lies on a surface larger than any part");
    return result_;
  }
  result_.status = BreakpointStatus::kOk;
  ChainsToSilhouette();
  if (result_.chains.empty()) {
    NoWorkpiece("the break chains found do not form a usable silhouette");
    return result_;
  }
  return result_;
}

}  // namespace breakpoint_internal

const char* BreakpointStatusName(BreakpointStatus status) {
  switch (status) {
    case BreakpointStatus::kOk:
      return "ok";
    case BreakpointStatus::kNoWorkpiece:
      return "no_workpiece";
  }
  return "unknown";
}

std::int64_t CountMeasurements(const std::vector<MeasurementRecord>& trace, MeasurementKind kind) {
  return std::count_if(trace.begin(), trace.end(),
                       [kind](const MeasurementRecord& m) { return m.kind == kind; });
}

SearchRegion::Disc DiscAround(const BreakpointResult& result, double margin) {
  SearchRegion::Disc disc;
  std::vector<Vec2> points{result.origin_W.head<2>()};
  for (const BreakChain& chain : result.chains) {
    points.insert(points.end(), chain.points.begin(), chain.points.end());
  }
  Vec2 sum = Vec2::Zero();
  for (const Vec2& p : points) sum += p;
  disc.center_W = sum / static_cast<double>(points.size());
  for (const Vec2& p : points) disc.radius = std::max(disc.radius, (p - disc.center_W).norm());
  disc.radius += margin;
  return disc;
}

void ValidateBreakpointParams(const BreakpointParams& p) {
  constexpr const char* kPrefix = "breakpoint params: ";
  constexpr CheckWording kPositive{kPrefix, " must be a finite number > 0"};
  RequireAtLeast(p.num_random_points, 1, "num_random_points", kPrefix);
  RequireAtLeast(p.max_random_points, 1, "max_random_points", kPrefix);
  RequirePositive(p.dz, "dz", kPositive);
  RequirePositive(p.march_step, "march_step", kPositive);
  RequirePositive(p.follow_step, "follow_step", kPositive);
  RequirePositive(p.max_distance, "max_distance", kPositive);
  RequirePositive(p.bisection_accuracy, "bisection_accuracy", kPositive);
  RequirePositive(p.max_unobserved_sector, "max_unobserved_sector", kPositive);
  RequirePositive(p.max_turn, "max_turn", kPositive);
  RequirePositive(p.turn_step, "turn_step", kPositive);
  RequireNonNegative(p.polyline_tolerance, "polyline_tolerance",
                     {kPrefix, " must be a finite number >= 0"});
  RequireAtLeast(p.min_directions, 1, "min_directions", kPrefix);
  RequireAtLeast(p.max_directions, p.min_directions, "max_directions (>= min_directions)", kPrefix);
  RequireAtLeast(p.max_restarts, 0, "max_restarts", kPrefix);
  RequireAtLeast(p.empty_directions, 1, "empty_directions", kPrefix);
  RequireAtLeast(p.max_measurements, 1, "max_measurements", kPrefix);
  ThrowUnless(p.bisection_accuracy < p.follow_step,
              "breakpoint params: bisection_accuracy (" + FormatNumber(p.bisection_accuracy) +
                  ") must be smaller than follow_step (" + FormatNumber(p.follow_step) + ")");
  ThrowUnless(std::isfinite(p.max_follow_step_ratio) && p.max_follow_step_ratio >= 1.0 &&
                  p.max_follow_step_ratio <= 100.0,
              "breakpoint params: max_follow_step_ratio must be in [1, 100], got " +
                  FormatNumber(p.max_follow_step_ratio));
  RequireNonNegative(p.bracket_probe, "bracket_probe", {kPrefix, " must be a finite number >= 0"});
  ThrowUnless(p.bracket_probe < p.follow_step,
              "breakpoint params: bracket_probe (" + FormatNumber(p.bracket_probe) +
                  ") must be smaller than follow_step (" + FormatNumber(p.follow_step) + ")");
  ThrowUnless(p.max_turn < kPi,
              "breakpoint params: max_turn must be < pi, got " + FormatNumber(p.max_turn));
  ThrowUnless(p.turn_step <= p.max_turn, "breakpoint params: turn_step (" +
                                             FormatNumber(p.turn_step) + ") must be <= max_turn (" +
                                             FormatNumber(p.max_turn) + ")");
}

BreakpointResult FollowBreakpoints(RangeSensor& sensor, const SearchRegion& region,
                                   const BreakpointParams& params, std::uint64_t seed) {
  breakpoint_internal::Follower follower(sensor, region, params, seed);
  return follower.Run();
}

}  // namespace binpick::core
