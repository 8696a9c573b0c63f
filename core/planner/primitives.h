// The primitives of a segmented silhouette (paper section III.1): straight edges (S),
// convex vertices (V) and bridged notches (C), each with its oriented segment.
#pragma once

#include <vector>

#include "core/geometry/geometry.h"
#include "core/geometry/silhouette.h"

namespace binpick::core {

struct Grasper;  // core/planner/grasp.h

enum class PrimitiveType { kStraight, kConvex, kConcave };  // S, V, C

/// A primitive of the segmented silhouette with its associated oriented segment and the
/// paper's parameters (l, a, d, h) of that segment: d = M.u(a), h = M.v(a), M the midpoint.
///
/// General case (README "Planner conventions"):
/// - S: an edge of any length, or a `bridge`: the chord P_i P_j (|P_i P_j| <= L) across a
///   slot whose vertices between lie strictly on the part side of the chord; a jaw flush on
///   it rests on the two corners. segment = the edge or the chord.
/// - V: a convex vertex; segment = length L centred on the vertex along the mean of its
///   two edge directions (the paper's S'S'' with S_i as its middle).
/// - C: a notch bridged by the jaw, its two ends resting on two legs of one contour: the
///   edge ending at `vertex` and the edge starting at `end_vertex` (adjacent legs:
///   vertex == end_vertex, the concave vertex; otherwise the vertices between lie above
///   the bridge). segment = from the start of the first leg to the end of the second.
struct Primitive {
  PrimitiveType type = PrimitiveType::kStraight;
  int contour = 0;   ///< index into Silhouette::contours.
  int vertex = 0;    ///< S: index of the edge's first vertex; V, C: index of the vertex.
  Segment2 segment;  ///< associated oriented segment.
  double l = 0.0, a = 0.0, d = 0.0, h = 0.0;
  int end_vertex = 0;   ///< S: the edge's (or chord's) last vertex; V: = vertex; C: see above.
  bool bridge = false;  ///< S only: a chord across a slot rather than an edge.
};

const char* PrimitiveTypeName(PrimitiveType type);  ///< "S", "V" or "C".

/// Segments a normalised silhouette into S, V and C primitives (section III.1).
std::vector<Primitive> SegmentPrimitives(const Silhouette& silhouette, const Grasper& grasper);

}  // namespace binpick::core
