// Over 500 lines: the break-point follower's scenes share this file's height-map painters and
// checks.
#include "core/silhouette/breakpoint_follower.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "core/errors.h"
#include "core/geometry/polyline_approximation.h"
#include "core/silhouette/follower.h"
#include "core/silhouette/heightmap.h"

namespace binpick::core {
namespace {

using Rings = std::vector<std::vector<Vec2>>;

std::vector<Vec2> Rectangle(const Vec2& centre, double w, double h, double angle) {
  std::vector<Vec2> out;
  const Vec2 u = Direction(angle), v = LeftNormal(angle);
  for (const auto& [a, b] : {std::pair{-1, -1}, {1, -1}, {1, 1}, {-1, 1}}) {
    out.push_back(centre + 0.5 * w * a * u + 0.5 * h * b * v);
  }
  return out;
}

std::vector<Vec2> Circle(const Vec2& centre, double radius, int n = 180) {
  std::vector<Vec2> out;
  for (int i = 0; i < n; ++i) out.push_back(centre + radius * Direction(2.0 * M_PI * i / n));
  return out;
}

// Floor at z = 0 over [-0.2, 0.2]^2 with 1 mm cells.
HeightMap Floor(double half = 0.2, double cell = 0.001) {
  const int n = static_cast<int>(std::lround(2.0 * half / cell)) + 1;
  return MakeFlatHeightMap(cell, Vec2(-half, -half), n, n, 0.0);
}

SearchRegion RegionOf(const HeightMap& map) {
  SearchRegion region;
  region.min_W = map.origin_W;
  region.max_W = map.Node(map.cols - 1, map.rows - 1);
  return region;
}

// IoU by sampling the centres of a 1 mm grid over the bounding box of both regions (off
// the millimetre lines the test shapes are drawn on, so no ties): the closed contours of
// the silhouette (even-odd) against the true rings. Independent of the eval/ scorer.
double RasterIoU(const Silhouette& s, const Rings& truth) {
  Rings found;
  for (const Contour& c : s.contours) {
    if (c.closed) found.push_back(c.points);
  }
  Vec2 lo = Vec2::Constant(1e9), hi = Vec2::Constant(-1e9);
  for (const Rings* rings : {static_cast<const Rings*>(&found), &truth}) {
    for (const auto& ring : *rings) {
      for (const Vec2& p : ring) {
        lo = lo.cwiseMin(p);
        hi = hi.cwiseMax(p);
      }
    }
  }
  const double cell = 0.001;
  long inter = 0, uni = 0;
  for (double y = std::floor(lo.y() / cell) * cell + 0.5 * cell; y < hi.y(); y += cell) {
    for (double x = std::floor(lo.x() / cell) * cell + 0.5 * cell; x < hi.x(); x += cell) {
      const bool a = InsideRings(found, {x, y});
      const bool b = InsideRings(truth, {x, y});
      inter += (a && b) ? 1 : 0;
      uni += (a || b) ? 1 : 0;
    }
  }
  return uni == 0 ? 0.0 : static_cast<double>(inter) / static_cast<double>(uni);
}

double SignedArea(const std::vector<Vec2>& p) {
  double a = 0.0;
  for (size_t i = 0; i < p.size(); ++i) a += Cross(p[i], p[(i + 1) % p.size()]);
  return 0.5 * a;
}

// Largest distance from a break point to the nearest edge of the true rings.
double MaxDistanceToTruth(const BreakpointResult& r, const Rings& truth) {
  double worst = 0.0;
  for (const BreakChain& chain : r.chains) {
    for (const Vec2& p : chain.points) {
      double best = 1e9;
      for (const auto& ring : truth) {
        for (size_t i = 0; i < ring.size(); ++i) {
          best = std::min(best, DistanceToSegment(p, ring[i], ring[(i + 1) % ring.size()]));
        }
      }
      worst = std::max(worst, best);
    }
  }
  return worst;
}

BreakpointResult Extract(const HeightMap& map, std::uint64_t seed,
                         const HeightMapSensorOptions& options = {},
                         const BreakpointParams& params = {}) {
  HeightMapSensor sensor(map, options);
  // Random points over the middle of the map, where the parts are.
  SearchRegion region;
  region.min_W = Vec2(-0.12, -0.12);
  region.max_W = Vec2(0.12, 0.12);
  return FollowBreakpoints(sensor, region, params, seed);
}

// Checks shared by the closed-silhouette scenes: status, one closed CCW outer contour
// per true outer ring, IoU, break points on the true outline, measurement count.
void ExpectGoodSilhouette(const BreakpointResult& r, const Rings& truth, double min_iou,
                          double max_dist, std::int64_t max_measurements, const std::string& what) {
  ASSERT_EQ(r.status, BreakpointStatus::kOk) << what << ": " << r.reason;
  ASSERT_FALSE(r.silhouette.contours.empty()) << what;
  for (const Contour& c : r.silhouette.contours) EXPECT_TRUE(c.closed) << what;
  // Closed contours come largest first: the first is the outer one, counter-clockwise.
  EXPECT_GT(SignedArea(r.silhouette.contours[0].points), 0.0) << what << ": outer must be CCW";
  for (size_t i = 1; i < r.silhouette.contours.size(); ++i) {
    EXPECT_LE(std::abs(SignedArea(r.silhouette.contours[i].points)),
              std::abs(SignedArea(r.silhouette.contours[0].points)))
        << what;
  }
  EXPECT_GE(RasterIoU(r.silhouette, truth), min_iou) << what;
  EXPECT_LE(MaxDistanceToTruth(r, truth), max_dist) << what;
  EXPECT_LE(r.measurements, max_measurements) << what;
  EXPECT_EQ(r.measurements, static_cast<std::int64_t>(r.trace.size())) << what;
  // Ready for the planner: the normaliser accepts it and keeps the orientations.
  Silhouette normal;
  ASSERT_NO_THROW(normal = NormalizeSilhouette(r.silhouette)) << what;
  for (size_t i = 0; i < normal.contours.size(); ++i) {
    EXPECT_EQ(SignedArea(normal.contours[i].points) > 0.0,
              SignedArea(r.silhouette.contours[i].points) > 0.0)
        << what << ": contour " << i << " was not oriented with the part on the left";
  }
}

TEST(BreakpointFollowerTest, BoxOnPlane) {
  HeightMap map = Floor();
  const Rings truth{Rectangle({0.01, -0.02}, 0.16, 0.09, 0.35)};
  PaintRegion(map, truth, 0.04);
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    const BreakpointResult r = Extract(map, seed);
    ExpectGoodSilhouette(r, truth, 0.97, 0.002, 400, "seed " + std::to_string(seed));
    EXPECT_EQ(r.silhouette.contours.size(), 1u);
    EXPECT_NEAR(r.origin_W.z(), 0.04, 1e-12);
    // A box needs few vertices: the corners and little else.
    EXPECT_LE(r.silhouette.contours[0].points.size(), 8u);
  }
}

// A part 3 cm high alone on the floor: one good closed contour for seeds 1 to 4.
void ExpectOneFlatPart(const Rings& truth, double min_iou) {
  HeightMap map = Floor();
  PaintRegion(map, truth, 0.03);
  for (std::uint64_t seed = 1; seed <= 4; ++seed) {
    const BreakpointResult r = Extract(map, seed);
    ExpectGoodSilhouette(r, truth, min_iou, 0.002, 400, "seed " + std::to_string(seed));
    EXPECT_EQ(r.silhouette.contours.size(), 1u);
  }
}

TEST(BreakpointFollowerTest, LBracket) {
  ExpectOneFlatPart(
      {{{-0.08, -0.06}, {0.1, -0.06}, {0.1, -0.02}, {-0.04, -0.02}, {-0.04, 0.1}, {-0.08, 0.1}}},
      0.93);
}

TEST(BreakpointFollowerTest, Disc) { ExpectOneFlatPart({Circle({0.02, 0.01}, 0.07)}, 0.97); }

// The paper's stopping rule (the default): the first closed contour around the origin
// observes every direction and ends the search; further marches only look inside it.
TEST(BreakpointFollowerTest, PaperRuleEndsAtTheFirstClosedContour) {
  HeightMap map = Floor();
  const Rings truth{Rectangle({0.01, 0.0}, 0.12, 0.07, 0.4)};
  PaintRegion(map, truth, 0.03);
  BreakpointParams looking;
  looking.min_directions = 8;
  for (std::uint64_t seed = 1; seed <= 4; ++seed) {
    const std::string what = "seed " + std::to_string(seed);
    const BreakpointResult paper = Extract(map, seed);
    const BreakpointResult more = Extract(map, seed, {}, looking);
    ExpectGoodSilhouette(paper, truth, 0.95, 0.002, 300, what + " paper");
    ExpectGoodSilhouette(more, truth, 0.95, 0.002, 300, what + " 8 directions");
    ASSERT_EQ(paper.chains.size(), 1u) << what;
    EXPECT_TRUE(paper.chains[0].closed) << what;
    EXPECT_LT(CountMeasurements(paper.trace, MeasurementKind::kMarch),
              CountMeasurements(more.trace, MeasurementKind::kMarch))
        << what;
    EXPECT_EQ(paper.chains[0].points, more.chains[0].points) << what;
  }
}

// A hole is found by the marches past the outer contour (min_directions 8).
TEST(BreakpointFollowerTest, RingHasHole) {
  HeightMap map = Floor();
  const Rings truth{Circle({0.0, 0.0}, 0.09), Circle({0.0, 0.0}, 0.04)};
  PaintRegion(map, truth, 0.03);
  BreakpointParams params;
  params.min_directions = 8;
  for (std::uint64_t seed = 1; seed <= 4; ++seed) {
    const BreakpointResult r = Extract(map, seed, {}, params);
    ExpectGoodSilhouette(r, truth, 0.95, 0.002, 500, "seed " + std::to_string(seed));
    ASSERT_EQ(r.silhouette.contours.size(), 2u) << "seed " << seed;
    // One CCW outer (area ~ pi 0.09^2), one CW hole (~ -pi 0.04^2), either order.
    double outer = 0.0, hole = 0.0;
    for (const Contour& c : r.silhouette.contours) {
      const double a = SignedArea(c.points);
      (a > 0.0 ? outer : hole) = a;
    }
    EXPECT_NEAR(outer, M_PI * 0.09 * 0.09, 0.05 * M_PI * 0.09 * 0.09);
    EXPECT_NEAR(hole, -M_PI * 0.04 * 0.04, 0.1 * M_PI * 0.04 * 0.04);
  }
}

// The upper of the two overlapping parts of OverlappingParts (6 cm high).
Rings UpperOverlappingPart() { return {Rectangle({0.05, 0.02}, 0.16, 0.06, -0.7)}; }

// Two overlapping rectangular parts on the floor: a lower one 3 cm high, the upper 6 cm.
HeightMap OverlappingParts() {
  HeightMap map = Floor();
  PaintRegion(map, {Rectangle({-0.05, 0.0}, 0.18, 0.08, 0.2)}, 0.03);
  PaintRegion(map, UpperOverlappingPart(), 0.06);
  return map;
}

TEST(BreakpointFollowerTest, OverlappingIsolatesTheUpperPart) {
  const HeightMap map = OverlappingParts();
  const Rings upper = UpperOverlappingPart();
  int restarted = 0;
  for (std::uint64_t seed = 1; seed <= 6; ++seed) {
    HeightMapSensor sensor(map, {});
    BreakpointParams params;
    params.num_random_points = 5;  // few points: some origins start low and move up
    const BreakpointResult r = FollowBreakpoints(sensor, RegionOf(map), params, seed);
    if (r.status != BreakpointStatus::kOk && r.origin_W.z() < 0.01) continue;  // on the floor
    ExpectGoodSilhouette(r, upper, 0.95, 0.002, 400, "seed " + std::to_string(seed));
    EXPECT_EQ(r.silhouette.contours.size(), 1u);
    EXPECT_NEAR(r.origin_W.z(), 0.06, 1e-12);
    restarted += r.restarts > 0 ? 1 : 0;
  }
  // The scene is built so that some origins land on the lower part or the floor and
  // have to move up: the restart path is exercised, not just the lucky one.
  EXPECT_GT(restarted, 0);
}

TEST(BreakpointFollowerTest, StartOnLowerPartMovesToUpper) {
  // Upper part small enough that the random points miss it: the origin starts on the
  // lower part and must move.
  HeightMap map = MakeFlatHeightMap(0.001, Vec2(-0.2, -0.2), 401, 401, 0.0);
  const Rings lower{Rectangle({0.0, 0.0}, 0.38, 0.38, 0.0)};
  const Rings upper{Rectangle({0.03, 0.0}, 0.09, 0.06, 0.3)};
  PaintRegion(map, lower, 0.03);
  PaintRegion(map, upper, 0.06);
  BreakpointParams params;
  params.num_random_points = 1;
  int moved = 0;
  for (std::uint64_t seed = 1; seed <= 6; ++seed) {
    HeightMapSensor sensor(map, {});
    SearchRegion region;
    region.min_W = Vec2(-0.05, -0.05);
    region.max_W = Vec2(0.05, 0.05);
    const BreakpointResult r = FollowBreakpoints(sensor, region, params, seed);
    if (r.restarts == 0) continue;
    ++moved;
    ExpectGoodSilhouette(r, upper, 0.95, 0.002, 500, "seed " + std::to_string(seed));
  }
  EXPECT_GT(moved, 0);
}

TEST(BreakpointFollowerTest, TouchingPartsGiveOpenChains) {
  // Two 20 cm parts at the same height touching along 5 cm: no break between them, and
  // their union is larger than d, so the chains are cut at d and stay open.
  HeightMap map = Floor(0.25);
  const Rings a{Rectangle({-0.1, 0.0}, 0.2, 0.08, 0.0)};
  const Rings b{Rectangle({0.1, 0.03}, 0.2, 0.08, 0.0)};
  PaintRegion(map, a, 0.04);
  PaintRegion(map, b, 0.04);
  // The union's outline (the shared stretch x = 0, y in [-0.01, 0.04] is not part of it).
  const std::vector<Vec2> outline{{-0.2, -0.04}, {0.0, -0.04}, {0.0, -0.01}, {0.2, -0.01},
                                  {0.2, 0.07},   {0.0, 0.07},  {0.0, 0.04},  {-0.2, 0.04}};
  int far_origins = 0;
  for (std::uint64_t seed = 1; seed <= 6; ++seed) {
    const BreakpointResult r = Extract(map, seed);
    ASSERT_EQ(r.status, BreakpointStatus::kOk) << r.reason;
    ASSERT_FALSE(r.silhouette.contours.empty());
    // The whole union fits within d of an origin near the junction (then it comes out
    // closed: a documented limit); from farther away it cannot.
    if (std::abs(r.origin_W.x()) > 0.06) {
      ++far_origins;
      for (const Contour& c : r.silhouette.contours) EXPECT_FALSE(c.closed) << "seed " << seed;
    }
    EXPECT_NO_THROW(NormalizeSilhouette(r.silhouette));
    // Every break point is on the outline of the union, within d of the origin.
    double worst = 0.0;
    for (const BreakChain& chain : r.chains) {
      for (const Vec2& p : chain.points) {
        double best = 1e9;
        for (size_t i = 0; i < outline.size(); ++i) {
          best =
              std::min(best, DistanceToSegment(p, outline[i], outline[(i + 1) % outline.size()]));
        }
        worst = std::max(worst, best);
        EXPECT_LE((p - r.origin_W.head<2>()).norm(), BreakpointParams{}.max_distance + 1e-9);
      }
    }
    EXPECT_LE(worst, 0.002) << "seed " << seed;
    EXPECT_LE(r.measurements, 500);
  }
  EXPECT_GE(far_origins, 3);
}

TEST(BreakpointFollowerTest, NoiseDropoutsAndMixedReturns) {
  HeightMap map = Floor();
  const Rings truth{Rectangle({0.01, -0.02}, 0.16, 0.09, 0.35)};
  PaintRegion(map, truth, 0.04);
  for (std::uint64_t seed = 1; seed <= 6; ++seed) {
    HeightMapSensorOptions noisy;
    noisy.noise_sigma = 0.003;
    noisy.dropout_probability = 0.05;
    noisy.spot_radius = 0.0015;
    noisy.seed = 100 + seed;
    const BreakpointResult r = Extract(map, seed, noisy);
    ExpectGoodSilhouette(r, truth, 0.95, 0.006, 400, "seed " + std::to_string(seed));
  }
}

TEST(BreakpointFollowerTest, NoisyDiscAndRing) {
  HeightMapSensorOptions noisy;
  noisy.noise_sigma = 0.003;
  noisy.dropout_probability = 0.03;
  noisy.spot_radius = 0.001;
  {
    HeightMap map = Floor();
    const Rings truth{Circle({0.02, 0.01}, 0.07)};
    PaintRegion(map, truth, 0.03);
    for (std::uint64_t seed = 1; seed <= 3; ++seed) {
      noisy.seed = seed;
      ExpectGoodSilhouette(Extract(map, seed, noisy), truth, 0.95, 0.004, 400, "disc");
    }
  }
  {
    HeightMap map = Floor();
    const Rings truth{Circle({0.0, 0.0}, 0.09), Circle({0.0, 0.0}, 0.04)};
    PaintRegion(map, truth, 0.03);
    BreakpointParams params;
    params.min_directions = 8;  // look for the hole
    for (std::uint64_t seed = 1; seed <= 3; ++seed) {
      noisy.seed = seed;
      ExpectGoodSilhouette(Extract(map, seed, noisy, params), truth, 0.93, 0.004, 500, "ring");
    }
  }
}

TEST(BreakpointFollowerTest, MissingReturnsInsideThePart) {
  // A patch of no-return nodes on the part (a specular spot) must not split it.
  HeightMap map = Floor();
  const Rings truth{Rectangle({0.0, 0.0}, 0.14, 0.1, 0.0)};
  PaintRegion(map, truth, 0.04);
  PaintRegion(map, {Rectangle({0.03, 0.02}, 0.02, 0.02, 0.0)}, std::nan(""));
  PaintRegion(map, {Rectangle({0.07, -0.02}, 0.01, 0.03, 0.0)}, std::nan(""));  // on the edge
  for (std::uint64_t seed = 1; seed <= 4; ++seed) {
    const BreakpointResult r = Extract(map, seed);
    ExpectGoodSilhouette(r, truth, 0.95, 0.006, 400, "seed " + std::to_string(seed));
  }
}

TEST(BreakpointFollowerTest, TiltedPart) {
  // A plate tilted by about 17 degrees: the surface height changes along the edges.
  HeightMap map = Floor();
  const Rings truth{Rectangle({0.0, 0.0}, 0.15, 0.1, 0.4)};
  PaintRegion(map, truth, 0.06, Vec2(0.3, 0.0));
  for (std::uint64_t seed = 1; seed <= 4; ++seed) {
    const BreakpointResult r = Extract(map, seed);
    ExpectGoodSilhouette(r, truth, 0.95, 0.002, 400, "seed " + std::to_string(seed));
  }
}

TEST(BreakpointFollowerTest, EmptyFloorIsNoWorkpiece) {
  const HeightMap map = Floor();
  const BreakpointResult r = Extract(map, 7);
  EXPECT_EQ(r.status, BreakpointStatus::kNoWorkpiece);
  EXPECT_NE(r.reason.find("larger than any part"), std::string::npos) << r.reason;
  EXPECT_TRUE(r.silhouette.contours.empty());
  // n random points and empty_directions marches of d / march_step each, no more.
  const BreakpointParams p;
  EXPECT_EQ(r.measurements,
            p.num_random_points + p.empty_directions * std::lround(p.max_distance / p.march_step));
}

TEST(BreakpointFollowerTest, OriginAtFloorHeightIsNoWorkpiece) {
  HeightMap map = Floor();
  PaintRegion(map, {Rectangle({0.15, 0.15}, 0.03, 0.03, 0.0)}, 0.04);
  HeightMapSensor sensor(map, {});
  SearchRegion region = RegionOf(map);
  region.min_W = Vec2(-0.2, -0.2);
  region.max_W = Vec2(0.0, 0.0);  // the part is outside: every random point hits the floor
  region.floor_z = 0.0;
  const BreakpointResult r = FollowBreakpoints(sensor, region, {}, 3);
  EXPECT_EQ(r.status, BreakpointStatus::kNoWorkpiece);
  EXPECT_NE(r.reason.find("floor"), std::string::npos) << r.reason;
  // Every point on the floor: more are drawn, up to max_random_points, before giving up.
  const BreakpointParams defaults;
  EXPECT_EQ(r.measurements, std::max(defaults.num_random_points, defaults.max_random_points));
}

TEST(BreakpointFollowerTest, SparsePileDrawsMoreRandomPointsUntilOneHitsAPart) {
  // A 6 cm part in a 40 cm field: n = 20 points all miss it for most seeds.
  HeightMap map = Floor();
  const Rings part{Rectangle({0.1, -0.08}, 0.06, 0.06, 0.3)};
  PaintRegion(map, part, 0.04);
  SearchRegion region = RegionOf(map);
  region.floor_z = 0.0;
  BreakpointParams only_n;
  only_n.max_random_points = only_n.num_random_points;
  int missed_with_n = 0;
  for (std::uint64_t seed = 1; seed <= 8; ++seed) {
    HeightMapSensor a(map, {});
    missed_with_n += FollowBreakpoints(a, region, only_n, seed).status != BreakpointStatus::kOk;
    HeightMapSensor b(map, {});
    const BreakpointResult r = FollowBreakpoints(b, region, {}, seed);
    EXPECT_EQ(r.status, BreakpointStatus::kOk) << "seed " << seed << ": " << r.reason;
    EXPECT_NEAR(r.origin_W.z(), 0.04, 1e-12) << "seed " << seed;
  }
  EXPECT_GT(missed_with_n, 0);  // the extra draws were needed, not just lucky seeds
}

// An empty 75 cm bin: 2 cm walls `wall_height` high around the floor (z = 0), 2 mm cells.
HeightMap EmptyBin(double wall_height) {
  HeightMap map = MakeFlatHeightMap(0.002, Vec2(-0.395, -0.395), 396, 396, wall_height);
  PaintRegion(map, {Rectangle({0.0, 0.0}, 0.75, 0.75, 0.0)}, 0.0);
  return map;
}

// The search region's bin: EmptyBin's inner rectangle and floor.
void SetBinInterior(SearchRegion* region) {
  region->interior_min_W = Vec2(-0.375, -0.375);
  region->interior_max_W = Vec2(0.375, 0.375);
  region->floor_z = 0.0;
}

// Walls 15 cm high, one part inside.
HeightMap Bin() {
  HeightMap map = EmptyBin(0.15);
  PaintRegion(map, {Rectangle({0.1, -0.05}, 0.12, 0.08, 0.5)}, 0.05);
  return map;
}

TEST(BreakpointFollowerTest, BinWallBoundsAPartAgainstItInsteadOfBecomingTheOrigin) {
  // A part pushed against the +x wall: marches towards the wall meet a higher surface.
  HeightMap map = EmptyBin(0.5);
  const Rings part{Rectangle({0.33, 0.0}, 0.09, 0.12, 0.0)};  // x from 0.285 to 0.375
  PaintRegion(map, part, 0.05);
  SearchRegion region;
  region.min_W = Vec2(0.29, -0.05);  // every random point on the part
  region.max_W = Vec2(0.37, 0.05);
  SetBinInterior(&region);
  for (std::uint64_t seed = 1; seed <= 4; ++seed) {
    HeightMapSensor sensor(map, {});
    const BreakpointResult r = FollowBreakpoints(sensor, region, {}, seed);
    ASSERT_EQ(r.status, BreakpointStatus::kOk) << "seed " << seed << ": " << r.reason;
    EXPECT_NEAR(r.origin_W.z(), 0.05, 1e-12);
    EXPECT_EQ(r.restarts, 0);
    for (const BreakChain& chain : r.chains) {
      for (const Vec2& p : chain.points) EXPECT_LE(p.x(), 0.375 + 0.003) << "seed " << seed;
    }
  }
}

TEST(BreakpointFollowerTest, ExcludedPartIsNeitherTheOriginNorARestart) {
  const HeightMap map = OverlappingParts();
  SearchRegion region = RegionOf(map);
  region.floor_z = 0.0;
  HeightMapSensor first_sensor(map, {});
  const BreakpointResult first = FollowBreakpoints(first_sensor, region, {}, 1);
  ASSERT_EQ(first.status, BreakpointStatus::kOk);
  ASSERT_NEAR(first.origin_W.z(), 0.06, 1e-12);  // the upper part
  const SearchRegion::Disc disc = DiscAround(first, 0.01);
  for (const BreakChain& chain : first.chains) {
    for (const Vec2& p : chain.points) EXPECT_LE((p - disc.center_W).norm(), disc.radius);
  }
  region.excluded.push_back(disc);
  for (std::uint64_t seed = 1; seed <= 4; ++seed) {
    HeightMapSensor sensor(map, {});
    const BreakpointResult r = FollowBreakpoints(sensor, region, {}, seed);
    ASSERT_EQ(r.status, BreakpointStatus::kOk) << "seed " << seed << ": " << r.reason;
    EXPECT_NEAR(r.origin_W.z(), 0.03, 1e-12) << "seed " << seed;  // the lower part
    EXPECT_EQ(r.restarts, 0) << "seed " << seed;
    EXPECT_GT((r.origin_W.head<2>() - disc.center_W).norm(), disc.radius);
  }
}

TEST(BreakpointFollowerTest, RandomPointsOnTheBinWallAreNotDrawn) {
  const HeightMap map = Bin();
  SearchRegion region = RegionOf(map);  // the sensor's field covers the walls (10% of it)
  SetBinInterior(&region);
  for (std::uint64_t seed = 1; seed <= 8; ++seed) {
    HeightMapSensor sensor(map, {});
    const BreakpointResult r = FollowBreakpoints(sensor, region, {}, seed);
    for (const auto& m : r.trace) {
      if (m.kind == MeasurementKind::kRandom) {
        EXPECT_LE(m.target_W.cwiseAbs().maxCoeff(), 0.375) << "seed " << seed;
      }
    }
    ASSERT_EQ(r.status, BreakpointStatus::kOk) << "seed " << seed << ": " << r.reason;
    EXPECT_NEAR(r.origin_W.z(), 0.05, 1e-12);
  }
}

TEST(BreakpointFollowerTest, DeterministicForASeed) {
  HeightMap map = Floor();
  PaintRegion(map, {Rectangle({0.0, 0.0}, 0.1, 0.1, 0.3)}, 0.04);
  HeightMapSensorOptions noisy;
  noisy.noise_sigma = 0.002;
  noisy.seed = 9;
  const BreakpointResult a = Extract(map, 5, noisy);
  const BreakpointResult b = Extract(map, 5, noisy);
  ASSERT_EQ(a.trace.size(), b.trace.size());
  for (size_t i = 0; i < a.trace.size(); ++i) {
    ASSERT_EQ(a.trace[i].target_W, b.trace[i].target_W) << i;
  }
  const BreakpointResult c = Extract(map, 6, noisy);
  EXPECT_NE(a.trace[0].target_W, c.trace[0].target_W);
}

TEST(BreakpointFollowerTest, MeasurementBudgetIsRespected) {
  HeightMap map = Floor();
  const Rings truth{Circle({0.0, 0.0}, 0.1)};
  PaintRegion(map, truth, 0.04);
  BreakpointParams params;
  params.max_measurements = 60;
  const BreakpointResult r = Extract(map, 1, {}, params);
  EXPECT_EQ(r.measurements, 60);
}

TEST(BreakpointFollowerTest, CountingSensorCountsEveryCall) {
  HeightMap map = Floor();
  PaintRegion(map, {Rectangle({0.0, 0.0}, 0.1, 0.1, 0.0)}, 0.04);
  HeightMapSensor inner(map, {});
  CountingRangeSensor counting(inner);
  const BreakpointResult r = FollowBreakpoints(counting, RegionOf(map), {}, 2);
  EXPECT_EQ(counting.count(), r.measurements);
  counting.ResetCount();
  EXPECT_EQ(counting.count(), 0);
}

TEST(BreakpointFollowerTest, InvalidParamsThrowNamingTheField) {
  auto message = [](BreakpointParams p) -> std::string {
    try {
      ValidateBreakpointParams(p);
    } catch (const InputError& e) {
      return e.what();
    }
    return "";
  };
  BreakpointParams p;
  EXPECT_EQ(message(p), "");
  p.dz = -1.0;
  EXPECT_NE(message(p).find("dz"), std::string::npos);
  p = {};
  p.follow_step = std::nan("");
  EXPECT_NE(message(p).find("follow_step"), std::string::npos);
  p = {};
  p.bisection_accuracy = 0.05;
  EXPECT_NE(message(p).find("bisection_accuracy"), std::string::npos);
  p = {};
  p.num_random_points = 0;
  EXPECT_NE(message(p).find("num_random_points"), std::string::npos);
  p = {};
  p.max_turn = 4.0;
  EXPECT_NE(message(p).find("max_turn"), std::string::npos);
  p = {};
  p.max_follow_step_ratio = 0.5;
  EXPECT_NE(message(p).find("max_follow_step_ratio"), std::string::npos);
  p = {};
  p.bracket_probe = p.follow_step;
  EXPECT_NE(message(p).find("bracket_probe"), std::string::npos);
}

// The step grows along straight breaks and the first probe beside the predicted break
// brackets it tightly: fewer readings for an outline as close to the truth.
TEST(BreakpointFollowerTest, AdaptiveStepSpendsFewerReadingsOnStraightBreaks) {
  HeightMap map = Floor();
  const Rings truth{Rectangle({0.0, 0.01}, 0.2, 0.07, 0.3)};
  PaintRegion(map, truth, 0.03);
  BreakpointParams fixed;
  fixed.max_follow_step_ratio = 1.0;
  fixed.bracket_probe = 0.0;
  const BreakpointParams adaptive;  // the defaults
  std::int64_t fixed_total = 0, adaptive_total = 0;
  for (std::uint64_t seed = 1; seed <= 4; ++seed) {
    const std::string what = "seed " + std::to_string(seed);
    const BreakpointResult a = Extract(map, seed, {}, fixed);
    const BreakpointResult b = Extract(map, seed, {}, adaptive);
    ExpectGoodSilhouette(a, truth, 0.95, 0.002, 400, what + " fixed");
    ExpectGoodSilhouette(b, truth, 0.95, 0.002, 400, what + " adaptive");
    const auto following = [](const BreakpointResult& r) {
      return CountMeasurements(r.trace, MeasurementKind::kFollow) +
             CountMeasurements(r.trace, MeasurementKind::kBisect);
    };
    EXPECT_LT(following(b), 0.9 * static_cast<double>(following(a))) << what;
    fixed_total += following(a);
    adaptive_total += following(b);
  }
  EXPECT_LT(adaptive_total, 0.8 * static_cast<double>(fixed_total));
}

// Doubling on straight chords, halving on bends, back to follow_step at corners.
TEST(BreakpointFollowerTest, NextFollowStep) {
  using breakpoint_internal::NextFollowStep;
  BreakpointParams p;
  p.follow_step = 0.01;
  p.max_follow_step_ratio = 4.0;
  p.corner_min_turn = 0.4;
  EXPECT_DOUBLE_EQ(NextFollowStep(0.01, 0.05, p), 0.02);
  EXPECT_DOUBLE_EQ(NextFollowStep(0.03, 0.05, p), 0.04);  // capped
  EXPECT_DOUBLE_EQ(NextFollowStep(0.04, 0.3, p), 0.02);   // a bend
  EXPECT_DOUBLE_EQ(NextFollowStep(0.01, 0.3, p), 0.01);   // never below follow_step
  EXPECT_DOUBLE_EQ(NextFollowStep(0.04, 0.5, p), 0.01);   // a corner
  p.max_follow_step_ratio = 1.0;
  EXPECT_DOUBLE_EQ(NextFollowStep(0.01, 0.0, p), 0.01);  // the fixed step
}

}  // namespace
}  // namespace binpick::core
