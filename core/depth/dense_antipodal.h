// The dense baseline `dense-antipodal`: image-space antipodal grasp sampling on a depth
// image, in the manner of Dex-Net 2.0's antipodal depth-image sampler (Mahler et al.,
// RSS 2017), for a top-down parallel-jaw gripper.
//
//  1. Missing returns are filled from their nearest neighbours (the nearer surface wins,
//     so a hole is never taken for free space next to an object).
//  2. Depth edges: pixels with a 4-neighbour farther away by more than edge_jump (the
//     near side of a depth discontinuity: the rim of an object's top). Each gets an
//     outward surface normal, the world-horizontal direction of the depth gradient.
//  3. Antipodal pairs: among (a seeded subsample of) the edge pixels, pairs whose world
//     distance lies within the gripper's opening and whose normals point away from each
//     other inside the friction cone (half-angle atan(friction)) about the grasp axis.
//  4. Each sampled pair becomes a grasp: centre midway, fingers closing along the axis,
//     fingertips insertion_depth below the lower contact (raised in steps of 2.5 mm, as
//     far as min_overlap allows, until the fingers fit). Collision check against the depth
//     image: every sample point of each opened finger's volume (footprint x finger_depth)
//     and of the palm's underside must lie in front of the observed surface (free space);
//     then each finger is closed along the axis until it meets the observed surface; the
//     contacts found must be antipodal, at least min_opening apart and within 6 mm (or
//     15%) of the pair's width (else the fingers closed on something else first).
//  5. Robustness: robustness_samples perturbations of the grasp (centre, angle, depth:
//     Gaussian with position_sigma, angle_sigma, depth_sigma) are checked the same way;
//     the score is the fraction that pass. Grasps are ranked by score (then by height),
//     with near-duplicates (within 1 cm and 15 degrees of a better grasp) removed.
// Frames: world W (z up, metres) for every output; the image's pose X_WC places it.
// Determinism: every random choice comes from `seed` (splitmix64 counters); the same
// image, parameters and seed give the same grasps.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "core/depth/depth_image.h"

namespace binpick::core {

struct DenseAntipodalParams {
  // --- The gripper (sim::GripperDef's names) ---
  double finger_length = 0.03;       ///< along the contact edge, m.
  double finger_thickness = 0.01;    ///< behind the contact face, m.
  double finger_depth = 0.06;        ///< finger height below the palm, m.
  double max_opening = 0.12;         ///< m.
  double approach_margin = 0.01;     ///< fingers open this much beyond the width each side.
  double opening_clearance = 0.004;  ///< least room each side of the width when opened.
  double insertion_depth = 0.015;    ///< fingertips below the lower contact's top, m.
  double min_overlap = 0.005;        ///< least pad overlap with the part after raising, m.
  double landing_clearance = 0.003;  ///< free space required below the fingertips, m.
  Eigen::Vector2d palm_half_extents = Eigen::Vector2d(0.02, 0.075);  ///< along (u, n), m.
  // --- The sampler ---
  double friction = 0.5;           ///< friction cone of the antipodal test (Dex-Net: 0.5).
  double min_opening = 0.005;      ///< least width between the contacts, m.
  double edge_jump = 0.005;        ///< depth step that makes an edge pixel, m.
  int max_edge_pixels = 2000;      ///< edge pixels paired (a seeded subsample).
  int max_candidates = 200;        ///< antipodal pairs turned into grasps and checked.
  int max_grasps = 20;             ///< grasps returned.
  double sample_spacing = 0.0025;  ///< spacing of the collision sample points, m.
  // --- Robustness under pose noise ---
  int robustness_samples = 10;
  double position_sigma = 0.002;  ///< m, per horizontal axis.
  double angle_sigma = 0.05;      ///< rad.
  double depth_sigma = 0.002;     ///< m.
  // --- Where grasp centres may lie (world xy), and the floor ---
  Eigen::Vector2d region_min = Eigen::Vector2d::Constant(-1e9);
  Eigen::Vector2d region_max = Eigen::Vector2d::Constant(1e9);
};

/// One grasp, world frame.
struct DenseGrasp {
  /// Midpoint between the fingertips at the end of the descent; z is the fingertip
  /// height.
  Eigen::Vector3d center_W = Eigen::Vector3d::Zero();
  /// The contact edges run along (cos, sin)(theta); the fingers close along
  /// n = (-sin, cos)(theta) (core::Grasp's convention).
  double theta = 0.0;
  double opening = 0.0;  ///< width between the contacts found by closing, m.
  double top_z = 0.0;    ///< the higher of the two contacts' top heights, m.
  Eigen::Vector3d contact1_W = Eigen::Vector3d::Zero();  ///< edge points of the pair
  Eigen::Vector3d contact2_W = Eigen::Vector3d::Zero();  ///< (-n side, +n side).
  double robustness = 0.0;  ///< fraction of perturbed grasps that pass, [0, 1].
};

struct DenseAntipodalStats {
  int edge_pixels = 0;
  long long pairs_tested = 0;
  long long antipodal_pairs = 0;
  int candidates = 0;      ///< grasps checked.
  int collision_free = 0;  ///< of those, passed the nominal check.
  double time_s = 0.0;     ///< wall-clock time.
};

/// Checks params (positive sizes, counts >= 1, ...). Throws InputError naming the field.
void ValidateDenseAntipodalParams(const DenseAntipodalParams& params);

/// Best grasps first (at most max_grasps); empty when none passes (a flat floor, say).
std::vector<DenseGrasp> PlanDenseAntipodal(const DepthImage& image,
                                           const DenseAntipodalParams& params, std::uint64_t seed,
                                           DenseAntipodalStats* stats = nullptr);

}  // namespace binpick::core
