// Property tests of the analytic grasp planner (core/grasp.h) against the independent
// numeric oracle (tests/core/aperture_oracle.h), over 1,100 seeded random polygons (220 per
// family: convex, star-shaped, notched, with holes, short edges and sharp vertices),
// frictionless:
//   1. every grasp's representative pose is a local minimum of w with the reported
//      aperture (and, for the flat trapezoid and triangle valleys, so are the quarter
//      points of its delta range);
//   2. every strict local minimum of w found on the oracle's grid (refined and confirmed
//      by exact evaluation) lies inside the tolerance region of some grasp: theta_range x
//      delta_range widened by the grid tolerance, the finger swap considered;
//   2b. flat valleys, which a grid cannot see: every local minimum with a jaw flush on an
//      edge, sampled exactly at the edge's direction, belongs to some grasp (same
//      orientation, contact lines and aperture);
//   3. FindGrasps and FindGraspsAllPairs return the same grasps.
// Minima of w where a jaw flush on an edge rests on less of it than the finger rule asks
// (Grasper::min_jaw_overlap; the paper's rule by default: the whole jaw on the edge, or the
// whole edge under the jaw), checked here from the oracle's own geometry, are not grasps:
// properties 2 and 2b count them apart. Each family is one test under the paper's rule;
// one more test runs a sample of every family under the overhanging model. Each prints
// its agreement figures and asserts them at 100%.
// Under AddressSanitizer the same checks run on 12 polygons per family on a coarser grid.
//
// Tolerances: kAperture (planner aperture vs oracle w, 1 nm); the oracle's own
// (OracleTolerances: contact heights 1 nm; local minimum: w >= w0 - 1e-13 m at every probe
// within 1e-6 rad and 1e-6 L); coverage of a refined minimum: kExactTolerance (1e-6 rad, 1e-6 m,
// aperture 1e-7 m); of its grid point: ToleranceOf() (two theta steps; in position and aperture two
// delta steps plus the chord swept by two theta steps over the silhouette's radius).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "core/planner/grasp.h"
#include "core/geometry/silhouette.h"
#include "tests/support/aperture_oracle.h"
#include "tests/support/random_polygons.h"

namespace binpick::core::oracle {
namespace {

#if defined(__SANITIZE_ADDRESS__)
constexpr int kPolygonsPerFamily = 12;  // ASan: a smoke run of the same checks
constexpr int kOverhangingPerFamily = 4;
constexpr GridSettings kGrid{90, 48};
#else
constexpr int kPolygonsPerFamily = 220;  // 5 families: 1,100 polygons
constexpr int kOverhangingPerFamily = 44;  // the overhanging model: a fifth of them
constexpr GridSettings kGrid{180, 96};
#endif

constexpr double kAperture = 1e-9;  // planner aperture vs oracle w at the pose, m
constexpr int kMaxReported = 8;     // failures printed per property and family

Grasper TestGrasper() {
  Grasper g;
  g.finger_length = 0.03;
  g.finger_thickness = 0.006;
  g.max_opening = 0.15;
  g.friction = 0.0;
  return g;
}

// The same grasper under the overhanging model: a jaw may hang over an edge's end while
// it rests on at least a third of its length.
Grasper OverhangingGrasper() {
  Grasper g = TestGrasper();
  g.min_jaw_overlap = 0.01;
  return g;
}

// Whether every edge flush with the jaw at contact height `height` of pose (theta, delta)
// is covered as the finger rule asks: by at least min(M, l, L), to 1e-9 m.
bool FollowsFingerRule(const ApertureOracle& oracle, const Grasper& g, double theta, double delta,
                       double height, double tolerance) {
  for (const ApertureOracle::FlushPiece& piece :
       oracle.FlushPieces(theta, delta, height, tolerance)) {
    const double need = std::min({g.min_jaw_overlap, piece.length, g.finger_length});
    if (piece.overlap < need - 1e-9) return false;
  }
  return true;
}

// The planner allows a jaw end to touch a wall (planner-notes); GRASP-MODEL blocks it. A
// grasp that fails the exact check is checked again with the jaws 1 nm shorter at each
// end (a delta range that ends, or with zero width sits, exactly where a jaw end meets a
// wall); those are counted ("touching") in the figures.
OracleTolerances TouchingAllowed() {
  OracleTolerances t;
  t.jaw_end_clearance = 1e-9;
  return t;
}

std::string PointsOf(const Silhouette& s) {
  std::ostringstream out;
  out.precision(17);
  for (const Contour& c : s.contours) {
    out << "[";
    for (const Vec2& p : c.points) out << "[" << p.x() << "," << p.y() << "],";
    out << "] ";
  }
  return out.str();
}

std::string Describe(const Grasp& g) {
  std::ostringstream out;
  out.precision(12);
  out << GraspTypeName(g.type) << " prims(" << g.primitives[0] << "," << g.primitives[1]
      << ") theta=" << g.theta << " [" << g.theta_range.lo << "," << g.theta_range.hi
      << "] delta=" << g.delta << " [" << g.delta_range.lo << "," << g.delta_range.hi
      << "] aperture=" << g.aperture << " center=(" << g.center.x() << "," << g.center.y() << ")";
  return out.str();
}

// Angular distance from `angle` to the interval [lo, hi], modulo pi (theta and
// theta + pi are the same grasp with the fingers swapped).
double AngleToRange(double angle, const Interval& range) {
  const double width = std::max(0.0, range.hi - range.lo);
  double x = std::fmod(angle - range.lo, M_PI);
  if (x < 0) x += M_PI;
  if (x <= width) return 0.0;
  return std::min(x - width, M_PI - x);
}

struct GridTolerance {
  double theta = 0.0, position = 0.0, aperture = 0.0;
};

constexpr GridTolerance kExactTolerance{1e-6, 1e-6, 1e-7};  // rad, m, m

GridTolerance ToleranceOf(const GridResult& grid) {
  GridTolerance t;
  t.theta = 2.0 * grid.theta_step;
  t.position = 2.0 * grid.delta_step + 2.0 * grid.radius * grid.theta_step;
  t.aperture = t.position;
  return t;
}

// Is the (physical) pose of a grid minimum inside the tolerance region of grasp g?
bool Covers(const Grasp& g, const GridMinimum& m, const GridTolerance& tol) {
  if (AngleToRange(m.theta, g.theta_range) > tol.theta) return false;
  if (std::abs(m.w - g.aperture) > tol.aperture) return false;
  const Vec2 u = Direction(g.theta), n = LeftNormal(g.theta);
  if (std::abs((m.center - g.center).dot(n)) > tol.position) return false;
  const double delta = m.center.dot(u);
  return delta >= g.delta_range.lo - tol.position && delta <= g.delta_range.hi + tol.position;
}

bool SameGrasp(const Grasp& a, const Grasp& b) {
  const auto near = [](double x, double y) { return std::abs(x - y) <= 1e-12; };
  return a.type == b.type && a.primitives == b.primitives && near(a.theta, b.theta) &&
         near(a.delta, b.delta) && near(a.aperture, b.aperture) &&
         near(a.theta_range.lo, b.theta_range.lo) && near(a.theta_range.hi, b.theta_range.hi) &&
         near(a.delta_range.lo, b.delta_range.lo) && near(a.delta_range.hi, b.delta_range.hi);
}

struct Figures {
  int polygons = 0;
  int planner_threw = 0;  // NormalizeSilhouette or FindGrasps threw on a simple polygon
  // property 1
  int grasps = 0;
  int grasps_minimum = 0;
  int fragile = 0;      // minima whose basin is narrower than 1e-3 rad
  int zero_width = 0;   // grasps with a delta range narrower than 1e-9 m
  int touching = 0;     // minima only with a jaw end touching a wall allowed
  int flat_points = 0;  // quarter points of flat valleys
  int flat_points_minimum = 0;
  // property 2
  int strict_minima = 0;
  int strict_covered = 0;
  int strict_exact = 0;  // covered by the refined minimum itself (1e-6), not only the grid
  std::map<std::string, int> uncovered_types;  // uncovered strict minima, by contacts
  std::map<std::string, int> outside_types;    // strict minima outside the four types
  std::map<std::string, int> outside_rule;     // uncovered, a jaw resting on too little edge
  int flat_from_grid = 0;                      // grid minima refined onto a flat valley
  int unconfirmed_minima = 0;    // grid minima whose refinement descends away (ravines)
  int boundary_minima = 0;       // grid minima at the edge of the domain
  int unresolved_outside = 0;    // refinement not converged, contacts outside the types
  int unresolved_covered = 0;    // not converged, near a grasp
  int unresolved_uncovered = 0;  // not converged, no grasp near (printed, not asserted)
  // property 2b
  int valley_points = 0;
  int valley_in_range = 0;
  int valley_beside = 0;  // same grasp line and aperture, outside its delta range
  int valley_outside_rule = 0;  // minima with a jaw resting on too little edge
  // property 3
  int same_polygons = 0;
  std::vector<std::string> failures;
  std::map<std::string, int> reported;
};

// Failures are printed (up to kMaxReported per property and family, all of them when the
// environment variable BINPICK_ORACLE_VERBOSE is set) with the polygon, the pose and the
// values, so that a disagreement can be replayed.
void Report(Figures* f, const std::string& property, const std::string& line) {
  const bool verbose = std::getenv("BINPICK_ORACLE_VERBOSE") != nullptr;
  int& count = f->reported[property];
  if (verbose || count < kMaxReported) f->failures.push_back(line);
  ++count;
}

void CheckValleys(const Silhouette& input, const Grasper& grasper, const ApertureOracle& oracle,
                  const std::vector<Grasp>& grasps, const std::string& where, Figures* f);

// The contacts of both fingers at a refined minimum ("C/S", ...). `outside` when a finger
// is on a vertex alone (V) or on a vertex with one jaw end on an edge (V+end, which the
// planner counts as a V contact) opposite a bridged notch (C) or another such contact:
// not one of the paper's four configurations (planner-notes).
std::string ContactPair(const ApertureOracle& oracle, const GridMinimum& r, bool* outside) {
  const ContactKind k1 = oracle.ClassifyContact(r.theta, r.delta, 1, r.t1, 1e-8);
  const ContactKind k2 = oracle.ClassifyContact(r.theta, r.delta, 2, r.t2, 1e-8);
  const auto vertexlike = [](ContactKind k) {
    return k == ContactKind::kVertex || k == ContactKind::kVertexAndEnd;
  };
  const auto vertex_or_bridge = [&](ContactKind k) {
    return vertexlike(k) || k == ContactKind::kBridge;
  };
  *outside = (vertexlike(k1) || vertexlike(k2)) && vertex_or_bridge(k1) && vertex_or_bridge(k2);
  return std::string(ContactKindName(std::min(k1, k2))) + "/" + ContactKindName(std::max(k1, k2));
}

void CheckPolygon(PolygonFamily family, uint64_t seed, const Grasper& grasper, Figures* f) {
  const Silhouette input = MakeRandomPolygon(family, seed);
  const std::string where = std::string(PolygonFamilyName(family)) + " seed " +
                            std::to_string(seed) + " " + PointsOf(input);
  ++f->polygons;
  // The generated polygons are simple (IsSimpleSilhouette): the planner must accept them.
  std::vector<Grasp> grasps, reference;
  try {
    const Silhouette silhouette = NormalizeSilhouette(input);
    grasps = FindGrasps(silhouette, grasper);
    reference = FindGraspsAllPairs(silhouette, grasper);
  } catch (const std::exception& e) {
    ++f->planner_threw;
    Report(f, "0", "planner threw: " + where + ": " + e.what());
    return;
  }
  // The oracle sees the generated polygon itself, not the planner's normalisation of it.
  const ApertureOracle oracle(input, grasper);
  const ApertureOracle touching(input, grasper, TouchingAllowed());

  // 3. Both searches return the same grasps (as a set: order-independent).
  bool same = grasps.size() == reference.size();
  for (const Grasp& g : grasps) {
    same = same && std::any_of(reference.begin(), reference.end(),
                               [&](const Grasp& r) { return SameGrasp(g, r); });
  }
  if (same) {
    ++f->same_polygons;
  } else {
    Report(f, "3",
           "property 3: " + where + ": FindGrasps " + std::to_string(grasps.size()) +
               " grasps, FindGraspsAllPairs " + std::to_string(reference.size()));
  }

  // 1. Every representative pose is a local minimum with the reported aperture.
  const auto holds = [&](const LocalMinimumCheck& c, double aperture) {
    return c.candidate_found && c.is_local_minimum && std::abs(c.w - aperture) <= kAperture;
  };
  const auto check_pose = [&](double theta, double delta, double t1, double t2, double aperture,
                              bool* touched) {
    LocalMinimumCheck c = oracle.CheckLocalMinimum(theta, delta, t1, t2);
    *touched = false;
    if (!holds(c, aperture)) {
      const LocalMinimumCheck t = touching.CheckLocalMinimum(theta, delta, t1, t2);
      if (holds(t, aperture)) {
        c = t;
        *touched = true;
      }
    }
    return c;
  };
  for (const Grasp& g : grasps) {
    ++f->grasps;
    if (g.delta_range.Width() < 1e-9) ++f->zero_width;
    const double mid = g.center.dot(LeftNormal(g.theta));
    bool touched = false;
    const LocalMinimumCheck check = check_pose(g.theta, g.delta, mid - 0.5 * g.aperture,
                                               mid + 0.5 * g.aperture, g.aperture, &touched);
    if (touched) ++f->touching;
    const bool consistent = std::abs(g.theta - g.theta_range.Mid()) <= 1e-12 &&
                            std::abs(g.delta - g.delta_range.Mid()) <= 1e-12 &&
                            std::abs(g.delta - g.center.dot(Direction(g.theta))) <= 1e-12 &&
                            g.aperture > 0.0 && g.aperture <= grasper.max_opening;
    if (consistent && holds(check, g.aperture)) {
      ++f->grasps_minimum;
      if (check.basin_radius < 1e-3) ++f->fragile;
    } else {
      Report(f, "1",
             "property 1: " + where + ": " + Describe(g) + ": " + check.Describe() +
                 (consistent ? "" : " (pose inconsistent with its ranges/centre)"));
    }
    // Flat valleys: the quarter points of the delta range hold the same aperture.
    if (g.type == GraspType::kTrapezoid || g.type == GraspType::kTriangle) {
      for (const double q : {0.25, 0.75}) {
        ++f->flat_points;
        const double delta = g.delta_range.lo + q * g.delta_range.Width();
        const Vec2 shift = (delta - g.delta) * Direction(g.theta);
        const double h = (g.center + shift).dot(LeftNormal(g.theta));
        const LocalMinimumCheck at = check_pose(g.theta, delta, h - 0.5 * g.aperture,
                                                h + 0.5 * g.aperture, g.aperture, &touched);
        if (holds(at, g.aperture)) {
          ++f->flat_points_minimum;
        } else {
          Report(f, "1",
                 "property 1 (flat valley at delta=" + std::to_string(delta) + "): " + where +
                     ": " + Describe(g) + ": " + at.Describe());
        }
      }
    }
  }

  // 2. Every strict grid minimum is inside some grasp's tolerance region.
  const GridResult grid = oracle.GridMinima(kGrid);
  const GridTolerance tol = ToleranceOf(grid);
  f->boundary_minima += grid.boundary_minima;
  f->unconfirmed_minima += grid.unconfirmed;
  f->flat_from_grid += grid.flat;
  for (size_t i = 0; i < grid.strict_minima.size(); ++i) {
    const GridMinimum& m = grid.strict_minima[i];
    const GridMinimum& r = grid.refined[i];
    // A finger on a vertex alone (V), or on a vertex with one jaw end on an edge (V+end,
    // which the planner counts as a V contact), opposite a bridged notch (C) or another
    // such contact is not one of the paper's four configurations (planner-notes): counted
    // apart, whether or not some grasp happens to lie near.
    bool outside = false;
    const std::string pair = ContactPair(oracle, r, &outside);
    if (outside) {
      ++f->outside_types[pair];
      continue;
    }
    // The refined minimum is exact: inside a grasp's region to 1e-6; or, when it lies
    // within the grid tolerance of its grid point, that grid point inside the region
    // widened by the grid tolerance.
    const bool near = AngleToRange(r.theta, {m.theta, m.theta}) <= tol.theta &&
                      (r.center - m.center).norm() <= tol.position;
    const bool exact = std::any_of(grasps.begin(), grasps.end(),
                                   [&](const Grasp& g) { return Covers(g, r, kExactTolerance); });
    const bool covered = exact || std::any_of(grasps.begin(), grasps.end(), [&](const Grasp& g) {
                           return near && Covers(g, m, tol);
                         });
    if (covered) {
      ++f->strict_minima;
      ++f->strict_covered;
      if (exact) ++f->strict_exact;
      continue;
    }
    if (!FollowsFingerRule(oracle, grasper, r.theta, r.delta, r.t1, 1e-8) ||
        !FollowsFingerRule(oracle, grasper, r.theta, r.delta, r.t2, 1e-8)) {
      ++f->outside_rule[pair];
      continue;
    }
    ++f->strict_minima;
    ++f->uncovered_types[pair];
    std::ostringstream line;
    line.precision(12);
    line << "property 2: " << where << ": strict grid minimum theta=" << m.theta
         << " delta=" << m.delta << " w=" << m.w << " center=(" << m.center.x() << ","
         << m.center.y() << "); refined theta=" << r.theta << " delta=" << r.delta << " w=" << r.w
         << " center=(" << r.center.x() << "," << r.center.y() << ") contacts " << pair
         << " (finger 1 first in the sorted pair) [finger 1:"
         << oracle.DescribeContact(r.theta, r.delta, r.t1, 1e-8)
         << "] [finger 2:" << oracle.DescribeContact(r.theta, r.delta, r.t2, 1e-8) << "]; "
         << grasps.size() << " grasps";
    Report(f, "2", line.str());
  }
  // Grid minima whose refinement did not converge (still descending slowly along a
  // curved ravine): not confirmed minima, so not asserted; those with contacts of the four
  // types and no grasp nearby are printed.
  for (const GridMinimum& r : grid.unresolved) {
    bool outside = false;
    const std::string pair = ContactPair(oracle, r, &outside);
    const bool covered = std::any_of(grasps.begin(), grasps.end(),
                                     [&](const Grasp& g) { return Covers(g, r, tol); });
    if (outside) {
      ++f->unresolved_outside;
    } else if (covered) {
      ++f->unresolved_covered;
    } else {
      ++f->unresolved_uncovered;
      std::ostringstream line;
      line.precision(12);
      line << "property 2 (unresolved, not asserted): " << where << ": theta=" << r.theta
           << " delta=" << r.delta << " w=" << r.w << " contacts " << pair;
      Report(f, "2u", line.str());
    }
  }
  CheckValleys(input, grasper, oracle, grasps, where, f);
}

// 2b. Flat valleys, which a grid cannot see as strict minima: at theta = the direction of
// each edge (finger 1 flush on it) sample delta along the edge; every sample that is a local
// minimum with finger 1 on that edge must be represented by a grasp with the same
// orientation, contact lines and aperture (exactly, to 1e-9): inside its delta range, or
// beside it (the same grasp line, outside the range: a range narrower than the valley, e.g.
// another collision-free piece of it; counted separately, 0 with the planner at d844f21).
void CheckValleys(const Silhouette& input, const Grasper& grasper, const ApertureOracle& oracle,
                  const std::vector<Grasp>& grasps, const std::string& where, Figures* f) {
  constexpr int kSamples = 12;
  const double half = 0.5 * grasper.finger_length;
  for (const Contour& contour : input.contours) {
    const size_t count = contour.points.size();
    const size_t edges = contour.closed ? count : count - 1;
    for (size_t k = 0; k < edges; ++k) {
      const Vec2& p = contour.points[k];
      const Vec2& q = contour.points[(k + 1) % count];
      const double theta = std::atan2(q.y() - p.y(), q.x() - p.x());
      const Vec2 u = Direction(theta), n = LeftNormal(theta);
      const double lo = std::min(p.dot(u), q.dot(u)) - half;
      const double hi = std::max(p.dot(u), q.dot(u)) + half;
      for (int s = 0; s < kSamples; ++s) {
        const double delta = lo + (s + 0.5) / kSamples * (hi - lo);
        for (const Candidate& c : oracle.Evaluate(theta, delta).candidates) {
          if (!c.within_opening || std::abs(c.t1 - p.dot(n)) > 1e-10) continue;
          if (!oracle.CheckLocalMinimum(theta, delta, c.t1, c.t2).is_local_minimum) continue;
          if (!FollowsFingerRule(oracle, grasper, theta, delta, c.t1, 1e-10) ||
              !FollowsFingerRule(oracle, grasper, theta, delta, c.t2, 1e-10)) {
            ++f->valley_outside_rule;
            continue;
          }
          ++f->valley_points;
          const Vec2 centre = delta * u + 0.5 * (c.t1 + c.t2) * n;
          int best = 0;  // 0 none, 1 beside, 2 in range
          for (const Grasp& g : grasps) {
            if (AngleToRange(theta, g.theta_range) > 1e-9 ||
                std::abs(g.aperture - c.w) > kAperture ||
                std::abs((centre - g.center).dot(LeftNormal(g.theta))) > 1e-9) {
              continue;
            }
            const double d = centre.dot(Direction(g.theta));
            best = std::max(best, g.delta_range.Contains(d, 1e-9) ? 2 : 1);
          }
          if (best == 2) ++f->valley_in_range;
          if (best == 1) ++f->valley_beside;
          if (best == 0) {
            std::ostringstream line;
            line.precision(12);
            line << "property 2b: " << where << ": flat-valley minimum theta=" << theta
                 << " delta=" << delta << " w=" << c.w << " center=(" << centre.x() << ","
                 << centre.y() << ") (finger 1 flush on edge " << k << " of its contour)"
                 << " matches no grasp; edge length " << (q - p).norm()
                 << " [finger 1:" << oracle.DescribeContact(theta, delta, c.t1, 1e-9)
                 << "] [finger 2:" << oracle.DescribeContact(theta, delta, c.t2, 1e-9) << "]";
            Report(f, "2b", line.str());
          }
        }
      }
    }
  }
}

void RunFamily(PolygonFamily family, const Grasper& grasper = TestGrasper(),
               int polygons = kPolygonsPerFamily) {
  Figures f;
  for (int k = 0; k < polygons; ++k) CheckPolygon(family, static_cast<uint64_t>(k), grasper, &f);
  const std::string label = std::string(PolygonFamilyName(family)) +
                            (grasper.min_jaw_overlap == kPaperJawRule ? "" : ", overhanging");
  const char* name = label.c_str();
  std::printf("[%s] %d polygons (%d rejected by the planner), %d grasps\n", name, f.polygons,
              f.planner_threw, f.grasps);
  std::printf(
      "[%s] property 1: %d/%d grasps are local minima with their aperture (%d with a "
      "basin narrower than 1e-3 rad, %d with a zero-width delta range, %d only with a jaw "
      "end touching a wall); %d/%d flat-valley quarter points too\n",
      name, f.grasps_minimum, f.grasps, f.fragile, f.zero_width, f.touching, f.flat_points_minimum,
      f.flat_points);
  const auto list = [](const std::map<std::string, int>& counts) {
    std::string out;
    for (const auto& [pair, count] : counts) out += " " + pair + ":" + std::to_string(count);
    return out.empty() ? std::string(" none") : out;
  };
  int outside = 0, rule = 0;
  for (const auto& entry : f.outside_types) outside += entry.second;
  for (const auto& entry : f.outside_rule) rule += entry.second;
  std::printf(
      "[%s] property 2: %d/%d strict minima covered (%d of them to 1e-6 at the refined "
      "minimum); uncovered by contacts:%s; not counted: "
      "%d outside the four types (%s), %d with a jaw on too little edge (%s), %d grid minima "
      "refined onto a flat valley, %d not "
      "confirmed by refinement, %d at the edge of the domain; refinement not converged: %d "
      "outside the types, %d near a grasp, %d with no grasp near\n",
      name, f.strict_covered, f.strict_minima, f.strict_exact, list(f.uncovered_types).c_str(),
      outside, list(f.outside_types).c_str() + 1, rule, list(f.outside_rule).c_str() + 1,
      f.flat_from_grid, f.unconfirmed_minima,
      f.boundary_minima, f.unresolved_outside, f.unresolved_covered, f.unresolved_uncovered);
  std::printf(
      "[%s] property 2b: %d/%d flat-valley minima at edge directions match a grasp "
      "(%d inside its delta range, %d beside it with partial contact); not counted: %d with "
      "a jaw on too little edge\n",
      name, f.valley_in_range + f.valley_beside, f.valley_points, f.valley_in_range,
      f.valley_beside, f.valley_outside_rule);
  std::printf(
      "[%s] property 3: %d/%d polygons with identical grasps from FindGrasps and "
      "FindGraspsAllPairs\n",
      name, f.same_polygons, f.polygons - f.planner_threw);
  for (const std::string& line : f.failures) std::printf("  %s\n", line.c_str());
  EXPECT_EQ(f.polygons, polygons);
  EXPECT_EQ(f.planner_threw, 0);
  EXPECT_EQ(f.grasps_minimum, f.grasps);
  EXPECT_EQ(f.flat_points_minimum, f.flat_points);
  EXPECT_EQ(f.strict_covered, f.strict_minima);
  EXPECT_EQ(f.valley_in_range + f.valley_beside, f.valley_points);
  EXPECT_EQ(f.same_polygons, f.polygons - f.planner_threw);
}

TEST(GraspOracleTest, ConvexPolygons) { RunFamily(PolygonFamily::kConvex); }
TEST(GraspOracleTest, StarPolygons) { RunFamily(PolygonFamily::kStar); }
TEST(GraspOracleTest, NotchedPolygons) { RunFamily(PolygonFamily::kNotched); }
TEST(GraspOracleTest, PolygonsWithHoles) { RunFamily(PolygonFamily::kWithHoles); }
TEST(GraspOracleTest, ShortEdgesAndSharpVertices) { RunFamily(PolygonFamily::kShortEdges); }
TEST(GraspOracleTest, OverhangingModelOnEveryFamily) {
  for (const PolygonFamily family :
       {PolygonFamily::kConvex, PolygonFamily::kStar, PolygonFamily::kNotched,
        PolygonFamily::kWithHoles, PolygonFamily::kShortEdges}) {
    RunFamily(family, OverhangingGrasper(), kOverhangingPerFamily);
  }
}

}  // namespace
}  // namespace binpick::core::oracle
