// Internal to the grasp planner (namespace core::planner; users include core/planner/grasp.h):
// collision of a finger body with the part (the free windows of a jaw at one orientation and
// height) and the contact of one finger on one primitive.
#pragma once

#include <vector>

#include "core/planner/internal/context.h"

namespace binpick::core::planner {

// ----------------------------------------------------------------------------------------
// Collision of a finger body (the rectangle of length L and the finger thickness behind its
// contact line) with the part.

/// The windows c in [c_lo, c_hi] (frame phi) for which the finger rectangle
/// [c - L/2, c + L/2] x (y - thickness, y) meets no boundary segment (touching is allowed).
/// Written to `free_out` as closed, sorted, disjoint intervals; the open forbidden intervals
/// meeting [c_lo, c_hi] are left in `forbidden_out` (a scratch list if null), all of them
/// whenever a window is free. (With none free, the walk stops at the first interval that
/// forbids the whole range: every forbidden interval is at least L wide, and a triangle's
/// range at most L, so on dense outlines most queries that fail end there.) `margin` as in
/// ForEachForbidden.
void FreeWindows(const Context& ctx, const Frame& frame, double y, double c_lo, double c_hi,
                 std::vector<Interval>* free_out, std::vector<Interval>* forbidden_out = nullptr,
                 double margin = 0.0);

/// !FreeWindows(ctx, phi, y, c, c).empty(), without building the list: the window c is
/// free unless an open forbidden interval contains it.
bool FingerFree(const Context& ctx, const Frame& frame, double y, double c);

/// FingerFree(ctx, frame, y, c) for a c in [c_lo, c_hi] of an earlier FreeWindows call at the
/// same frame and height y, from the forbidden intervals it left: every interval forbidding c
/// meets [c_lo, c_hi], and each is computed from its segment alone.
bool FreeAmong(const std::vector<Interval>& forbidden, double c);

/// The pairwise intersections of two interval lists, into `out` (cleared first).
void IntersectPieces(const std::vector<Interval>& a, const std::vector<Interval>& b,
                     std::vector<Interval>* out);

/// {-x : x in pieces}, sorted again, into `out` (cleared first).
void Negated(const std::vector<Interval>& pieces, std::vector<Interval>* out);

// ----------------------------------------------------------------------------------------
// One finger on one primitive.

struct FingerContact {
  bool valid = false;
  double height = 0.0;  ///< y in the finger's own frame
  Segment2 contact;
  double s_lo = 0.0, s_hi = 0.0;  ///< lateral extent of the contact (own frame)
};

/// Contact of the jaw at (phi, c) on an S or V primitive.
FingerContact ContactAt(const Context& ctx, int k, const Frame& frame, double c);

/// Lateral range (own frame) of jaw positions touching an S or V primitive (the valley):
/// S: the window overlaps the edge's projection [s0, s1] (length l) by at least
/// m = max(eps, min(M, l, L)), M = Grasper::min_jaw_overlap: the paper's rule by default,
/// |delta - d| <= |l - L| / 2 (the jaw within the edge, or the edge within the jaw); V: the
/// vertex strictly inside the window (an open range shrunk by eps). A slot bridge (S
/// chord): the window contains both corners, |delta - d| <= (L - l) / 2.
Interval ValleyRange(const Context& ctx, int k, const Frame& frame);

/// Valley pieces narrower than this (m) are ill-conditioned (a jaw end exactly against a
/// wall; any lateral error puts the jaw into it) and dropped.
inline double MinValleyWidth(const Context& ctx) { return 1e-6 * ctx.grasper.finger_length; }

/// Whether the S primitive is flush at orientation phi (mu = 0 geometry).
bool Flush(const Context& ctx, int k, double phi);

/// Gradient point (d/dtheta, d/ddelta) of a contact point at world `x` on a line of
/// direction `b` (b = zero: a vertex), in the frame theta of finger 1.
Vec2 Gradient(const Vec2& x, const Vec2& b, const Frame& frame);

/// Proper crossing of segments [p1, p2] and [q1, q2].
bool ProperlyCross(const Vec2& p1, const Vec2& p2, const Vec2& q1, const Vec2& q2);

/// Capture half-width of a C finger at its bridge: how far the jaw may be shifted laterally
/// with its window still inside the notch mouth (start of leg 1 to end of leg 2).
double CaptureHalfWidth(const Context& ctx, int k, const Frame& frame, const Bridge& bridge);

}  // namespace binpick::core::planner
