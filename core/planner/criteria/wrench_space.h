// Planar wrench space of a two-finger grasp (Ferrari & Canny 1992; Miller & Allen 1999).
//
// Contact model: each jaw touches the part along its contact segment (Grasp::contacts);
// the contacts are the segment's two ends (one point when it is shorter than 1e-9 m).
// The pad pushes along its closing direction n(theta) (finger 1) or -n(theta) (finger 2)
// with a unit normal force, and Coulomb friction mu allows a tangential force up to mu:
// the friction cone's two edges f = n_i +- mu t, t = u(theta). The part's edges are taken
// flush with the flat pads (the planner's grasps are stable flush or vertex contacts), so
// the pad's normal is the contact normal.
//
// A primitive wrench is w = (f_x, f_y, tau / rho) with tau = (p - c) x f the torque about
// the estimated centroid c (the silhouette's area centroid) and rho the torque scale: the
// silhouette's radius of gyration, so force and torque have the same unit.
//
// mu: the grasper's pad friction (Grasper::friction, the scenario's gripper.pad_friction);
// with mu = 0 (the paper's frictionless model) the cones are rays, the wrench set is flat
// and every grasp would score 0, so kFallbackFriction is used instead.
#pragma once

#include <vector>

#include "core/planner/criteria/convex_hull3.h"
#include "core/planner/ranking.h"

namespace binpick::core {

/// mu used when the grasper has none (the paper's mu = 0).
constexpr double kFallbackFriction = 0.5;

/// The friction coefficient of the wrench model: grasper.friction, or kFallbackFriction
/// when it is 0.
double WrenchFriction(const Grasper& grasper);

/// The torque scale rho, m: the radius of gyration, or 1 when the silhouette is empty.
double TorqueScale(const RankingContext& context);

/// The primitive wrenches (2 per contact point: the cone edges) of `grasp` about `centroid`.
std::vector<Vec3> ContactWrenches(const std::array<Segment2, 2>& contacts, double theta,
                                  const Vec2& centroid, double mu, double rho);

/// Ferrari-Canny epsilon (L1 / sum hull) of a set of primitive wrenches: the radius of
/// the largest origin-centred ball in their convex hull; 0 when not force-closure.
double EpsilonOf(const std::vector<Vec3>& wrenches);

}  // namespace binpick::core
