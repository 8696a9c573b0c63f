// Internal to break-point following (users include core/silhouette/breakpoint_follower.h):
// the Follower that runs the paper's steps for one FollowBreakpoints call, and the geometry
// it needs. Its files, in the order of the steps: follower_march.cc (i: the origin; iii: a
// march and the bisection of a break), follower_chains.cc (iv-vi: a break followed both
// ways into a chain, the observed sectors, the chains made contours), breakpoint_follower.cc
// (Run: the restarts and the outcome), follower_geometry.cc (arcs, corners, usable contours).
#pragma once

#include <cmath>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "core/silhouette/breakpoint_follower.h"
#include "core/silhouette/heightmap.h"

namespace binpick::core::breakpoint_internal {

constexpr double kTwoPi = 2.0 * M_PI;

// An arc of directions seen from the origin: [start, start + length], length in [0, 2pi].
struct Arc {
  double start = 0.0;
  double length = 0.0;
};

// The largest gap between the arcs, as an arc; length 0 when they cover the circle.
// With no arcs at all the whole circle is the gap.
Arc LargestGap(const std::vector<Arc>& arcs);

// A contour the planner accepts (see NormalizeSilhouette): enough distinct points, area
// if closed, no edge meeting a non-adjacent edge of itself or any edge of `others`.
bool UsableContour(const Contour& c, const std::vector<Contour>& others);

// Band inside the bin's inner walls treated as the wall (see Follower::NearWall).
constexpr double kWallBand = 0.005;

enum class Side { kTop, kBottom, kHigher };

// Puts back the corners that chords between break points cut off. Between points i and
// i+1, a corner is where the lines (i-1, i) and (i+1, i+2) turn by more than min_turn
// while the chain is straight (turns under min_turn / 2) just before and just after, so
// an arc, which turns a little at every point, is left alone. The corner is the lines'
// intersection, if it lies beyond i, before i+1 and within `step` of both.
std::vector<Vec2> RefineCorners(const std::vector<Vec2>& p, bool closed, double min_turn,
                                double step);

// The follow step after a step of length r whose chord turned by `turn` (radians) from
// the one before: doubled (up to max_follow_step_ratio x follow_step) while the break is
// straight (turn <= corner_min_turn / 2, the straightness RefineCorners assumes), halved
// on a bend, follow_step after a corner (turn > corner_min_turn).
double NextFollowStep(double r, double turn, const BreakpointParams& params);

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
  // The next break point around p at distance r (see follower_chains.cc); updates the
  // local top height.
  std::optional<Located> NextBreak(const Vec2& p, double heading, int side, double r,
                                   double* top_ref);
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

}  // namespace binpick::core::breakpoint_internal
