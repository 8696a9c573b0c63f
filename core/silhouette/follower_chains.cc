// Break-point following, steps iv) to vi): a break followed both ways into a chain, the
// sectors the chains cover seen from the origin, the marches until they cover the circle,
// and the chains made the silhouette's contours.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <optional>
#include <utility>
#include <vector>

#include "core/geometry/polyline_approximation.h"
#include "core/silhouette/follower.h"

namespace binpick::core::breakpoint_internal {
namespace {

double AngleOf(const Vec2& v) { return std::atan2(v.y(), v.x()); }

}  // namespace

// One step of iv). Around the last break point p, on the circle of radius r, the probe
// straight ahead tells on which side the break continues: if it is top, turn away from
// the part (towards the bottom side) until a bottom probe; if bottom, turn towards the
// part until a top probe. A first probe bracket_probe to that side catches a break that
// goes straight on; else the turn goes by turn_step (at follow_step only). The bracket
// [top, bottom] is then bisected. nullopt when no bracket is found within max_turn, when
// a longer step's prediction fails, or when a higher part was met.
std::optional<Located> Follower::NextBreak(const Vec2& p, double heading, int side, double r,
                                           double* top_ref) {
  struct Probe {
    Vec2 q;
    Side side;
  };
  // A probe is top, bottom (including a higher surface) or unknown (no return twice).
  auto probe = [&](double turn) -> std::optional<Probe> {
    const double a = heading + side * turn;
    const Vec2 q = p + r * Direction(a);
    const Vec2 aside = p + r * Direction(a + side * 0.25 * params_.turn_step);
    const auto z = MeasureRetry(q, aside, MeasurementKind::kFollow);
    if (!z) return std::nullopt;
    const Side s = Classify(*z, *top_ref);
    if (s == Side::kTop) *top_ref += 0.5 * (*z - *top_ref);
    if (s == Side::kHigher && !higher_ && result_.restarts < params_.max_restarts && !Bounding(q)) {
      // Confirm with a second reading a little farther on before moving the origin.
      const Vec2 q2 = p + 1.25 * r * Direction(a);
      const auto z2 = MeasureZ(q2, MeasurementKind::kFollow);
      if (z2 && Classify(*z2, *top_ref) == Side::kHigher) higher_ = Vec3(q2.x(), q2.y(), *z2);
    }
    return Probe{q, s == Side::kTop ? Side::kTop : Side::kBottom};
  };
  // Straight ahead; when that gives nothing, one step towards the part.
  int k0 = 0;
  std::optional<Probe> ahead = probe(0.0);
  if (!ahead && !higher_) ahead = probe(params_.turn_step * (k0 = 1));
  if (higher_ || !ahead) return std::nullopt;
  std::optional<Probe> top, bottom;
  const int dir = ahead->side == Side::kTop ? -1 : 1;
  (ahead->side == Side::kTop ? top : bottom) = ahead;
  if (params_.bracket_probe > 0.0 && !Exhausted()) {
    const double near_turn = 2.0 * std::asin(std::min(1.0, 0.5 * params_.bracket_probe / r));
    const std::optional<Probe> near = probe(k0 * params_.turn_step + dir * near_turn);
    if (higher_) return std::nullopt;
    if (near) (near->side == Side::kTop ? top : bottom) = near;
    // A longer step than follow_step is only worth it while the break goes straight on:
    // otherwise give up here and let the caller look again at follow_step.
    if (r > params_.follow_step && !(top && bottom)) return std::nullopt;
  }
  // The turn by turn_step; unknown probes are skipped.
  const int max_k = static_cast<int>(std::floor(params_.max_turn / params_.turn_step + 1e-9));
  for (int k = k0 + dir; std::abs(k) <= max_k && !(top && bottom) && !Exhausted(); k += dir) {
    const std::optional<Probe> next = probe(k * params_.turn_step);
    if (higher_) return std::nullopt;
    if (next) (next->side == Side::kTop ? top : bottom) = next;
  }
  if (!top || !bottom) return std::nullopt;
  return Bisect(top->q, *top_ref, bottom->q, *top_ref);
}

// Step iv) in one direction: break point after break point, the step adapted to the
// break's turns (NextFollowStep). Ends when no break point is found (at follow_step),
// when the chain closes, meets a known chain, leaves the disc of radius d or the budget
// is spent.
std::vector<Vec2> Follower::FollowOneWay(const Located& start, double heading, int side,
                                         const std::vector<Vec2>& forward, bool* closed) {
  std::vector<Vec2> points;
  const double base = params_.follow_step;
  const Vec2 o = origin_.head<2>();
  Vec2 p = start.point;
  double top_ref = start.top_z;
  double travelled = 0.0;
  double r = base;
  bool measured_heading = false;  // the first heading is a guess from the march
  while (!Exhausted()) {
    double ref = top_ref;
    const std::optional<Located> next = NextBreak(p, heading, side, r, &ref);
    if (higher_) return points;
    const double step = next ? (next->point - p).norm() : 0.0;
    if (!next || step < 0.25 * r) {  // none found, or stuck (noise)
      if (r > base) {
        r = base;  // a long step may have missed a turn: look again close by
        continue;
      }
      return points;
    }
    const double new_heading = AngleOf(next->point - p);
    const double turn = std::abs(std::remainder(new_heading - heading, kTwoPi));
    // A sloping top changes height along the break: keep the step short enough that the
    // change over it stays within a quarter of dz, so top and bottom stay told apart.
    const double slope = std::abs(next->top_z - top_ref) / step;
    const double level_r = std::max(base, 0.25 * params_.dz / std::max(slope, 1e-9));
    const double next_r =
        measured_heading ? std::min(NextFollowStep(r, turn, params_), level_r) : r;
    // A long step that turned a corner, or met a slope too steep for it: take it short.
    if (r > base && next_r == base) {
      r = base;
      continue;
    }
    top_ref = ref;
    // Closure: back at the start after going round.
    if (side > 0 && travelled > 3.0 * base &&
        DistanceToSegment(start.point, p, next->point) < 0.5 * base) {
      *closed = true;
      return points;
    }
    if ((next->point - o).norm() > params_.max_distance) return points;
    // Met a known chain, the other half of this one, or itself.
    if (NearKnownChain(next->point, 0.5 * base)) return points;
    for (size_t i = 0; i + 1 < forward.size(); ++i) {
      if (DistanceToSegment(next->point, forward[i], forward[i + 1]) < 0.5 * base) return points;
    }
    for (size_t i = 0; i + 3 < points.size(); ++i) {
      if (DistanceToSegment(next->point, points[i], points[i + 1]) < 0.5 * base) return points;
    }
    heading = new_heading;
    measured_heading = true;
    r = next_r;
    travelled += step;
    p = next->point;
    top_ref += 0.5 * (next->top_z - top_ref);
    points.push_back(p);
  }
  return points;
}

// Sector of directions, seen from the origin, that a chain covers: the range of its
// unwrapped polar angles; the whole circle when it winds round the origin.
Arc Follower::ChainArc(const BreakChain& chain) const {
  const Vec2 o = origin_.head<2>();
  double angle = AngleOf(chain.points.front() - o);
  double lo = angle, hi = angle;
  const size_t n = chain.points.size();
  const size_t steps = chain.closed ? n : n - 1;
  for (size_t i = 0; i < steps; ++i) {
    const Vec2 a = chain.points[i] - o;
    const Vec2 b = chain.points[(i + 1) % n] - o;
    angle += std::atan2(Cross(a, b), a.dot(b));
    lo = std::min(lo, angle);
    hi = std::max(hi, angle);
  }
  if (hi - lo >= kTwoPi - 1e-9) return {0.0, kTwoPi};
  // A closed outer contour (counter-clockwise: the part on its left is inside) that the
  // origin lies on, within a step, also surrounds it: every direction is observed.
  if (chain.closed) {
    double area2 = 0.0;
    for (size_t i = 0; i < n; ++i) area2 += Cross(chain.points[i], chain.points[(i + 1) % n]);
    bool near = false;
    for (size_t i = 0; i < n && !near; ++i) {
      near =
          DistanceToSegment(o, chain.points[i], chain.points[(i + 1) % n]) <= params_.follow_step;
    }
    if (area2 > 0.0 && near) return {0.0, kTwoPi};
  }
  return {lo, hi - lo};
}

void Follower::MarchAround(const Vec2& o) {
  std::vector<Arc> observed;    // sectors covered by chains and single directions
  std::vector<Arc> directions;  // the marched directions alone
  double angle = kTwoPi * Random01();
  for (int marches = 0; marches < params_.max_directions && !Exhausted(); ++marches) {
    const double limit = RayLimitAtChains(angle);
    const MarchResult march = March(angle, limit);
    if (march.outcome == Outcome::kHigher && result_.restarts < params_.max_restarts) {
      higher_ = march.higher;
      break;
    }
    observed.push_back({angle, 0.0});
    directions.push_back({angle, 0.0});
    if (march.outcome != Outcome::kBreak && result_.chains.empty() &&
        marches + 1 >= params_.empty_directions) {
      break;  // nothing within d this many times: a surface larger than any part
    }
    if (march.outcome == Outcome::kBreak && !FollowBreak(march, angle, o, &observed)) break;
    // Step vi): enough directions observed?
    const Arc gap = LargestGap(observed);
    if (gap.length <= params_.max_unobserved_sector) {
      if (marches + 1 >= params_.min_directions) break;
      const Arc dir_gap = LargestGap(directions);  // look between the marches
      angle = dir_gap.start + 0.5 * dir_gap.length;
    } else {
      angle = gap.start + 0.5 * gap.length;
    }
  }
}

bool Follower::FollowBreak(const MarchResult& march, double angle, const Vec2& o,
                           std::vector<Arc>* observed) {
  const Located first = Bisect(march.top, march.top_z, march.bottom, march.top_z);
  if (!NearKnownChain(first.point, params_.follow_step) &&
      (first.point - o).norm() <= params_.max_distance) {
    // Step iv): the break, part on the left: heading = march direction turned left.
    bool closed = false;
    const double heading = angle + 0.5 * M_PI;
    std::vector<Vec2> fwd = FollowOneWay(first, heading, +1, {}, &closed);
    BreakChain chain;
    if (!higher_ && !closed) {
      std::vector<Vec2> with_start{first.point};
      with_start.insert(with_start.end(), fwd.begin(), fwd.end());
      bool unused = false;
      std::vector<Vec2> back = FollowOneWay(first, heading + M_PI, -1, with_start, &unused);
      chain.points.assign(back.rbegin(), back.rend());
    }
    if (higher_) return false;
    chain.points.push_back(first.point);
    chain.points.insert(chain.points.end(), fwd.begin(), fwd.end());
    // Two ends that almost meet (a sharp corner the turn could not take) close too.
    if (!closed && chain.points.size() >= 4 &&
        (chain.points.front() - chain.points.back()).norm() < 2.0 * params_.follow_step) {
      closed = true;
    }
    chain.closed = closed;
    if (chain.points.size() >= 2) {
      observed->push_back(ChainArc(chain));
      result_.chains.push_back(std::move(chain));
    }
  }
  return true;
}

void Follower::ChainsToSilhouette() {
  // Closed chains first, largest first (the outer contour leads), then open ones.
  auto area = [](const BreakChain& c) {
    double a = 0.0;
    for (size_t i = 0; i < c.points.size(); ++i) {
      a += Cross(c.points[i], c.points[(i + 1) % c.points.size()]);
    }
    return c.closed ? std::abs(a) : -1.0;
  };
  std::stable_sort(result_.chains.begin(), result_.chains.end(),
                   [&](const BreakChain& a, const BreakChain& b) { return area(a) > area(b); });
  // Polylines: corners put back, then fitted. A contour that would cross itself or an
  // earlier one falls back to the plain subsequence of break points, else is dropped.
  std::vector<BreakChain> kept_chains;
  for (BreakChain& chain : result_.chains) {
    Contour contour;
    contour.closed = chain.closed;
    const std::vector<Vec2> refined = RefineCorners(
        chain.points, chain.closed, params_.corner_min_turn, 1.5 * params_.follow_step);
    contour.points =
        FitPolyline(refined, params_.polyline_tolerance, chain.closed, params_.follow_step);
    if (!UsableContour(contour, result_.silhouette.contours)) {
      contour.points = ApproximatePolyline(chain.points, params_.polyline_tolerance, chain.closed);
    }
    if (!UsableContour(contour, result_.silhouette.contours)) continue;
    result_.silhouette.contours.push_back(std::move(contour));
    kept_chains.push_back(std::move(chain));
  }
  result_.chains = std::move(kept_chains);
}

}  // namespace binpick::core::breakpoint_internal
