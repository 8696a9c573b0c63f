// Over 500 lines: the Follower class's state is private to this file; a split would put it in a
// header.
#include "core/silhouette/breakpoint_follower.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <utility>

#include "core/checks.h"
#include "core/errors.h"
#include "core/geometry/polyline_approximation.h"
#include "core/silhouette/heightmap.h"

namespace binpick::core {
namespace {

constexpr double kTwoPi = 2.0 * M_PI;

// Angle in [0, 2 pi).
double Positive(double angle) {
  double a = std::fmod(angle, kTwoPi);
  if (a < 0.0) a += kTwoPi;
  return a;
}

double AngleOf(const Vec2& v) { return std::atan2(v.y(), v.x()); }

// Numbers in the no-workpiece reasons: 6 significant digits, as the trial records pinned by
// the golden results have them.
std::string ReasonNumber(double x) { return FormatNumber(x, 6); }

// An arc of directions seen from the origin: [start, start + length], length in [0, 2pi].
struct Arc {
  double start = 0.0;
  double length = 0.0;
};

// The largest gap between the arcs, as an arc; length 0 when they cover the circle.
// With no arcs at all the whole circle is the gap.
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

// A contour the planner accepts (see NormalizeSilhouette): enough distinct points, area
// if closed, no edge meeting a non-adjacent edge of itself or any edge of `others`.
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

// Band inside the bin's inner walls treated as the wall (see Follower::NearWall).
constexpr double kWallBand = 0.005;

enum class Side { kTop, kBottom, kHigher };

// Puts back the corners that chords between break points cut off. Between points i and
// i+1, a corner is where the lines (i-1, i) and (i+1, i+2) turn by more than min_turn
// while the chain is straight (turns under min_turn / 2) just before and just after, so
// an arc, which turns a little at every point, is left alone. The corner is the lines'
// intersection, if it lies beyond i, before i+1 and within `step` of both.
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

// One located break point: the final bracket's top and bottom samples.
struct Located {
  Vec2 point = Vec2::Zero();
  double top_z = 0.0;
};

class Follower {
 public:
  Follower(RangeSensor& sensor, const SearchRegion& region, const BreakpointParams& params,
           std::uint64_t seed)
      : sensor_(sensor), region_(region), params_(params), seed_(seed) {}

  BreakpointResult Run();

 private:
  // Outcome of one march (step iii) or one chain (step iv).
  enum class Outcome { kNone, kBreak, kHigher };

  struct MarchResult {
    Outcome outcome = Outcome::kNone;
    Vec2 top = Vec2::Zero();
    double top_z = 0.0;
    Vec2 bottom = Vec2::Zero();
    double bottom_z = 0.0;
    Vec3 higher = Vec3::Zero();  // the higher surface found, for kHigher
  };

  std::optional<double> MeasureZ(const Vec2& target, MeasurementKind kind);
  bool Exhausted() const { return result_.measurements >= params_.max_measurements; }
  double Random01() { return UnitDouble(SplitMix64(seed_ ^ SplitMix64(random_index_++))); }

  // Classifies a height against the local top height (see the header: dz / 2 below the
  // top is still top; more than dz above it is a higher surface).
  Side Classify(double z, double top_ref) const {
    if (z > top_ref + params_.dz) return Side::kHigher;
    return z >= top_ref - 0.5 * params_.dz ? Side::kTop : Side::kBottom;
  }

  // Measures `target`, retrying once a little aside on no return; nullopt when both fail.
  std::optional<double> MeasureRetry(const Vec2& target, const Vec2& aside, MeasurementKind kind);

  // Outside the bin's inner rectangle: the wall. A wall is higher than any part, but it
  // bounds the part leaning on it rather than being a part to isolate.
  bool OutsideInterior(const Vec2& p) const {
    return region_.interior_min_W && region_.interior_max_W &&
           ((p - *region_.interior_min_W).minCoeff() < 0.0 ||
            (*region_.interior_max_W - p).minCoeff() < 0.0);
  }
  bool Excluded(const Vec2& p) const {
    for (const SearchRegion::Disc& d : region_.excluded) {
      if ((p - d.center_W).norm() <= d.radius) return true;
    }
    return false;
  }
  // Within kWallBand of the wall or beyond: a reading there can be the wall's top (the
  // spot is not a point, and a height map interpolates).
  bool NearWall(const Vec2& p) const {
    return region_.interior_min_W && region_.interior_max_W &&
           ((p - *region_.interior_min_W).minCoeff() < kWallBand ||
            (*region_.interior_max_W - p).minCoeff() < kWallBand);
  }
  // A higher surface here bounds the part instead of becoming the origin.
  bool Bounding(const Vec2& p) const { return NearWall(p) || Excluded(p); }

  bool ChooseOrigin();
  MarchResult March(double angle, double limit);
  Located Bisect(Vec2 top, double top_z, Vec2 bottom, double top_ref);
  // Follows from `start` with the part on the left (side = +1) or right (side = -1);
  // returns the points after `start`. Sets higher_ on meeting a higher surface.
  std::vector<Vec2> FollowOneWay(const Located& start, double heading, int side,
                                 const std::vector<Vec2>& forward, bool* closed);
  bool NearKnownChain(const Vec2& p, double tolerance) const;
  double RayLimitAtChains(double angle) const;
  Arc ChainArc(const BreakChain& chain) const;
  void NoWorkpiece(const std::string& reason);
  // Steps ii)-vi) around the origin o: marches until the observed sectors cover the circle;
  // a higher part met on the way is left in higher_.
  void MarchAround(const Vec2& o);
  // Step iv) on the break a march in direction `angle` found: its chain, followed both
  // ways, appended to the chains and its sector to `observed`. False when a higher part was
  // met while following (higher_ set).
  bool FollowBreak(const MarchResult& march, double angle, const Vec2& o,
                   std::vector<Arc>* observed);
  // The chains sorted (closed first, largest first) and turned into the silhouette's
  // contours; chains without a usable contour are dropped.
  void ChainsToSilhouette();

  RangeSensor& sensor_;
  SearchRegion region_;
  BreakpointParams params_;
  std::uint64_t seed_;
  std::uint64_t random_index_ = 0;
  BreakpointResult result_;
  Vec3 origin_ = Vec3::Zero();
  std::optional<Vec3> higher_;  // set when a higher surface was met (isolate the upper)
};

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

// Step iv) in one direction. Around the last break point P, on the circle of radius
// follow_step, the probe straight ahead tells on which side the break continues: if it
// is top, turn away from the part (towards the bottom side) until a bottom probe; if
// bottom, turn towards the part until a top probe. The bracket [top, bottom] is then
// bisected. Ends when no bracket is found within max_turn, when the chain closes, meets
// a known chain, leaves the disc of radius d or the budget is spent.
std::vector<Vec2> Follower::FollowOneWay(const Located& start, double heading, int side,
                                         const std::vector<Vec2>& forward, bool* closed) {
  std::vector<Vec2> points;
  const double r = params_.follow_step;
  const Vec2 o = origin_.head<2>();
  Vec2 p = start.point;
  double top_ref = start.top_z;
  double travelled = 0.0;
  const int max_k = static_cast<int>(std::floor(params_.max_turn / params_.turn_step + 1e-9));
  while (!Exhausted()) {
    // Probe ahead, then turn: towards the bottom (away from the part) if ahead is top.
    struct Probe {
      Vec2 q;
      Side side;
    };
    // A probe is top, bottom (including a higher surface) or unknown (no return twice).
    auto probe = [&](int k) -> std::optional<Probe> {
      const double a = heading + side * k * params_.turn_step;
      const Vec2 q = p + r * Direction(a);
      const Vec2 aside = p + r * Direction(a + side * 0.25 * params_.turn_step);
      const auto z = MeasureRetry(q, aside, MeasurementKind::kFollow);
      if (!z) return std::nullopt;
      const Side s = Classify(*z, top_ref);
      if (s == Side::kTop) top_ref += 0.5 * (*z - top_ref);
      if (s == Side::kHigher && !higher_ && result_.restarts < params_.max_restarts &&
          !Bounding(q)) {
        // Confirm with a second reading a little farther on before moving the origin.
        const Vec2 q2 = p + 1.25 * r * Direction(a);
        const auto z2 = MeasureZ(q2, MeasurementKind::kFollow);
        if (z2 && Classify(*z2, top_ref) == Side::kHigher) higher_ = Vec3(q2.x(), q2.y(), *z2);
      }
      return Probe{q, s == Side::kTop ? Side::kTop : Side::kBottom};
    };
    // Straight ahead; when that gives nothing, one step towards the part.
    int k0 = 0;
    std::optional<Probe> ahead = probe(0);
    if (!ahead && !higher_) ahead = probe(k0 = 1);
    if (higher_) return points;
    if (!ahead) return points;
    std::optional<Probe> top, bottom;
    // Turn away from the part after a top probe, towards it after a bottom one; unknown
    // probes are skipped.
    const int dir = ahead->side == Side::kTop ? -1 : 1;
    (ahead->side == Side::kTop ? top : bottom) = ahead;
    for (int k = k0 + dir; std::abs(k) <= max_k && !(top && bottom) && !Exhausted(); k += dir) {
      const std::optional<Probe> next = probe(k);
      if (higher_) return points;
      if (!next) continue;
      (next->side == Side::kTop ? top : bottom) = next;
    }
    if (!top || !bottom) return points;  // no break point found: the chain ends here
    const Located next = Bisect(top->q, top_ref, bottom->q, top_ref);
    const double step = (next.point - p).norm();
    if (step < 0.25 * r) return points;  // stuck (noise): end rather than loop
    // Closure: back at the start after going round.
    const Vec2 first = start.point;
    if (side > 0 && travelled > 3.0 * r && DistanceToSegment(first, p, next.point) < 0.5 * r) {
      *closed = true;
      return points;
    }
    if ((next.point - o).norm() > params_.max_distance) return points;
    // Met a known chain, the other half of this one, or itself.
    if (NearKnownChain(next.point, 0.5 * r)) return points;
    for (size_t i = 0; i + 1 < forward.size(); ++i) {
      if (DistanceToSegment(next.point, forward[i], forward[i + 1]) < 0.5 * r) return points;
    }
    for (size_t i = 0; i + 3 < points.size(); ++i) {
      if (DistanceToSegment(next.point, points[i], points[i + 1]) < 0.5 * r) return points;
    }
    heading = AngleOf(next.point - p);
    travelled += step;
    p = next.point;
    top_ref += 0.5 * (next.top_z - top_ref);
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

}  // namespace

const char* BreakpointStatusName(BreakpointStatus status) {
  switch (status) {
    case BreakpointStatus::kOk:
      return "ok";
    case BreakpointStatus::kNoWorkpiece:
      return "no_workpiece";
  }
  return "unknown";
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
  ThrowUnless(p.max_turn < kPi,
              "breakpoint params: max_turn must be < pi, got " + FormatNumber(p.max_turn));
  ThrowUnless(p.turn_step <= p.max_turn, "breakpoint params: turn_step (" +
                                             FormatNumber(p.turn_step) + ") must be <= max_turn (" +
                                             FormatNumber(p.max_turn) + ")");
}

BreakpointResult FollowBreakpoints(RangeSensor& sensor, const SearchRegion& region,
                                   const BreakpointParams& params, std::uint64_t seed) {
  Follower follower(sensor, region, params, seed);
  return follower.Run();
}

}  // namespace binpick::core
