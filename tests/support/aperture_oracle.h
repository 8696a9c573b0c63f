// A brute-force evaluator of the closing aperture w(theta, delta) of two finite parallel
// jaws on a silhouette: the numeric oracle the analytic grasp planner is checked against.
//
// It shares no code with the analytic conditions (core/grasp*.cc, core/silhouette.cc): it
// only reads the public input types (Silhouette, Contour, Grasper, Vec2). The model is the
// one of GRASP-MODEL (README "Planner conventions"), evaluated by exact segment geometry:
// - pose (theta, delta): u = (cos, sin)(theta), n = (-sin, cos)(theta); both jaws span the
//   strip |p.u - delta| <= L/2; a jaw at height t is the segment {p.n = t} in the strip.
// - the blocked set B = {t : the jaw at t meets the part}: every boundary segment clipped to
//   the strip and projected onto n, merged; a bounded gap between two blocked pieces is
//   inside the part (blocked too) when the jaw's midpoint at the gap's mid-height is inside
//   a closed contour (even-odd rule, so contour orientation does not matter here).
// - finger 1 sits in a free gap at least finger_thickness wide and closes (+n) to its top
//   t1; finger 2 sits in a higher such gap and closes (-n) to its bottom t2; w = t2 - t1.
// Open chains block the jaws but enclose nothing.
//
// Tolerances (all stated, in metres unless noted; see OracleTolerances): they are far
// above double rounding of centimetre-sized parts (~1e-17 m) and far below any geometric
// feature the tests generate (>= 1e-4 m).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "core/geometry/geometry.h"
#include "core/planner/grasp.h"
#include "core/geometry/silhouette.h"

namespace binpick::core::oracle {

/// One admissible-or-not way of closing the two jaws at a pose.
struct Candidate {
  double t1 = 0.0;  ///< finger 1 contact height p.n (world frame), top of its free gap.
  double t2 = 0.0;  ///< finger 2 contact height p.n, bottom of its free gap; t2 > t1.
  double w = 0.0;   ///< aperture t2 - t1 > 0.
  int gap1 = 0;     ///< index of finger 1's free gap, bottom-up (0 = the lower infinite gap).
  int gap2 = 0;     ///< index of finger 2's free gap (last = the upper infinite gap).
  bool within_opening = true;  ///< w <= max_opening.
};

/// What the jaws see at one pose.
struct PoseEvaluation {
  std::vector<Interval> blocked;    ///< merged blocked intervals of t, bottom-up.
  std::vector<Interval> free_gaps;  ///< free gaps of t, bottom-up; first lo = -inf, last hi = +inf.
  std::vector<Candidate> candidates;  ///< every finger placement, w not yet limited.
};

struct OracleTolerances {
  /// A candidate at a pose "is" the planner's grasp when both contact heights agree
  /// within this.
  double height = 1e-9;
  /// Local minimum check: every continued candidate near the pose has w >= w0 - this.
  /// The oracle compares itself with itself here: its rounding is ~1e-17 m, so this can
  /// be tiny, which lets a probe at radius 1e-7 see slopes down to 1e-6 m/rad (a vertex
  /// 1 um outside the edge it should project on).
  double rise = 1e-13;
  /// A refined minimum is strict when w rises by more than this at every probe of radius
  /// 1e-6 (a strict minimum rises by about its slope x 1e-6; a flat valley by ~1e-18).
  double strict_rise = 1e-12;
  /// Grid: a strict minimum has w < w(neighbour) - this for all 8 neighbours (flat
  /// valleys, where w is constant up to rounding, are not strict).
  double strict = 1e-10;
  /// w below this is no grasp (the jaws closing on nothing).
  double aperture = 1e-9;
  /// The jaws are evaluated this much shorter at each end. 0 = GRASP-MODEL exactly (a jaw
  /// end touching a wall blocks the jaw); a nanometre makes touching allowed, as the
  /// planner decided (its valley ranges may end, or even have zero width, where a jaw end
  /// is exactly at a wall).
  double jaw_end_clearance = 0.0;
};

/// Result of "is this pose a local minimum of w with aperture w0?".
struct LocalMinimumCheck {
  bool candidate_found = false;  ///< a candidate with the given contact heights exists.
  bool is_local_minimum = false;
  double w = 0.0;  ///< oracle aperture at the pose (when found).
  /// Largest probe radius r (rad, and r L laterally) such that w >= w0 - tolerance at
  /// every probe of radius <= r; 0 when not a minimum. A minimum whose basin is narrower
  /// than the largest probe (1e-3) is still a local minimum, but a fragile one.
  double basin_radius = 0.0;
  /// Lowest w - w0 over the probes at radius 1e-6: > 0 for a strict minimum (rising in
  /// every direction, about slope x 1e-6), ~0 in a flat valley.
  double min_rise = 0.0;
  int neighbours_tested = 0;   ///< neighbour poses where the candidate continues.
  int neighbours_missing = 0;  ///< neighbour poses where it does not exist.
  /// Of those, within radius 1e-6: > 0 when the pose is on the edge of the candidate's
  /// domain (the strip about to leave the part, a gap about to close).
  int missing_near = 0;
  double worst_theta = 0.0, worst_delta = 0.0, worst_w = 0.0;  ///< lowest neighbour,
  double worst_t1 = 0.0, worst_t2 = 0.0;                       ///< and its contacts.
  std::string Describe() const;
};

/// A strict local minimum of w found on the (theta, delta) grid.
struct GridMinimum {
  double theta = 0.0;  ///< in [0, pi): each physical pose once (finger swap folded).
  double delta = 0.0;
  double t1 = 0.0, t2 = 0.0, w = 0.0;
  Vec2 center = Vec2::Zero();  ///< midpoint between the contact lines on the jaw axis.
};

/// How one finger touches the part at its contact height (diagnostics for minima).
enum class ContactKind {
  kFlush,         ///< a boundary segment lies along the jaw (S).
  kVertex,        ///< the jaw touches one vertex inside the strip (V).
  kBridge,        ///< the jaw's two ends rest on the boundary, nothing between (C, a bridge).
  kEnd,           ///< only one jaw end touches an edge (a sliding contact).
  kVertexAndEnd,  ///< a vertex and one jaw end on an edge (a notch with a short leg).
  kTwoVertices,   ///< two vertices, nothing else (a chord across a slot: S-like).
  kOther,         ///< anything else.
};
const char* ContactKindName(ContactKind kind);

struct GridSettings {
  int theta_steps = 180;  ///< samples of theta over [0, pi).
  int delta_steps = 96;   ///< samples of delta across the silhouette's extent.
  bool confirm = true;    ///< refine and confirm each strict minimum (else: raw grid minima).
};

struct GridResult {
  /// Interior strict minima, w <= max_opening, each confirmed: Refine() descends from the
  /// grid point (restarting from the lowest probe when CheckLocalMinimum finds one) to a
  /// pose where CheckLocalMinimum holds with min_rise > tolerances.strict_rise. Grid points
  /// descending to the same minimum give one. A refined pose on the edge of the domain
  /// (missing_near > 0) counts as a boundary minimum instead.
  std::vector<GridMinimum> strict_minima;
  std::vector<GridMinimum> refined;  ///< the refined pose of each strict minimum.
  /// Grid points lower than their 8 neighbours whose refinement descends to no minimum (a
  /// narrow ravine sampled by the grid, typically sloping down to where the strip leaves
  /// the part, w -> 0): not minima of the continuous w; counted only.
  int unconfirmed = 0;
  /// Grid minima whose refinement was still descending after its restarts (slowly, along
  /// a curved ravine): the last pose reached; the caller can classify its contacts.
  std::vector<GridMinimum> unresolved;
  /// Grid points lower than their 8 neighbours whose refinement ends on a flat valley (a
  /// non-strict minimum: typically the end of a trapezoid or triangle valley, which the
  /// grid samples as a corner); counted only (flat valleys are checked exactly elsewhere).
  int flat = 0;
  /// Grid points lower than every neighbour where the candidate continues but with some
  /// neighbour where it ceases to exist (the strip leaves the part, a gap becomes narrower
  /// than a finger), or whose refinement ends on such an edge: minima at the edge of the
  /// domain, not stable grasps; counted only.
  int boundary_minima = 0;
  double theta_step = 0.0;  ///< rad.
  double delta_step = 0.0;  ///< m.
  double radius = 0.0;      ///< extent of the silhouette around its bounding-box centre.
};

class ApertureOracle {
 public:
  ApertureOracle(const Silhouette& silhouette, const Grasper& grasper,
                 OracleTolerances tolerances = {});

  /// Exact evaluation at one pose.
  PoseEvaluation Evaluate(double theta, double delta) const;

  /// Candidates with w <= max_opening.
  std::vector<Candidate> AdmissibleCandidates(double theta, double delta) const;

  /// Is the pose (theta, delta), with finger 1 at height t1 and finger 2 at t2, a local
  /// minimum of w? The candidate is followed to exact evaluations at 32 directions on 5
  /// radii r = 1e-7 ... 1e-3 around the pose (each radius's directions turned, 160 in all;
  /// rotation about the grasp centre by r rad combined with a lateral shift of r L),
  /// matched by contact heights. It is a local minimum when w >= w0 - tolerances.rise at
  /// every probe with r <= 1e-6 (second-order terms, ~ w r^2 / 2 <= 3e-14, stay below
  /// it); basin_radius tells how far beyond that it holds. Probes where the candidate does
  /// not continue are skipped (and counted).
  LocalMinimumCheck CheckLocalMinimum(double theta, double delta, double t1, double t2) const;

  /// Every strict local minimum of w on a regular grid over theta in [0, pi) (theta + pi is
  /// the finger swap: delta -> -delta, (t1, t2) -> (-t2, -t1)) and delta = c.u + e with c
  /// the bounding-box centre and e over [-R - L/2, R + L/2].
  GridResult GridMinima(const GridSettings& settings) const;

  /// Descends from a pose along the candidate with heights (t1, t2) by a compass search
  /// over exact evaluations (rotation about the grasp centre and lateral shift, starting
  /// at the given steps, down to 1e-11 rad), to locate a strict minimum found on the grid.
  GridMinimum Refine(const GridMinimum& start, double theta_step, double delta_step) const;

  /// How finger 1 (finger = 1, contact height t1) or finger 2 touches the part at a pose:
  /// boundary points in the strip within `tolerance` of the contact height.
  ContactKind ClassifyContact(double theta, double delta, int finger, double height,
                              double tolerance) const;
  /// The same, spelled out: every touching point with its lateral position s (relative
  /// to delta), whether it is a vertex or a jaw end, and the boundary segment (vertex
  /// indices in the order of the input contours).
  std::string DescribeContact(double theta, double delta, double height, double tolerance) const;

  /// A boundary segment lying along a jaw: its length and the length of its part inside
  /// the jaw's strip (how much of the edge the jaw covers, or of the jaw the edge).
  struct FlushPiece {
    double length = 0.0;
    double overlap = 0.0;
  };
  /// Every boundary segment whose part inside the strip at pose (theta, delta) lies within
  /// `tolerance` of the contact height `height` at both ends and is longer than zero.
  std::vector<FlushPiece> FlushPieces(double theta, double delta, double height,
                                      double tolerance) const;

  /// Bounding-box centre and the radius of the silhouette around it.
  const Vec2& Centre() const { return centre_; }
  double Radius() const { return radius_; }

 private:
  struct Segment {
    int a = 0, b = 0;  // vertex indices
  };
  // Evaluation in a frame whose vertices have been projected: pu[k] = (p_k - c).u,
  // pn[k] = (p_k - c).n. Heights returned relative to c (add c.n for world).
  void EvaluateProjected(const std::vector<double>& pu, const std::vector<double>& pn, double e,
                         PoseEvaluation* out) const;
  bool InsideProjected(const std::vector<double>& pu, const std::vector<double>& pn, double x,
                       double y) const;
  void Project(double theta, std::vector<double>* pu, std::vector<double>* pn) const;
  struct Touch {
    double s = 0.0;     // lateral position relative to delta
    bool clip = false;  // a jaw end on an edge (not a vertex)
    int segment = 0;
  };
  // Boundary points in the strip within `tolerance` of `height`; `flush` when a piece of
  // a segment longer than 1e-6 m lies along the jaw.
  std::vector<Touch> Touches(double theta, double delta, double height, double tolerance,
                             bool* flush) const;
  // Nearest candidate (heights relative to the same reference) within `tolerance`, or -1.
  static int Match(const std::vector<Candidate>& candidates, double t1, double t2,
                   double tolerance);

  Grasper grasper_;
  OracleTolerances tolerances_;
  Vec2 centre_ = Vec2::Zero();
  double radius_ = 0.0;
  std::vector<Vec2> points_;              // relative to centre_
  std::vector<Segment> segments_;         // every boundary segment
  std::vector<std::vector<int>> closed_;  // vertex loops of closed contours
};

}  // namespace binpick::core::oracle
