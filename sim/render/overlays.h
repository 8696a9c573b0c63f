// What the planner saw, as overlays for sim::Renderer (world frame, metres), in the
// colours of the README's "Rendering" section:
// - the laser's path: every measurement of the break-point search in order, a dot at the
//   measured point (random points light grey, marches cyan, following orange, bisection
//   magenta; no return: a small dark grey dot at the aim on the floor) joined by thin
//   segments coloured like the measurement they lead to, the origin a larger white dot;
// - the extracted silhouette: yellow polylines; its primitives over it: straight edges
//   (S) blue, convex vertices (V) green, concave vertices (C) red (core/grasp.h);
// - grasps: the two fingers (GripperDef's finger_length x finger_thickness x
//   finger_depth boxes behind the contact lines) as translucent boxes, rank 1 orange,
//   2 violet, 3 teal, as in Figure 3 of the paper.
#pragma once

#include <vector>

#include "core/silhouette/breakpoint_follower.h"
#include "core/planner/grasp.h"
#include "core/geometry/silhouette.h"
#include "sim/pick/gripper_def.h"
#include "sim/render/renderer.h"

namespace binpick::sim {

/// Overlay colours (opaque; the fingers use kGraspRankColours with kFingerAlpha).
inline constexpr Rgba kRandomColour{0.85f, 0.85f, 0.85f, 1.0f};
inline constexpr Rgba kMarchColour{0.0f, 0.9f, 1.0f, 1.0f};
inline constexpr Rgba kFollowColour{1.0f, 0.55f, 0.0f, 1.0f};
inline constexpr Rgba kBisectColour{1.0f, 0.0f, 1.0f, 1.0f};
inline constexpr Rgba kNoReturnColour{0.25f, 0.25f, 0.25f, 1.0f};
inline constexpr Rgba kOriginColour{1.0f, 1.0f, 1.0f, 1.0f};
inline constexpr Rgba kSilhouetteColour{1.0f, 1.0f, 0.0f, 1.0f};
inline constexpr Rgba kStraightColour{0.0f, 0.35f, 1.0f, 1.0f};
inline constexpr Rgba kConvexColour{0.0f, 1.0f, 0.0f, 1.0f};
inline constexpr Rgba kConcaveColour{1.0f, 0.0f, 0.0f, 1.0f};
inline constexpr Rgba kGraspRankColours[3] = {
    {1.0f, 0.5f, 0.0f, 1.0f}, {0.6f, 0.1f, 1.0f, 1.0f}, {0.0f, 0.8f, 0.7f, 1.0f}};
inline constexpr float kFingerAlpha = 0.5f;

/// Line thickness of the overlays: `line_radius` (m) for the silhouette and the
/// primitives' edges; the laser path is drawn at half of it, dots at 1.5 to 3 times it.
struct OverlayScale {
  double line_radius = 0.002;
};

/// The laser's path of a break-point search: `result.trace` in order, lifted by `lift`
/// (m) above the measured points.
Overlay LaserPathOverlay(const core::BreakpointResult& result, const OverlayScale& scale,
                         double lift = 0.002);

/// The silhouette's contours and its primitives at height z (world, m): contours
/// yellow, S edges blue (slot bridges too), V vertices green, C vertices red (a C whose
/// legs are not adjacent: the bridge between its legs' ends, red).
Overlay SilhouetteOverlay(const core::Silhouette& silhouette,
                          const std::vector<core::Primitive>& primitives, double z,
                          const OverlayScale& scale);

/// The fingers of up to three grasps (best first) as translucent boxes: finger 1 on the
/// -n side of its contact line, finger 2 on the +n side, from the fingertips at tip_z up
/// by finger_depth.
Overlay GraspFingersOverlay(const std::vector<core::Grasp>& grasps, const GripperDef& gripper,
                            double tip_z, int count = 3);

/// Where the fingertips of an unexecuted grasp are drawn: insertion_depth below the
/// search's origin, but not below the floor (z = 0).
double FingertipDrawHeight(const core::BreakpointResult& result, const GripperDef& gripper);

}  // namespace binpick::sim
