// Internal to the grasp planner (namespace core::planner; users include core/planner/grasp.h):
// the solvers of the four grasp configurations (trapezoid, triangle, tunnel, butterfly; each
// in core/planner/solve_<name>.cc), the valley solver the first two share, the assembly of a
// grasp, and the dispatch of a candidate pair to its solver (core/planner/grasp.cc).
#pragma once

#include <vector>

#include "core/planner/internal/context.h"

namespace binpick::core::planner {

/// Resolution of an orientation tolerance where its limit falls short of the search range.
constexpr double kReachResolution = 1e-7;  // rad

/// The reach h <= h_max of an orientation tolerance: valid_both(h) (the grasp holds at theta
/// - h and theta + h) at h_max j / 8 for j = 1..8 in turn; at the first step that fails,
/// bisection between it and the step before, to kReachResolution (a limit inside the range,
/// a chain vertex or a leg's end, would otherwise be understated by up to h_max / 8). With
/// `interval` (the orientations where the grasp holds are known to form one interval, which
/// contains theta), valid_both(h_max) alone decides the whole range.
template <typename ValidBoth>
double Reach(double h_max, ValidBoth&& valid_both, bool interval = false) {
  if (!(h_max > 0.0)) return 0.0;
  constexpr int kSteps = 8;
  for (int j = interval ? kSteps : 1; j <= kSteps; ++j) {
    if (valid_both(h_max * j / kSteps)) continue;
    double lo = interval ? 0.0 : h_max * (j - 1) / kSteps, hi = h_max * j / kSteps;
    while (hi - lo > kReachResolution) {
      const double mid = 0.5 * (lo + hi);
      (valid_both(mid) ? lo : hi) = mid;
    }
    return lo;
  }
  return h_max;
}

/// Reach with valid_both(h) = valid(theta - h) && valid(theta + h).
template <typename Valid>
double SymmetricReach(double theta, double h_max, Valid&& valid) {
  return Reach(h_max, [&](double h) { return valid(theta - h) && valid(theta + h); });
}

// ----------------------------------------------------------------------------------------
// Grasp assembly.

struct Pose {
  double theta = 0.0, theta_half = 0.0;
  double delta = 0.0;
  Interval delta_range;
};

inline bool ApertureAdmissible(const Context& ctx, double w) {
  return w > 0.0 && w <= ctx.grasper.max_opening;
}

/// `frame` is the frame of pose.theta.
inline bool Finish(const Context& ctx, GraspType type, int p, int q, const Pose& pose,
                   const Frame& frame, double t1, double t2, const Segment2& c1, const Segment2& c2,
                   std::vector<Grasp>* out) {
  const double w = t2 - t1;
  if (!(w > 0.0) || w > ctx.grasper.max_opening) return false;
  Grasp g;
  g.type = type;
  g.primitives = {p, q};
  g.theta = planner::Wrap(pose.theta);
  g.theta_range = {g.theta - pose.theta_half, g.theta + pose.theta_half};
  g.delta = pose.delta;
  g.delta_range = pose.delta_range;
  g.aperture = w;
  g.center = pose.delta * frame.u + 0.5 * (t1 + t2) * frame.n;
  g.contacts = {c1, c2};
  out->push_back(g);
  return true;
}

/// The C finger (primitive q, finger 2 when `second`) at finger-1 orientation theta.
inline Bridge BridgeFor(const Context& ctx, int q, double theta, bool second) {
  return BridgeAt(ctx.set.geometry[q], second ? theta + M_PI : theta, ctx.grasper.finger_length);
}

// ----------------------------------------------------------------------------------------
// The solvers: each appends the grasps of the pair (p = finger 1, q = finger 2) to `out`.

/// Trapezoid (S, S) and triangle (S, V): flat valleys in delta at orientation theta.
/// `frame1` is the frame of theta if given (else computed).
void SolveValley(const Context& ctx, GraspType type, int p, int q, double theta, double theta_half,
                 std::vector<Grasp>* out, const Frame* frame1 = nullptr);

/// Trapezoid (S, S): antiparallel edges (solve_trapezoid.cc).
void SolveTrapezoid(const Context& ctx, int p, int q, std::vector<Grasp>* out);
/// Triangle (S, V): an edge against a vertex (solve_triangle.cc).
void SolveTriangle(const Context& ctx, int p, int q, std::vector<Grasp>* out);
/// Tunnel (S, C): an edge against a bridged notch (solve_tunnel.cc).
void SolveTunnel(const Context& ctx, int p, int q, std::vector<Grasp>* out);
/// Butterfly (C, C): two bridged notches (solve_butterfly.cc).
void SolveButterfly(const Context& ctx, int p, int q, std::vector<Grasp>* out);

// ----------------------------------------------------------------------------------------
// Pair dispatch (grasp.cc), shared by FindGrasps and FindGraspsAllPairs.

constexpr double kPairSlack = 1e-9;  // candidates are a superset; Solve decides exactly

/// Pairs considered at all: finger 1 / finger 2 by type, each physical pair once.
bool Admissible(const Context& ctx, int p, int q);

/// Calls the solver of the pair's configuration.
void Solve(const Context& ctx, int p, int q, std::vector<Grasp>* out);

/// Whether the two orientation sets (the second turned by pi) meet, within kPairSlack.
bool OrientationsMeet(const Context& ctx, int p, int q);

/// The grasps collected in `found` (a reused buffer), sorted, in a vector of their size.
std::vector<Grasp> SortedGrasps(std::vector<Grasp>* found);

}  // namespace binpick::core::planner
