// The valley solver of trapezoids and triangles (core/planner/internal/solvers.h): flat
// valleys in delta, trimmed by the collision of both finger bodies.
#include <algorithm>

#include "core/planner/internal/finger.h"
#include "core/planner/internal/solvers.h"

namespace binpick::core::planner {
namespace {

// A triangle's finger 1 lies flush on its S at the S's own orientation and height: its free
// windows are the S's alone, whatever the V. On spiky outlines most S primitives have none
// (another spike enters the finger body wherever it lies), and each met some 20 V's that a
// query per pair ruled out one by one. After kValleyFailuresBeforeCheck such pairs, the S's
// whole valley is checked once; a blocked S then ends each of its later triangles at once.
constexpr signed char kValleyFree = -1;     ///< checked: some window may be free
constexpr signed char kValleyBlocked = -2;  ///< checked: no window at all
constexpr signed char kValleyFailuresBeforeCheck = 2;

/// Whether finger 1 on S primitive k, flush at its own orientation, has no free window
/// as wide as MinValleyWidth anywhere in its valley: the windows of the finger rectangle
/// shrunk by eps, whose forbidden intervals lie within those of every triangle's finger 1
/// on k (the same frame, a height within the rounding of this one, a range within this
/// one), so that "blocked" here means no free piece in any of them.
bool WholeValleyBlocked(const Context& ctx, int k) {
  const Frame frame{ctx.set.primitives[k].a, ctx.frames[k].u, ctx.frames[k].n};
  const Interval range = ValleyRange(ctx, k, frame);
  if (range.Empty()) return true;
  const FingerContact contact = ContactAt(ctx, k, frame, range.Mid());
  if (!contact.valid) return false;
  WindowBuffers& buffers = Buffers();
  FreeWindows(ctx, frame, contact.height, range.lo, range.hi, &buffers.valley_free,
              &buffers.valley_forbidden, ctx.eps);
  return std::none_of(buffers.valley_free.begin(), buffers.valley_free.end(),
                      [&](const Interval& w) { return w.Width() >= MinValleyWidth(ctx); });
}

/// ValleyBlocked's state of S primitive k: true once it is known blocked; checked after
/// kValleyFailuresBeforeCheck failures (NoteValleyFailure).
bool ValleyBlocked(const Context& ctx, int k) {
  signed char& state = ctx.valley_state[static_cast<size_t>(k)];
  if (state == kValleyFailuresBeforeCheck) {
    state = WholeValleyBlocked(ctx, k) ? kValleyBlocked : kValleyFree;
  }
  return state == kValleyBlocked;
}

void NoteValleyFailure(const Context& ctx, int k) {
  signed char& state = ctx.valley_state[static_cast<size_t>(k)];
  if (state >= 0 && state < kValleyFailuresBeforeCheck) ++state;
}

/// The windows delta (frame of finger 1) at which both fingers touch their primitives and
/// their contacts overlap as the configuration needs (triangle: the vertex strictly inside
/// the S contact; trapezoid: the two contact intervals overlap with positive length); empty
/// if none.
Interval ValleyOverlap(const Context& ctx, GraspType type, int p, int q, const Frame& fr1,
                       const Frame& fr2) {
  const Interval kNone{1.0, 0.0};
  const Interval r1 = ValleyRange(ctx, p, fr1);
  const Interval r2c = ValleyRange(ctx, q, fr2);
  Interval range{std::max(r1.lo, -r2c.hi), std::min(r1.hi, -r2c.lo)};
  const Vec2& u = fr1.u;
  const Primitive& P = ctx.set.primitives[p];
  const Primitive& Q = ctx.set.primitives[q];
  const double L = ctx.grasper.finger_length;
  const double s_p0 = std::min(P.segment.a.dot(u), P.segment.b.dot(u));
  const double s_p1 = std::max(P.segment.a.dot(u), P.segment.b.dot(u));
  if (type == GraspType::kTriangle) {
    // The vertex projects strictly inside the S contact: inside the edge, and inside the
    // window (the V's valley range).
    const Vec2 v = 0.5 * (Q.segment.a + Q.segment.b);
    const double s = v.dot(u);
    if (!(s > s_p0 + ctx.eps && s < s_p1 - ctx.eps)) return kNone;
  } else {
    // The two contact intervals overlap with positive length: the window meets the common
    // part of the two edges' projections.
    const double q0 = std::min(Q.segment.a.dot(u), Q.segment.b.dot(u));
    const double q1 = std::max(Q.segment.a.dot(u), Q.segment.b.dot(u));
    const double lo = std::max(s_p0, q0), hi = std::min(s_p1, q1);
    if (!(hi - lo > ctx.eps)) return kNone;
    range.lo = std::max(range.lo, lo - 0.5 * L + ctx.eps);
    range.hi = std::min(range.hi, hi + 0.5 * L - ctx.eps);
  }
  return range;
}

}  // namespace

void SolveValley(const Context& ctx, GraspType type, int p, int q, double theta, double theta_half,
                 std::vector<Grasp>* out, const Frame* frame1) {
  const Frame fr1 = frame1 != nullptr ? *frame1 : FrameAt(theta), fr2 = FrameAt(theta + M_PI);
  const Interval range = ValleyOverlap(ctx, type, p, q, fr1, fr2);
  if (range.Empty()) return;

  // Trim by the collision of both finger bodies (flush fingers: the valley is flat, so
  // the aperture can be checked first).
  const FingerContact f1 = ContactAt(ctx, p, fr1, range.Mid());
  const FingerContact f2 = ContactAt(ctx, q, fr2, -range.Mid());
  if (!f1.valid || !f2.valid) return;
  const bool flush1 = Flush(ctx, p, fr1.phi), flush2 = Flush(ctx, q, fr2.phi);
  if (flush1 && flush2 && !ApertureAdmissible(ctx, -f2.height - f1.height)) return;
  WindowBuffers& buffers = Buffers();
  std::vector<Interval>& pieces = buffers.pieces;
  pieces.assign(1, range);
  // Pieces narrower than the minimum stay narrower after any intersection: they are dropped
  // after each finger, so a pair that finger 1 already rules out costs no query of finger 2,
  // and finger 2 queries only the span of the pieces left (the windows outside it cannot
  // meet them; the grid query shrinks with it).
  const auto drop_narrow = [&] {
    pieces.erase(
        std::remove_if(pieces.begin(), pieces.end(),
                       [&](const Interval& piece) { return piece.Width() < MinValleyWidth(ctx); }),
        pieces.end());
  };
  const bool triangle = type == GraspType::kTriangle;  // finger 1 on S at its own frame
  if (flush1) {
    if (triangle && ValleyBlocked(ctx, p)) return;
    FreeWindows(ctx, fr1, f1.height, range.lo, range.hi, &buffers.free, &buffers.forbidden1);
    IntersectPieces(pieces, buffers.free, &buffers.next);
    pieces.swap(buffers.next);
    drop_narrow();
    if (pieces.empty()) {
      if (triangle) NoteValleyFailure(ctx, p);
      return;
    }
  }
  if (flush2) {
    FreeWindows(ctx, fr2, f2.height, -pieces.back().hi, -pieces.front().lo, &buffers.free,
                &buffers.forbidden2);
    Negated(buffers.free, &buffers.negated);
    IntersectPieces(pieces, buffers.negated, &buffers.next);
    pieces.swap(buffers.next);
  }
  drop_narrow();
  if (pieces.empty()) return;
  const Interval best =
      *std::max_element(pieces.begin(), pieces.end(),
                        [](const Interval& a, const Interval& b) { return a.Width() < b.Width(); });
  Pose pose;
  pose.theta = theta;
  pose.theta_half = theta_half;
  pose.delta = best.Mid();
  pose.delta_range = best;
  const FingerContact g1 = ContactAt(ctx, p, fr1, pose.delta);
  const FingerContact g2 = ContactAt(ctx, q, fr2, -pose.delta);
  if (!g1.valid || !g2.valid) return;
  // A finger whose windows were trimmed at this same height (a V's always is; an S's when
  // its contact height did not change) is checked against the intervals found then.
  if (!(flush1 && g1.height == f1.height ? FreeAmong(buffers.forbidden1, pose.delta)
                                         : FingerFree(ctx, fr1, g1.height, pose.delta))) {
    return;
  }
  if (!(flush2 && g2.height == f2.height ? FreeAmong(buffers.forbidden2, -pose.delta)
                                         : FingerFree(ctx, fr2, g2.height, -pose.delta))) {
    return;
  }
  Finish(ctx, type, p, q, pose, fr1, g1.height, -g2.height, g1.contact, g2.contact, out);
}

}  // namespace binpick::core::planner
