// Stable two-finger grasps: pairing of primitives (section III.2, appendix), in the
// general case. Conventions: core/grasp.h, core/primitives.h, README "Planner conventions".
//
// A pose is a local minimum of the aperture w = t2 - t1 when, with t1 the minimum of the
// heights of finger 1's active contact points and t2 the maximum of finger 2's, the convex
// hulls of the gradients d(height)/d(theta, delta) of the two fingers' contact points meet
// (w is a max of smooth functions). A contact point p at lateral coordinate s, height y,
// on a line of slope k (dy/ds in the finger frame; k = 0 for a vertex or a flush edge)
// has gradient (-s - y k, k). This gives, per configuration:
// - trapezoid (S, S): the two contact intervals overlap (flat in delta);
// - triangle (S, V): the vertex projects inside the S contact (flat in delta);
// - tunnel (S, C): the point where the two leg normals at the bridge ends meet projects
//   inside the S contact (strict minimum);
// - butterfly (C, C): the two gradient segments cross (strict minimum).
#include "core/planner/grasp.h"

#include <algorithm>
#include <array>
#include <cassert>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <sstream>
#include <utility>

#include "core/errors.h"
#include "core/planner/internal/primitives_geometry.h"
#include "core/geometry/segment_grid.h"

namespace binpick::core {

using planner::Bridge;
using planner::BridgeAt;
using planner::IntersectCircular;
using planner::PrimitiveGeometry;
using planner::PrimitiveSet;
using planner::StraightAt;
using planner::StraightContact;

namespace {

constexpr double kTwoPi = 2.0 * M_PI;
/// Side of the pairing's cells, in grasp reaches (FindGrasps, step 1).
constexpr double kCellReaches = 3.0;
/// Orientations closer than this are treated as equal (edges this close to antiparallel
/// form a trapezoid; rounding of atan2 is ~1e-16).
constexpr double kAngleTolerance = 1e-9;

std::string Number(double v) {
  std::ostringstream out;
  out.precision(17);
  out << v;
  return out.str();
}

// ----------------------------------------------------------------------------------------
// Planner context: primitives, the edge grid for collision checks, tolerances.

/// Cell coordinates [x0, x1] x [y0, y1] of a primitive's grown contact region (FindGrasps).
struct CellRange {
  int64_t x0, x1, y0, y1;
};

/// One piece in [0, 2 pi) of a primitive's orientation set; `tagged` is ~prim for the second
/// piece of a set that wraps past 2 pi, prim otherwise.
struct OrientationPiece {
  double lo, hi;
  int tagged, prim;
};

/// A piece as listed in one cell, with what the pairing tests before touching the
/// primitives (CellEntryFlags): a pair is handled in the cell at the lower corner of the
/// intersection of its two cell ranges, i.e. where, in x and in y, one of the two
/// primitives' ranges starts.
struct CellEntry {
  double lo, hi;
  int prim;
  unsigned flags;
};
enum CellEntryFlags : unsigned {
  kFirstColumn = 1,  ///< the cell is in the first column of the primitive's range
  kFirstRow = 2,     ///< ... in its first row
  kWraps = 4,        ///< the primitive's set wraps past 2 pi (two pieces)
  kWrappedPiece = 8  ///< this is the second piece [0, hi - 2 pi] of a wrapping set
};

/// Frame of an S primitive at its own orientation a: u(a), n(a), the projection [s0, s1]
/// of its segment on u and its height h.
struct StraightFrame {
  Vec2 u = Vec2::Zero(), n = Vec2::Zero();
  double s0 = 0.0, s1 = 0.0, h = 0.0;
};

/// Memory the planner reuses from one call to the next on the same thread (its vectors
/// keep their capacity), so that repeated calls do not touch fresh pages: the primitives,
/// the edge grid and the pairing's temporaries. Kept until the thread ends.
struct Scratch {
  PrimitiveSet set;
  std::vector<Interval> orientation, join_orientation;
  std::vector<Segment2> edges;
  SegmentGrid grid;
  // FindGrasps
  std::vector<StraightFrame> frames;
  std::vector<signed char> valley_state;
  std::vector<Box2> regions;
  std::vector<CellRange> ranges;
  std::vector<unsigned char> prim_cell_flags;
  std::vector<int> prim_cells, prim_cells_start, cell_start, fill;
  std::vector<CellEntry> cell_entries;
  std::array<std::vector<OrientationPiece>, 5> pieces;
  std::vector<OrientationPiece> sorted_pieces;
  std::vector<uint64_t> sort_keys, sort_keys_tmp;
  std::vector<char> wraps;
  CellTable table;
  std::vector<Grasp> grasps;  ///< found, before sorting
};

/// The order of the orientation pieces in a list: by lower end, then by tag (each tag occurs
/// once in a list, so this is a strict total order and the sorted list is unique).
bool PieceBefore(const OrientationPiece& a, const OrientationPiece& b) {
  return a.lo < b.lo || (a.lo == b.lo && a.tagged < b.tagged);
}

/// Sorts `list` by PieceBefore: a radix sort on a 22-bit key of lo, floor(lo 2^22 / (2 pi))
/// (lo in [0, 2 pi]; a rounded product by a positive constant is non-decreasing in lo, so
/// the key is too), stable, then each run of equal keys by the comparison. The result is
/// the unique sorted order, as std::sort's.
void SortPieces(std::vector<OrientationPiece>* list, Scratch* scratch);

Scratch& ThreadScratch() {
  thread_local Scratch scratch;
  return scratch;
}

void SortPieces(std::vector<OrientationPiece>* list, Scratch* scratch) {
  std::vector<OrientationPiece>& v = *list;
  const size_t n = v.size();
  if (n < 256 || n >= (size_t{1} << 31)) {
    std::sort(v.begin(), v.end(), PieceBefore);
    return;
  }
  // Keys: the 22-bit key of lo in bits 31..52, the index in bits 0..30.
  std::vector<uint64_t>& keys = scratch->sort_keys;
  std::vector<uint64_t>& tmp = scratch->sort_keys_tmp;
  keys.resize(n);
  tmp.resize(n);
  constexpr int kKeyBits = 22;
  constexpr double kScale = 0x1.0p22 / kTwoPi;
  constexpr uint64_t kKeyMax = (uint64_t{1} << kKeyBits) - 1;
  for (size_t i = 0; i < n; ++i) {
    const double scaled = v[i].lo * kScale;  // lo >= 0 (-0 gives 0)
    const uint64_t key = scaled >= static_cast<double>(kKeyMax)
                             ? kKeyMax
                             : static_cast<uint64_t>(std::max(scaled, 0.0));
    keys[i] = (key << 31) | static_cast<uint64_t>(i);
  }
  // Digits of 8 bits below 4,096 pieces (3 passes), of 11 bits above (2 passes): the cost
  // of the bucket counts stays below that of the pieces.
  const int digit = n < 4096 ? 8 : 11;
  const uint64_t mask = (uint64_t{1} << digit) - 1;
  std::array<uint32_t, size_t{1} << 11> count;
  for (int shift = 31; shift < 31 + kKeyBits; shift += digit) {
    std::fill(count.begin(), count.begin() + static_cast<std::ptrdiff_t>(mask + 1), 0u);
    for (const uint64_t k : keys) ++count[(k >> shift) & mask];
    if (count[(keys[0] >> shift) & mask] == n) continue;  // one digit value: no-op
    uint32_t sum = 0;
    for (size_t d = 0; d <= mask; ++d) {
      const uint32_t here = count[d];
      count[d] = sum;
      sum += here;
    }
    for (const uint64_t k : keys) tmp[count[(k >> shift) & mask]++] = k;
    keys.swap(tmp);
  }
  std::vector<OrientationPiece>& out = scratch->sorted_pieces;
  out.resize(n);
  constexpr uint64_t kIndex = (uint64_t{1} << 31) - 1;
  for (size_t i = 0; i < n; ++i) out[i] = v[keys[i] & kIndex];
  // Runs of equal keys (lo within 2 pi / 2^22, e.g. the wrapped pieces at 0): by the comparison.
  for (size_t i = 0; i < n;) {
    size_t j = i + 1;
    while (j < n && (keys[j] >> 31) == (keys[i] >> 31)) ++j;
    if (j - i > 1)
      std::sort(out.begin() + static_cast<std::ptrdiff_t>(i),
                out.begin() + static_cast<std::ptrdiff_t>(j), PieceBefore);
    i = j;
  }
  v.swap(out);
}

StraightFrame FrameOf(const Primitive& p, const PrimitiveGeometry& g) {
  StraightFrame f;
  f.u = g.u;  // = Direction(p.a), LeftNormal(p.a) (BuildPrimitives)
  f.n = g.n;
  f.s0 = std::min(p.segment.a.dot(f.u), p.segment.b.dot(f.u));
  f.s1 = std::max(p.segment.a.dot(f.u), p.segment.b.dot(f.u));
  f.h = p.h;
  return f;
}

struct Context {
  Context(const Silhouette& s, const Grasper& g, Scratch* scratch);
  const Grasper& grasper;
  PrimitiveSet& set;
  std::vector<Interval>& orientation;  ///< per primitive, with the angle tolerance folded in
  /// Per primitive, the orientations at which it can carry a contact of a grasp: as
  /// `orientation`, except C: only where both bridge ends can fall within its legs.
  std::vector<Interval>& join_orientation;
  /// Per S primitive, its frame at its own orientation a (u(a), n(a) as FrameAt(a) has them).
  std::vector<StraightFrame>& frames;
  /// Per S primitive, as finger 1 of a triangle (ValleyBlocked): the number of its pairs
  /// whose finger 1 found no window so far, or kValleyFree / kValleyBlocked once checked.
  std::vector<signed char>& valley_state;
  SegmentGrid& grid;
  double eps = 0.0;  ///< length tolerance, m
};

/// Smallest cell of the finger-collision grid, in finger lengths. On circles of 5 cm radius
/// and 1,000..10,000 vertices, 0.25 to 1 were alike within the machine's noise and 2 was
/// slower; 0.5 leaves the grid as it was wherever the mean edge is at least a quarter of the
/// finger length (the benchmark's outlines).
constexpr double kMinCellFingerLengths = 0.5;

void AllEdges(const Silhouette& silhouette, std::vector<Segment2>* edges) {
  edges->clear();
  size_t count = 0;
  for (const auto& contour : silhouette.contours) count += contour.points.size();
  edges->reserve(count);
  for (const auto& contour : silhouette.contours) {
    const auto& p = contour.points;
    const size_t n = p.size();
    const size_t m = contour.closed ? n : n - 1;
    for (size_t i = 0; i < m; ++i) edges->push_back({p[i], p[(i + 1) % n]});
  }
}

Context::Context(const Silhouette& s, const Grasper& g, Scratch* scratch)
    : grasper(g),
      set(scratch->set),
      orientation(scratch->orientation),
      join_orientation(scratch->join_orientation),
      frames(scratch->frames),
      valley_state(scratch->valley_state),
      grid(scratch->grid) {
  planner::BuildPrimitives(s, g, &set, /*vertex_parameters=*/false);
  AllEdges(s, &scratch->edges);
  // The grid answers finger-rectangle queries (ForEachForbidden), whose boxes are at least
  // a finger length wide: cells much smaller than that (a finely sampled outline, edges of
  // 0.1 mm against a 3 cm finger) would make each query walk thousands of empty cells, so the
  // cell is at least half a finger length. Any cell size gives the same grasps (the grid
  // only narrows the candidates; the exact test decides).
  grid.Assign(scratch->edges, std::max(SegmentGrid::SuggestCellSize(scratch->edges),
                                       kMinCellFingerLengths * g.finger_length));
  orientation.clear();
  join_orientation.clear();
  double scale = g.finger_length + g.finger_thickness;
  for (const auto& e : grid.segments()) {
    scale = std::max({scale, e.a.cwiseAbs().maxCoeff(), e.b.cwiseAbs().maxCoeff()});
  }
  eps = 1e-10 * scale;
  orientation.reserve(set.primitives.size());
  join_orientation.reserve(set.primitives.size());
  frames.resize(set.primitives.size());
  valley_state.assign(set.primitives.size(), 0);
  for (size_t i = 0; i < set.primitives.size(); ++i) {
    if (set.primitives[i].type == PrimitiveType::kStraight) {
      frames[i] = FrameOf(set.primitives[i], set.geometry[i]);
    }
  }
  for (size_t i = 0; i < set.primitives.size(); ++i) {
    Interval o = set.geometry[i].orientation;
    switch (set.primitives[i].type) {
      case PrimitiveType::kStraight:  // parallel within the tolerance counts as parallel
        o = {o.lo - kAngleTolerance, o.hi + kAngleTolerance};
        break;
      case PrimitiveType::kConvex:  // a flush edge is an S contact, not a V one
        o = {o.lo + kAngleTolerance, o.hi - kAngleTolerance};
        break;
      case PrimitiveType::kConcave:
        break;
    }
    orientation.push_back(o);
    join_orientation.push_back(
        set.primitives[i].type == PrimitiveType::kConcave ? set.geometry[i].ends_within : o);
  }
}

/// A finger orientation phi with u = Direction(phi) and n = LeftNormal(phi), computed once
/// and passed down (one sincos per orientation instead of one per helper).
struct Frame {
  double phi = 0.0;
  Vec2 u = Vec2::Zero(), n = Vec2::Zero();
};
Frame FrameAt(double phi) { return {phi, Direction(phi), LeftNormal(phi)}; }

/// Interval lists the grasp solvers reuse from one pair to the next on the same thread.
struct WindowBuffers {
  std::vector<Interval> forbidden, forbidden1, forbidden2, free, negated, pieces, next;
  std::vector<Interval> valley_free, valley_forbidden;  ///< WholeValleyBlocked
};
WindowBuffers& Buffers() {
  thread_local WindowBuffers buffers;
  return buffers;
}

// ----------------------------------------------------------------------------------------
// Collision of a finger body (the rectangle of length L and the finger thickness behind its
// contact line) with the part.

/// The finger rectangle over the whole window range [c_lo - L/2, c_hi + L/2] x (y -
/// thickness, y) at orientation phi: calls forbid(f) for each boundary segment crossing it,
/// f the open interval of windows c whose rectangle that segment enters, until forbid
/// returns false. A `margin` > 0 shrinks the rectangle by that much on every side (its
/// forbidden intervals are then within those of the rectangle at any height within
/// `margin` of y).
template <typename Forbid>
void ForEachForbidden(const Context& ctx, const Frame& frame, double y, double c_lo, double c_hi,
                      Forbid&& forbid, double margin = 0.0) {
  const double L = ctx.grasper.finger_length, thick = ctx.grasper.finger_thickness;
  const double eps = ctx.eps;
  const double inset = eps + margin;
  const Vec2& u = frame.u;
  const Vec2& n = frame.n;
  const double s_lo = c_lo - 0.5 * L, s_hi = c_hi + 0.5 * L;
  const double y_lo = y - thick + inset, y_hi = y - inset;
  Box2 box{Vec2::Constant(1e300), Vec2::Constant(-1e300)};
  for (const double s : {s_lo, s_hi}) {
    for (const double h : {y - thick, y}) {
      const Vec2 p = s * u + h * n;
      box.lo = box.lo.cwiseMin(p);
      box.hi = box.hi.cwiseMax(p);
    }
  }
  ctx.grid.ForEachCandidate(box, [&](int k) -> bool {
    const Segment2& e = ctx.grid.segments()[k];
    const double s0 = e.a.dot(u), s1 = e.b.dot(u), y0 = e.a.dot(n), y1 = e.b.dot(n);
    // Clear of the slab or of the window range by more than eps (far more than the rounding
    // of the exact test below, which would reject the segment too): skip the divisions.
    if (std::max(y0, y1) < y_lo - eps || std::min(y0, y1) > y_hi + eps ||
        std::max(s0, s1) < s_lo - eps || std::min(s0, s1) > s_hi + eps) {
      return true;
    }
    double ta = 0.0, tb = 1.0;
    if (y1 != y0) {
      double t_lo = (y_lo - y0) / (y1 - y0), t_hi = (y_hi - y0) / (y1 - y0);
      if (t_lo > t_hi) std::swap(t_lo, t_hi);
      ta = std::max(ta, t_lo);
      tb = std::min(tb, t_hi);
      if (ta > tb) return true;
    } else if (!(y0 > y_lo && y0 < y_hi)) {
      return true;
    }
    const double sa = s0 + ta * (s1 - s0), sb = s0 + tb * (s1 - s0);
    const double m = std::min(sa, sb), M = std::max(sa, sb);
    const Interval f{m - 0.5 * L + inset, M + 0.5 * L - inset};  // open: touching is fine
    return !(f.lo < f.hi && f.hi > c_lo && f.lo < c_hi) || forbid(f);
  });
}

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
                 double margin = 0.0) {
  std::vector<Interval>& forbidden =
      forbidden_out != nullptr ? *forbidden_out : Buffers().forbidden;
  forbidden.clear();
  std::vector<Interval>& free = *free_out;
  free.clear();
  bool all_forbidden = false;
  ForEachForbidden(
      ctx, frame, y, c_lo, c_hi,
      [&](const Interval& f) {
        forbidden.push_back(f);
        all_forbidden = f.lo < c_lo && f.hi > c_hi;
        return !all_forbidden;
      },
      margin);
  if (all_forbidden) return;
  // Allowed = [c_lo, c_hi] minus the union of the open forbidden intervals.
  std::sort(forbidden.begin(), forbidden.end(),
            [](const Interval& a, const Interval& b) { return a.lo < b.lo; });
  double cursor = c_lo;
  for (const Interval& f : forbidden) {
    if (cursor > c_hi) break;
    if (f.hi <= cursor) continue;
    if (f.lo >= cursor) free.push_back({cursor, std::min(f.lo, c_hi)});
    cursor = f.hi;
  }
  if (cursor <= c_hi) free.push_back({cursor, c_hi});
}

/// !FreeWindows(ctx, phi, y, c, c).empty(), without building the list: the window c is
/// free unless an open forbidden interval contains it.
bool FingerFree(const Context& ctx, const Frame& frame, double y, double c) {
  bool free = true;
  ForEachForbidden(ctx, frame, y, c, c, [&](const Interval&) { return free = false; });
  return free;
}

/// FingerFree(ctx, frame, y, c) for a c in [c_lo, c_hi] of an earlier FreeWindows call at the
/// same frame and height y, from the forbidden intervals it left: every interval forbidding c
/// meets [c_lo, c_hi], and each is computed from its segment alone.
bool FreeAmong(const std::vector<Interval>& forbidden, double c) {
  for (const Interval& f : forbidden) {
    if (f.hi > c && f.lo < c) return false;
  }
  return true;
}

/// The pairwise intersections of two interval lists, into `out` (cleared first).
void IntersectPieces(const std::vector<Interval>& a, const std::vector<Interval>& b,
                     std::vector<Interval>* out) {
  out->clear();
  for (const auto& x : a) {
    for (const auto& y : b) {
      const Interval z{std::max(x.lo, y.lo), std::min(x.hi, y.hi)};
      if (!z.Empty()) out->push_back(z);
    }
  }
}

/// {-x : x in pieces}, sorted again, into `out` (cleared first).
void Negated(const std::vector<Interval>& pieces, std::vector<Interval>* out) {
  out->clear();
  for (auto it = pieces.rbegin(); it != pieces.rend(); ++it) out->push_back({-it->hi, -it->lo});
}

// ----------------------------------------------------------------------------------------
// One finger on one primitive.

struct FingerContact {
  bool valid = false;
  double height = 0.0;  ///< y in the finger's own frame
  Segment2 contact;
  double s_lo = 0.0, s_hi = 0.0;  ///< lateral extent of the contact (own frame)
};

/// Contact of the jaw at (phi, c) on an S or V primitive.
FingerContact ContactAt(const Context& ctx, int k, const Frame& frame, double c) {
  const Primitive& p = ctx.set.primitives[k];
  FingerContact out;
  if (p.type == PrimitiveType::kStraight) {
    const StraightContact s = StraightAt(p.segment, frame.u, frame.n, c, ctx.grasper.finger_length);
    out.valid = s.valid;
    out.height = s.height;
    out.contact = s.contact;
    out.s_lo = s.s_lo;
    out.s_hi = s.s_hi;
  } else if (p.type == PrimitiveType::kConvex) {
    const Vec2 v = 0.5 * (p.segment.a + p.segment.b);
    const double s = v.dot(frame.u);
    out.valid = std::abs(s - c) <= 0.5 * ctx.grasper.finger_length;
    out.height = v.dot(frame.n);
    out.contact = {v, v};
    out.s_lo = out.s_hi = s;
  }
  return out;
}

/// Lateral range (own frame) of jaw positions touching an S or V primitive (the valley):
/// S: the window overlaps the edge's projection [s0, s1] with positive length; V: the
/// vertex strictly inside the window. Open ranges, returned shrunk by eps. A slot bridge
/// (S chord): the window contains both corners, |delta - d| <= (L - l) / 2.
Interval ValleyRange(const Context& ctx, int k, const Frame& frame) {
  const Primitive& p = ctx.set.primitives[k];
  const double L = ctx.grasper.finger_length;
  const Vec2& u = frame.u;
  const double s0 = std::min(p.segment.a.dot(u), p.segment.b.dot(u));
  const double s1 = std::max(p.segment.a.dot(u), p.segment.b.dot(u));
  if (p.type == PrimitiveType::kConvex) {
    const double s = 0.5 * (s0 + s1);
    return {s - 0.5 * L + ctx.eps, s + 0.5 * L - ctx.eps};
  }
  // A slot bridge touches only where the jaw covers both corners (else it is a V).
  if (p.bridge) return {s1 - 0.5 * L, s0 + 0.5 * L};
  return {s0 - 0.5 * L + ctx.eps, s1 + 0.5 * L - ctx.eps};
}

/// Valley pieces narrower than this (m) are ill-conditioned (a jaw end exactly against a
/// wall; any lateral error puts the jaw into it) and dropped.
double MinValleyWidth(const Context& ctx) { return 1e-6 * ctx.grasper.finger_length; }

/// Whether the S primitive is flush at orientation phi (mu = 0 geometry).
bool Flush(const Context& ctx, int k, double phi) {
  const Primitive& p = ctx.set.primitives[k];
  if (p.type == PrimitiveType::kConvex) return true;
  return std::abs(planner::Wrap(phi - p.a)) <= kAngleTolerance;
}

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

/// Gradient point (d/dtheta, d/ddelta) of a contact point at world `x` on a line of
/// direction `b` (b = zero: a vertex), in the frame theta of finger 1.
Vec2 Gradient(const Vec2& x, const Vec2& b, const Frame& frame) {
  const Vec2& u = frame.u;
  const Vec2& n = frame.n;
  const double s = x.dot(u), y = x.dot(n);
  double k = 0.0;
  if (b.squaredNorm() > 0.0) k = b.dot(n) / b.dot(u);
  return {-s - y * k, k};
}

/// Proper crossing of segments [p1, p2] and [q1, q2].
bool ProperlyCross(const Vec2& p1, const Vec2& p2, const Vec2& q1, const Vec2& q2) {
  const auto orient = [](const Vec2& a, const Vec2& b, const Vec2& c) {
    const double v = Cross(b - a, c - a);
    return (v > 0.0) - (v < 0.0);
  };
  return orient(p1, p2, q1) * orient(p1, p2, q2) < 0 && orient(q1, q2, p1) * orient(q1, q2, p2) < 0;
}

/// Capture half-width of a C finger at its bridge: how far the jaw may be shifted laterally
/// with its window still inside the notch mouth (start of leg 1 to end of leg 2).
double CaptureHalfWidth(const Context& ctx, int k, const Frame& frame, const Bridge& bridge) {
  const PrimitiveGeometry& g = ctx.set.geometry[k];
  const Vec2& u = frame.u;
  const double L = ctx.grasper.finger_length;
  const double lo = g.leg1.a.dot(u) + 0.5 * L, hi = g.leg2.b.dot(u) - 0.5 * L;
  return std::max(0.0, std::min(bridge.center - lo, hi - bridge.center));
}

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

bool ApertureAdmissible(const Context& ctx, double w) {
  return w > 0.0 && w <= ctx.grasper.max_opening;
}

/// `frame` is the frame of pose.theta.
bool Finish(const Context& ctx, GraspType type, int p, int q, const Pose& pose, const Frame& frame,
            double t1, double t2, const Segment2& c1, const Segment2& c2, std::vector<Grasp>* out) {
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

/// Trapezoid (S, S) and triangle (S, V): flat valleys in delta at orientation theta.
/// `frame1` is the frame of theta if given (else computed).
void SolveValley(const Context& ctx, GraspType type, int p, int q, double theta, double theta_half,
                 std::vector<Grasp>* out, const Frame* frame1 = nullptr) {
  const Frame fr1 = frame1 != nullptr ? *frame1 : FrameAt(theta), fr2 = FrameAt(theta + M_PI);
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
    if (!(s > s_p0 + ctx.eps && s < s_p1 - ctx.eps)) return;
  } else {
    // The two contact intervals overlap with positive length: the window meets the common
    // part of the two edges' projections.
    const double q0 = std::min(Q.segment.a.dot(u), Q.segment.b.dot(u));
    const double q1 = std::max(Q.segment.a.dot(u), Q.segment.b.dot(u));
    const double lo = std::max(s_p0, q0), hi = std::min(s_p1, q1);
    if (!(hi - lo > ctx.eps)) return;
    range.lo = std::max(range.lo, lo - 0.5 * L + ctx.eps);
    range.hi = std::min(range.hi, hi + 0.5 * L - ctx.eps);
  }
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

void SolveTrapezoid(const Context& ctx, int p, int q, std::vector<Grasp>* out) {
  const Interval common = IntersectCircular(
      ctx.orientation[p], {ctx.orientation[q].lo - M_PI, ctx.orientation[q].hi - M_PI});
  if (common.Empty()) return;
  const double half = std::max(0.0, 0.5 * common.Width() - kAngleTolerance);
  SolveValley(ctx, GraspType::kTrapezoid, p, q, common.Mid(), half, out);
}

void SolveTriangle(const Context& ctx, int p, int q, std::vector<Grasp>* out) {
  const double theta = ctx.set.primitives[p].a;
  const Interval v = ctx.orientation[q];
  const Interval vs = IntersectCircular({theta, theta}, {v.lo - M_PI, v.hi - M_PI});
  if (vs.Empty()) return;
  // theta + pi inside the V's range; the half-range is bounded by the friction cone and
  // the V's range on both sides.
  const Interval around =
      IntersectCircular({theta - M_PI, theta + M_PI}, {v.lo - M_PI, v.hi - M_PI});
  const double cone = std::atan(ctx.grasper.friction);
  const double half = std::max(0.0, std::min({cone, theta - around.lo, around.hi - theta}));
  const Frame frame{theta, ctx.frames[p].u, ctx.frames[p].n};  // = FrameAt(theta)
  SolveValley(ctx, GraspType::kTriangle, p, q, theta, half, out, &frame);
}

/// The C finger (primitive q, finger 2 when `second`) at finger-1 orientation theta.
Bridge BridgeFor(const Context& ctx, int q, double theta, bool second) {
  return BridgeAt(ctx.set.geometry[q], second ? theta + M_PI : theta, ctx.grasper.finger_length);
}

constexpr double kLean = 1e-9;  // a leg leaning by less is not bridged (as in BridgeAt)

bool BridgeCenterAt(const PrimitiveGeometry& g, double cp, double sp, double finger_length,
                    double* center);

/// BridgeAt(g, phi, L).center, computed the same way, when the bridge is defined; its
/// validity (ends within the legs, chain above the jaw) is not checked. Root finding only.
bool BridgeCenter(const PrimitiveGeometry& g, double phi, double finger_length, double* center) {
  if (!(g.len1 > 0.0)) {  // legs not prepared by BuildPrimitives
    const Bridge b = BridgeAt(g, phi, finger_length);
    *center = b.center;
    return b.defined;
  }
  return BridgeCenterAt(g, std::cos(phi), std::sin(phi), finger_length, center);
}

/// BridgeCenter with cos phi and sin phi given (legs prepared by BuildPrimitives).
bool BridgeCenterAt(const PrimitiveGeometry& g, double cp, double sp, double finger_length,
                    double* center) {
  const Vec2 u(cp, sp), n(-sp, cp);
  const Vec2& b1 = g.unit1;
  const Vec2& b2 = g.unit2;
  const double b1n = b1.dot(n), b1u = b1.dot(u), b2n = b2.dot(n), b2u = b2.dot(u);
  if (!(b1n > kLean && b1u > kLean && b2n < -kLean && b2u > kLean)) return false;
  const Vec2& a1 = g.leg1.a;
  const Vec2& a2 = g.leg2.a;
  const Vec2 w = (a2 - a1) - finger_length * u;
  const double x = Cross(b1, b2);
  const double tau1 = Cross(w, b2) / x, tau2 = Cross(w, b1) / x;
  const Vec2 end1 = a1 + tau1 * b1;
  const Vec2 end2 = a2 + tau2 * b2;
  *center = 0.5 * (end1.dot(u) + end2.dot(u));
  return true;
}

/// The margins of BridgeValidFrom for one C primitive (they do not depend on phi).
struct ValidMargins {
  double margin = 0.0;            ///< on the leg parameters
  std::array<double, 2> chain{};  ///< on the chain's heights, per chain vertex
};
ValidMargins ValidMarginsOf(const PrimitiveGeometry& g, double finger_length) {
  ValidMargins m;
  const Vec2& a1 = g.leg1.a;
  const Vec2& a2 = g.leg2.a;
  const double x = Cross(g.unit1, g.unit2);
  const double l1 = g.len1, l2 = g.len2;
  const double size = a1.norm() + a2.norm() + l1 + l2 + finger_length;
  m.margin = 1e-9 * (l1 + l2 + finger_length + (a2 - a1).norm()) / std::abs(x) + 1e-9 * size;
  size_t k = 0;
  for (const Vec2& v : g.chain) m.chain[k++] = m.margin + 1e-9 * v.norm();
  return m;
}

/// BridgeAt(g, phi, L).valid decided from an approximation `u` of u(phi) (within 1e-14), where
/// every test of BridgeAt is decided by far more than that error: 1 valid, 0 not valid, -1
/// undecided (then BridgeAt itself decides). Margins (`margins` = ValidMarginsOf(g, L)):
/// 1e-12 on the lean tests of unit vectors, and, on the leg parameters and the chain's
/// heights, the slack of EndsWithinLegs (1e-9 of the lengths over |Cross(b1, b2)|) plus 1e-9
/// of the coordinates. Legs prepared by BuildPrimitives.
int BridgeValidFrom(const PrimitiveGeometry& g, const Vec2& u, double finger_length,
                    const ValidMargins& margins) {
  const Vec2 n(-u.y(), u.x());
  const Vec2& b1 = g.unit1;
  const Vec2& b2 = g.unit2;
  const double lean[4] = {b1.dot(n) - kLean, b1.dot(u) - kLean, -kLean - b2.dot(n),
                          b2.dot(u) - kLean};  // all > 0 in BridgeAt
  bool sure = true;
  for (const double d : lean) {
    if (d < -1e-12) return 0;
    sure = sure && d > 1e-12;
  }
  if (!sure) return -1;
  const Vec2& a1 = g.leg1.a;
  const Vec2& a2 = g.leg2.a;
  const Vec2 w = (a2 - a1) - finger_length * u;
  const double x = Cross(b1, b2);
  const double tau1 = Cross(w, b2) / x, tau2 = Cross(w, b1) / x;
  const double l1 = g.len1, l2 = g.len2;
  const double margin = margins.margin;
  const double ends[4] = {tau1, l1 - tau1, tau2, l2 - tau2};  // all >= 0 in BridgeAt
  for (const double d : ends) {
    if (d < -margin) return 0;
    sure = sure && d > margin;
  }
  if (!sure) return -1;
  const Vec2 end1 = a1 + tau1 * b1, end2 = a2 + tau2 * b2;
  const double t = 0.5 * (end1.dot(n) + end2.dot(n));
  const double eps = 1e-12 * (l1 + l2);
  size_t k = 0;
  for (const Vec2& v : g.chain) {
    const double d = v.dot(n) - (t + eps);  // > 0 in BridgeAt
    const double m = margins.chain[k++];
    if (d < -m) return 0;
    sure = sure && d > m;
  }
  return sure ? 1 : -1;
}

void SolveTunnel(const Context& ctx, int p, int q, std::vector<Grasp>* out) {
  const double theta = ctx.set.primitives[p].a;
  const double phi2 = theta + M_PI;
  if (!planner::AngleIn(phi2, ctx.set.geometry[q].ends_within)) return;  // bridge invalid
  const Frame fr2 = FrameAt(phi2);
  // = BridgeFor(ctx, q, theta, true)
  const Bridge b =
      planner::BridgeAtCosSin(ctx.set.geometry[q], fr2.u.x(), fr2.u.y(), ctx.grasper.finger_length);
  if (!b.valid) return;
  const double delta = -b.center;
  const Frame fr1{theta, ctx.frames[p].u, ctx.frames[p].n};  // = FrameAt(theta)
  const Interval r1 = ValleyRange(ctx, p, fr1);
  if (!r1.Contains(delta)) return;
  const FingerContact f1 = ContactAt(ctx, p, fr1, delta);
  if (!f1.valid || !(f1.s_hi - f1.s_lo > ctx.eps)) return;
  // Equilibrium: the bridge's gradient segment crosses the S contact's.
  const PrimitiveGeometry& g = ctx.set.geometry[q];
  const Vec2 ga = Gradient(b.end1, g.leg1.b - g.leg1.a, fr1);
  const Vec2 gb = Gradient(b.end2, g.leg2.b - g.leg2.a, fr1);
  if (!ProperlyCross({-f1.s_hi, 0.0}, {-f1.s_lo, 0.0}, ga, gb)) return;
  if (!ApertureAdmissible(ctx, -b.height - f1.height)) return;
  if (!FingerFree(ctx, fr1, f1.height, delta)) return;
  if (!FingerFree(ctx, fr2, b.height, b.center)) return;
  Pose pose;
  pose.theta = theta;
  pose.theta_half = SymmetricReach(theta, std::atan(ctx.grasper.friction),
                                   [&](double t) { return BridgeFor(ctx, q, t, true).valid; });
  double r = std::min({CaptureHalfWidth(ctx, q, fr2, b), delta - r1.lo, r1.hi - delta});
  std::vector<Interval>& free = Buffers().free;
  FreeWindows(ctx, fr1, f1.height, delta - r, delta + r, &free);
  for (const Interval& piece : free) {
    if (piece.Contains(delta)) r = std::min(delta - piece.lo, piece.hi - delta);
  }
  pose.delta = delta;
  pose.delta_range = {delta - r, delta + r};
  Finish(ctx, GraspType::kTunnel, p, q, pose, fr1, f1.height, -b.height, f1.contact,
         {b.end1, b.end2}, out);
}

/// A butterfly's root of f in the bracket [a, c] (f(a), f(c) of opposite signs, or f(c) == 0),
/// legs not prepared: the Illinois variant of regula falsi on f itself (superlinear,
/// bracketing) down to a few ulps. A value that is only a sign (`exact` false) is evaluated
/// first.
template <typename F>
double RootIllinois(const F& f, double a, double fa, bool a_exact, double c, double fc,
                    bool c_exact) {
  bool exact_ok = true;
  if (!a_exact) fa = f(a, &exact_ok);
  if (!c_exact) fc = f(c, &exact_ok);
  assert(exact_ok && ((fa < 0.0) != (fc < 0.0) || fc == 0.0));
  int side = 0;
  for (int it = 0; it < 200; ++it) {
    const double tol =
        4.0 * std::numeric_limits<double>::epsilon() * std::max({1.0, std::abs(a), std::abs(c)});
    if (!(c - a > tol) || fc == 0.0) break;
    double m = (fa * c - fc * a) / (fa - fc);
    if (!(m > a && m < c)) m = 0.5 * (a + c);
    bool okm = false;
    const double fm = f(m, &okm);
    if (!okm) break;
    if (fm == 0.0) {
      a = c = m;
      break;
    }
    if ((fa < 0.0) == (fm < 0.0)) {
      a = m;
      fa = fm;
      if (side == -1) fc *= 0.5;
      side = -1;
    } else {
      c = m;
      fc = fm;
      if (side == 1) fa *= 0.5;
      side = 1;
    }
  }
  return fc == 0.0 ? c : 0.5 * (a + c);
}

/// A butterfly's root in the bracket [a, c] (values fa, fc of f or of its closed form, of
/// opposite signs, or fc == 0), legs prepared: safeguarded Newton on f(t) = finger 1's bridge
/// centre at u(t) + finger 2's at -u(t) (BridgeCenterAt, as BridgeAt computes them), u(t)
/// turned from u(mid.phi) by CosSinSmall (|t - mid.phi| <= pi / 4: within 1e-15 of the
/// true u(t), no library call), the slope from the closed form V.u(t) - R.(cos 2t, sin 2t);
/// a step leaving the bracket bisects it. Stops at a step below a few ulps of t, or a bracket
/// that narrow. Converges in a few evaluations where the regula falsi took about 11 of f with
/// two library sincos each, and the root is as accurate (tests/core/grasp_test.cc).
double RootNewton(const PrimitiveGeometry& gp, const PrimitiveGeometry& gq, double L,
                  const Frame& mid, const Vec2& v, const Vec2& r, double a, double fa, double c,
                  double fc) {
  if (fc == 0.0) return c;
  const auto value = [&](double t, double* slope, bool* ok) {
    double cd = 1.0, sd = 0.0;
    planner::CosSinSmall(t - mid.phi, &cd, &sd);
    const double cp = mid.u.x() * cd - mid.u.y() * sd, sp = mid.u.y() * cd + mid.u.x() * sd;
    double c1 = 0.0, c2 = 0.0;
    *ok = BridgeCenterAt(gp, cp, sp, L, &c1) && BridgeCenterAt(gq, -cp, -sp, L, &c2);
    *slope = -v.x() * sp + v.y() * cp + 2.0 * (2.0 * r.x() * cp * sp - r.y() * (cp * cp - sp * sp));
    return c1 + c2;
  };
  const bool a_negative = fa < 0.0;
  const auto tolerance = [](double t) {
    return 4.0 * std::numeric_limits<double>::epsilon() * std::max(1.0, std::abs(t));
  };
  double x = (fa * c - fc * a) / (fa - fc);
  if (!(x > a && x < c)) x = 0.5 * (a + c);
  for (int it = 0; it < 100; ++it) {
    double slope = 0.0;
    bool ok = false;
    const double fx = value(x, &slope, &ok);
    if (!ok) return 0.5 * (a + c);
    if (fx == 0.0) return x;
    if ((fx < 0.0) == a_negative) {
      a = x;
      fa = fx;
    } else {
      c = x;
      fc = fx;
    }
    double next = x - fx / slope;
    if (!(next > a && next < c)) {
      // Past an end of the bracket: that end is the root when its own Newton step is below
      // the tolerance (a root at a sample); else bisect.
      if (!(next > a) && std::abs(fa) <= std::abs(slope) * tolerance(a)) return a;
      if (!(next < c) && std::abs(fc) <= std::abs(slope) * tolerance(c)) return c;
      next = 0.5 * (a + c);
    }
    const double tol = tolerance(x);
    if (std::abs(next - x) <= tol) return next;
    if (!(c - a > tol)) return 0.5 * (a + c);
    x = next;
  }
  return x;
}

void SolveButterfly(const Context& ctx, int p, int q, std::vector<Grasp>* out) {
  const Interval common = IntersectCircular(
      ctx.orientation[p], {ctx.orientation[q].lo - M_PI, ctx.orientation[q].hi - M_PI});
  if (!(common.Width() > 0.0)) return;
  // Both bridges valid at the root: theta within both ends-within-legs sets (a superset).
  const Interval& wp = ctx.set.geometry[p].ends_within;
  const Interval& wq = ctx.set.geometry[q].ends_within;
  if (wp.Empty() || wq.Empty()) return;
  const Interval both = IntersectCircular(wp, {wq.lo - M_PI, wq.hi - M_PI});
  if (both.Empty()) return;
  // `both` in the branch of `common` (both are expressed near orientation[p]).
  const double branch = kTwoPi * planner::Round((common.Mid() - both.Mid()) / kTwoPi);
  const Interval feasible{both.lo + branch, both.hi + branch};
  const Frame mid = FrameAt(common.Mid());
  {
    // Cheap bounds first: both bridge centres lie in their regions' bounding circles; over
    // the interval the offset between the circles' centres turns by at most its width. No
    // common delta, or an aperture above the opening everywhere: no butterfly.
    const Box2& r1 = ctx.set.geometry[p].region;
    const Box2& r2 = ctx.set.geometry[q].region;
    const Vec2 c = 0.5 * (r1.lo + r1.hi) - 0.5 * (r2.lo + r2.hi);
    const double reach = 0.5 * ((r1.hi - r1.lo).norm() + (r2.hi - r2.lo).norm()) +
                         c.norm() * 0.5 * common.Width() + ctx.eps;
    if (std::abs(c.dot(mid.u)) > reach) return;
    if (std::abs(c.dot(mid.n)) > reach + ctx.grasper.max_opening) return;
  }
  const double L = ctx.grasper.finger_length;
  const PrimitiveGeometry& gp = ctx.set.geometry[p];
  const PrimitiveGeometry& gq = ctx.set.geometry[q];
  // Legs prepared by BuildPrimitives: the closed form of f below applies.
  const bool prepared = gp.len1 > 0.0 && gq.len1 > 0.0;
  struct Terms {
    Vec2 apex = Vec2::Zero(), r = Vec2::Zero();
    double scale = 0.0;
  };
  Terms tp, tq;
  Vec2 closed_v = Vec2::Zero(), closed_r = Vec2::Zero();
  double closed_margin = 0.0;
  if (prepared) {
    // Exact sign test. In exact arithmetic a primitive's bridge centre at phi is
    // A.u(phi) - (L / X) (P cos 2 phi + Q sin 2 phi), A the leg lines' intersection, X =
    // Cross(b1, b2), P = (b1x b2y + b1y b2x) / 2, Q = (b1y b2y - b1x b2x) / 2 (whether or not
    // the ends fall within the legs), so f(t) = V.u(t) - R.(cos 2t, sin 2t) with V = A_p - A_q
    // and R the sum of both (L / X) (P, Q). The solver evaluates f only within the sample
    // brackets that meet `feasible` (samples are at most 0.098 of the width apart): if f
    // keeps one sign there by more than a bound of the rounding, no bracket changes sign.
    const auto terms = [L](const PrimitiveGeometry& g) {
      const Vec2& b1 = g.unit1;
      const Vec2& b2 = g.unit2;
      const Vec2 d = g.leg2.a - g.leg1.a;
      const double x = Cross(b1, b2);
      const double k1 = Cross(d, b2), k2 = Cross(d, b1);
      const double lx = L / x;
      return Terms{
          g.leg1.a + (k1 / x) * b1,
          {lx * 0.5 * (b1.x() * b2.y() + b1.y() * b2.x()),
           lx * 0.5 * (b1.y() * b2.y() - b1.x() * b2.x())},
          g.leg1.a.norm() + g.leg2.a.norm() + L + (std::abs(k1) + std::abs(k2) + L) / std::abs(x)};
    };
    tp = terms(gp);
    tq = terms(gq);
    closed_v = tp.apex - tq.apex;
    closed_r = tp.r + tq.r;
    closed_margin = 1e-9 * (tp.scale + tq.scale + closed_v.norm() + closed_r.norm());
    const double gap = 0.1 * common.Width();
    const double lo = std::max(common.lo, feasible.lo - gap);
    const double hi = std::min(common.hi, feasible.hi + gap);
    const double h = 0.5 * (hi - lo) * (1.0 + 1e-9) + 1e-12;
    if (lo <= hi && h < 0.25 * M_PI) {
      const Frame m = FrameAt(0.5 * (lo + hi));
      double ch = 1.0, sh = 0.0;  // h < pi / 4: within a few ulps, far below the margin
      planner::CosSinSmall(h, &ch, &sh);
      const Vec2& v = closed_v;
      const Vec2& r = closed_r;
      // The range of X cos d + Y sin d = |(X, Y)| cos(d - psi) over |d| <= w (w < pi/2).
      const auto range = [](double x, double y, double c, double s, double* mn, double* mx) {
        const double side = std::abs(y) * c;
        *mx = (x > 0.0 && side <= x * s) ? std::hypot(x, y) : x * c + std::abs(y) * s;
        *mn = (x < 0.0 && side <= -x * s) ? -std::hypot(x, y) : x * c - std::abs(y) * s;
      };
      double v_lo = 0.0, v_hi = 0.0, r_lo = 0.0, r_hi = 0.0;
      range(v.dot(m.u), v.dot(m.n), ch, sh, &v_lo, &v_hi);
      const Vec2 e(m.u.x() * m.u.x() - m.u.y() * m.u.y(), 2.0 * m.u.x() * m.u.y());
      const Vec2 e_n(-e.y(), e.x());
      range(r.dot(e), r.dot(e_n), ch * ch - sh * sh, 2.0 * sh * ch, &r_lo, &r_hi);
      const double margin = closed_margin;
      if (v_lo - r_hi > margin || v_hi - r_lo < -margin) return;
    }
  }
  // f(theta) = delta of finger 1's bridge - delta of finger 2's; roots by sampling and
  // bisection over the open common interval.
  const auto f = [&](double t, bool* defined) {
    double c1 = 0.0, c2 = 0.0;
    *defined = BridgeCenter(gp, t, L, &c1) && BridgeCenter(gq, t + M_PI, L, &c2);
    return c1 + c2;
  };
  // Samples whose neighbouring brackets both miss `feasible` are not evaluated (a root
  // there gives no butterfly); a bracket with a sign change is solved by the Illinois
  // variant of regula falsi (superlinear, bracketing) down to a few ulps.
  static const std::array<double, planner::kButterflySamples + 1> factors = [] {
    std::array<double, planner::kButterflySamples + 1> table{};
    for (int k = 0; k <= planner::kButterflySamples; ++k) {
      table[k] = 1.0 - std::cos(M_PI * k / planner::kButterflySamples);
    }
    return table;
  }();
  const auto sample = [&](int i) {
    return planner::ChebyshevSample(common.lo, common.hi, factors[i]);
  };
  const auto bracket_feasible = [&](double a, double c) {
    return c >= feasible.lo && a <= feasible.hi;
  };
  // A sample's f: `ok` and the value of f(t, &ok), or (exact false) only its sign, from one
  // sincos instead of two: finger 1's bridge centre as BridgeCenter computes it, finger 2's
  // (at t + pi) from the closed form above with cos and sin of t, used only where that
  // decides as f would by far more than the rounding (the closed form, its lean tests at
  // -u(t), within 1e-12 of the limits, and the sum more than the sign test's margin from
  // 0); elsewhere f itself.
  struct SampleValue {
    bool ok = false, exact = true;
    double f = 0.0;
  };
  constexpr double kSure = 1e-12;
  const auto sample_value = [&](double t) {
    SampleValue sv;
    const double offset = t - mid.phi;
    if (prepared && std::abs(offset) <= 0.8) {
      // First without any library call: u(t) from u(mid) turned by the offset (CosSinSmall,
      // within 1e-15 of u(t)); both fingers' lean tests and the whole closed form of f from
      // it, used where every lean test is decided by more than 1e-12 and the closed form is
      // farther from 0 than the margin (as the sign test on the interval above). Either
      // finger surely not leaning: f(t) is not defined.
      double cd = 1.0, sd = 0.0;
      planner::CosSinSmall(offset, &cd, &sd);
      const double cp = mid.u.x() * cd - mid.u.y() * sd, sp = mid.u.y() * cd + mid.u.x() * sd;
      bool sure = true;
      const auto lean_test = [&](const PrimitiveGeometry& g, double sign) {  // 1, 0, or -1
        const Vec2& b1 = g.unit1;
        const Vec2& b2 = g.unit2;
        const double b1n = sign * (b1.y() * cp - b1.x() * sp);
        const double b1u = sign * (b1.x() * cp + b1.y() * sp);
        const double b2n = sign * (b2.y() * cp - b2.x() * sp);
        const double b2u = sign * (b2.x() * cp + b2.y() * sp);
        if (b1n < kLean - kSure || b1u < kLean - kSure || b2n > -kLean + kSure ||
            b2u < kLean - kSure) {
          return 0;
        }
        return b1n > kLean + kSure && b1u > kLean + kSure && b2n < -kLean - kSure &&
                       b2u > kLean + kSure
                   ? 1
                   : -1;
      };
      const int lean_p = lean_test(gp, 1.0);
      if (lean_p == 0) return sv;  // f(t) is not defined
      const int lean_q = lean_test(gq, -1.0);
      if (lean_q == 0) return sv;
      sure = lean_p == 1 && lean_q == 1;
      if (sure) {
        const Vec2 e(cp * cp - sp * sp, 2.0 * cp * sp);
        const double closed = closed_v.x() * cp + closed_v.y() * sp - closed_r.dot(e);
        if (std::abs(closed) > closed_margin) {
          sv.ok = true;
          sv.exact = false;
          sv.f = closed;
          return sv;
        }
      }
    }
    if (prepared) {
      const double cp = std::cos(t), sp = std::sin(t);
      double c1 = 0.0;
      if (!BridgeCenterAt(gp, cp, sp, L, &c1)) return sv;  // f(t) is not defined either
      // Finger 2's leg tests at u(t + pi) ~ -u(t), n(t + pi) ~ -n(t).
      const Vec2& b1 = gq.unit1;
      const Vec2& b2 = gq.unit2;
      const double b1n = -(b1.x() * -sp + b1.y() * cp), b1u = -(b1.x() * cp + b1.y() * sp);
      const double b2n = -(b2.x() * -sp + b2.y() * cp), b2u = -(b2.x() * cp + b2.y() * sp);
      const bool lean =
          b1n > kLean + kSure && b1u > kLean + kSure && b2n < -kLean - kSure && b2u > kLean + kSure;
      const bool no_lean =
          b1n < kLean - kSure || b1u < kLean - kSure || b2n > -kLean + kSure || b2u < kLean - kSure;
      if (no_lean) return sv;  // f(t) is not defined
      if (lean) {
        const Vec2 e(cp * cp - sp * sp, 2.0 * cp * sp);
        const double c2 = -tq.apex.x() * cp - tq.apex.y() * sp - tq.r.dot(e);
        const double closed = c1 + c2;
        if (std::abs(closed) > closed_margin) {
          sv.ok = true;
          sv.exact = false;
          sv.f = closed;
          return sv;
        }
      }
    }
    sv.f = f(t, &sv.ok);
    return sv;
  };
  double prev_t = 0.0, prev_f = 0.0;
  bool prev_ok = false, prev_exact = true;
  for (int i = 1; i < planner::kButterflySamples; ++i) {
    const double t = sample(i);
    const bool left = i > 1 && bracket_feasible(sample(i - 1), t);
    const bool right = i + 1 < planner::kButterflySamples && bracket_feasible(t, sample(i + 1));
    if (!left && !right) {
      prev_t = t;
      prev_ok = false;
      continue;
    }
    const SampleValue value = sample_value(t);
    const bool ok = value.ok;
    double v = value.f;
    // A sign value is non-zero and has the sign of f, so the bracket test decides as on f;
    // the root finder starts from f's values.
    if (ok && prev_ok && ((prev_f < 0.0) != (v < 0.0) || v == 0.0) && bracket_feasible(prev_t, t)) {
      const double theta =
          prepared ? RootNewton(gp, gq, L, mid, closed_v, closed_r, prev_t, prev_f, t, v)
                   : RootIllinois(f, prev_t, prev_f, prev_exact, t, v, value.exact);
      // BridgeFor(p, theta) and BridgeFor(q, theta, true) from the frames' cosines and sines.
      const Frame fr1 = FrameAt(theta), fr2 = FrameAt(theta + M_PI);
      const Bridge b1 = planner::BridgeAtCosSin(gp, fr1.u.x(), fr1.u.y(), L);
      const Bridge b2 = planner::BridgeAtCosSin(gq, fr2.u.x(), fr2.u.y(), L);
      if (b1.valid && b2.valid) {
        const PrimitiveGeometry& g1 = ctx.set.geometry[p];
        const PrimitiveGeometry& g2 = ctx.set.geometry[q];
        const Vec2 p1 = Gradient(b1.end1, g1.leg1.b - g1.leg1.a, fr1);
        const Vec2 p2 = Gradient(b1.end2, g1.leg2.b - g1.leg2.a, fr1);
        const Vec2 q1 = Gradient(b2.end1, g2.leg1.b - g2.leg1.a, fr1);
        const Vec2 q2 = Gradient(b2.end2, g2.leg2.b - g2.leg2.a, fr1);
        const double delta = b1.center;
        if (ProperlyCross(p1, p2, q1, q2) && ApertureAdmissible(ctx, -b2.height - b1.height) &&
            FingerFree(ctx, fr1, b1.height, delta) && FingerFree(ctx, fr2, b2.height, b2.center)) {
          Pose pose;
          pose.theta = theta;
          // The reach (as SymmetricReach) of both bridges valid at theta -+ h, each decided
          // from u(theta) turned by h (one sincos per step, not per bridge and side) where
          // BridgeValidFrom is sure, else by BridgeAt. It is searched within what is left of
          // `feasible` (where both bridges can be valid, often far narrower than `common`) on
          // the nearer side, less kReachMargin beyond the slack of its ends: in eighths of
          // `common`, the 20 butterflies of a 100-vertex gear rim had a tolerance of 0 where
          // their bridges hold over 4.7 mrad.
          constexpr double kReachMargin = 1e-7;  // rad
          const double h_max = std::min(theta - std::max(common.lo, feasible.lo + kReachMargin),
                                        std::min(common.hi, feasible.hi - kReachMargin) - theta);
          ValidMargins margins_p, margins_q;
          if (prepared) {
            margins_p = ValidMarginsOf(gp, L);
            margins_q = ValidMarginsOf(gq, L);
          }
          const auto valid_at = [&](double angle, const Vec2& u) {
            const int sure_p = prepared ? BridgeValidFrom(gp, u, L, margins_p) : -1;
            if (sure_p == 0) return false;
            if (sure_p < 0 && !BridgeFor(ctx, p, angle, false).valid) return false;
            const int sure_q = prepared ? BridgeValidFrom(gq, -u, L, margins_q) : -1;
            if (sure_q >= 0) return sure_q == 1;
            return BridgeFor(ctx, q, angle, true).valid;
          };
          // Without chain vertices a bridge holds on one interval of orientations (each lean
          // test holds on a half circle, each end's bound on its leg on one interval within
          // it: EndsWithinLegs), and so do both bridges together.
          const bool chainless = gp.chain.empty() && gq.chain.empty();
          pose.theta_half = Reach(
              h_max,
              [&](double h) {
                // h <= h_max <= half the width of `common` <= pi / 4: no library call (u within
                // 1e-15 of u(theta -+ h), as BridgeValidFrom needs).
                double ch = 1.0, sh = 0.0;
                if (h <= 0.8) {
                  planner::CosSinSmall(h, &ch, &sh);
                } else {
                  ch = std::cos(h);
                  sh = std::sin(h);
                }
                const Vec2& u0 = fr1.u;
                const Vec2 u_minus(u0.x() * ch + u0.y() * sh, u0.y() * ch - u0.x() * sh);
                const Vec2 u_plus(u0.x() * ch - u0.y() * sh, u0.y() * ch + u0.x() * sh);
                return valid_at(theta - h, u_minus) && valid_at(theta + h, u_plus);
              },
              chainless);
          const double r =
              std::min(CaptureHalfWidth(ctx, p, fr1, b1), CaptureHalfWidth(ctx, q, fr2, b2));
          pose.delta = delta;
          pose.delta_range = {delta - r, delta + r};
          Finish(ctx, GraspType::kButterfly, p, q, pose, fr1, b1.height, -b2.height,
                 {b1.end1, b1.end2}, {b2.end1, b2.end2}, out);
        }
      }
    }
    prev_t = t;
    prev_f = v;
    prev_ok = ok;
    prev_exact = value.exact;
  }
}

/// Pairs considered at all: finger 1 / finger 2 by type, each physical pair once.
bool Admissible(const Context& ctx, int p, int q) {
  const PrimitiveType a = ctx.set.primitives[p].type, b = ctx.set.primitives[q].type;
  using T = PrimitiveType;
  if (a == T::kStraight && b == T::kStraight) return p < q;
  if (a == T::kStraight) return true;  // triangle (S, V) and tunnel (S, C)
  if (a == T::kConcave && b == T::kConcave) return p < q;
  return false;
}

void Solve(const Context& ctx, int p, int q, std::vector<Grasp>* out) {
  using T = PrimitiveType;
  const T b = ctx.set.primitives[q].type;
  if (ctx.set.primitives[p].type == T::kStraight) {
    if (b == T::kStraight) SolveTrapezoid(ctx, p, q, out);
    if (b == T::kConvex) SolveTriangle(ctx, p, q, out);
    if (b == T::kConcave) SolveTunnel(ctx, p, q, out);
  } else {
    SolveButterfly(ctx, p, q, out);
  }
}

// ----------------------------------------------------------------------------------------
// Candidate pairs.

constexpr double kPairSlack = 1e-9;  // candidates are a superset; Solve decides exactly

bool OrientationsMeet(const Context& ctx, int p, int q) {
  const Interval& a = ctx.orientation[p];
  const Interval& b = ctx.orientation[q];
  return !IntersectCircular({a.lo - kPairSlack, a.hi + kPairSlack},
                            {b.lo - M_PI - kPairSlack, b.hi - M_PI + kPairSlack})
              .Empty();
}

/// The grasps collected in `found` (a reused buffer), sorted, in a vector of their size.
std::vector<Grasp> SortedGrasps(std::vector<Grasp>* found) {
  std::sort(found->begin(), found->end(), [](const Grasp& a, const Grasp& b) {
    if (a.primitives != b.primitives) return a.primitives < b.primitives;
    return a.theta < b.theta;
  });
  return std::vector<Grasp>(found->begin(), found->end());
}

/// Euclidean distance between two boxes (0 when they overlap).
double BoxGap(const Box2& a, const Box2& b) {
  return (a.lo - b.hi).cwiseMax(b.lo - a.hi).cwiseMax(Vec2::Zero()).norm();
}

/// BoxGap(a, b) > limit, with the square root only where the squared gap is within 1e-9 of
/// limit^2 (`limit_squared` = limit^2): elsewhere the squares decide as the root would.
bool BoxGapExceeds(const Box2& a, const Box2& b, double limit, double limit_squared) {
  const double squared = (a.lo - b.hi).cwiseMax(b.lo - a.hi).cwiseMax(Vec2::Zero()).squaredNorm();
  if (squared < limit_squared * (1.0 - 1e-9)) return false;
  if (squared > limit_squared * (1.0 + 1e-9)) return true;
  return BoxGap(a, b) > limit;
}

/// Projections of a box's corners on u and n: [s_lo, s_hi] x [y_lo, y_hi].
void ProjectBox(const Box2& b, const Vec2& u, const Vec2& n, Interval* s, Interval* y) {
  const double cu = 0.5 * (b.lo + b.hi).dot(u), cn = 0.5 * (b.lo + b.hi).dot(n);
  const Vec2 half = 0.5 * (b.hi - b.lo);
  const double ru = half.x() * std::abs(u.x()) + half.y() * std::abs(u.y());
  const double rn = half.x() * std::abs(n.x()) + half.y() * std::abs(n.y());
  *s = {cu - ru, cu + ru};
  *y = {cn - rn, cn + rn};
}

/// Cheap necessary conditions for Solve(p, q) to produce a grasp, from where the two
/// contacts must lie (README "Planner conventions"). Used by FindGrasps only, so the
/// comparison with FindGraspsAllPairs (which tests every pair) checks them.
/// - triangle (S, V), theta = a_S: the vertex projects inside the edge, at a height in
///   (0, max_opening] above it (frame a_S);
/// - trapezoid (S, S), frictionless: the other edge overlaps the edge's projection at a
///   height in (0, max_opening] (within the 1e-9 rad of antiparallel tolerance);
/// - tunnel (S, C), theta = a_S: the bridge's midpoint lies in the C's bounding box, its
///   delta within the S's valley (s0 - L/2, s1 + L/2) and its height in (0, max_opening];
/// - butterfly (C, C): the two bridge midpoints M1, M2 share delta, so M2 - M1 = w n(theta)
///   with 0 < w <= max_opening, M_k in its C's box and theta where both bridges can exist:
///   the box of M2 - M1 must meet that fan of directions within max_opening.
bool MayPair(const Context& ctx, const std::vector<StraightFrame>& frames, int p, int q) {
  using T = PrimitiveType;
  const Primitive& P = ctx.set.primitives[p];
  const Primitive& Q = ctx.set.primitives[q];
  const double W = ctx.grasper.max_opening, L = ctx.grasper.finger_length;
  const double tol = 10.0 * ctx.eps;
  if (P.type == T::kStraight) {
    const StraightFrame& f = frames[p];
    if (Q.type == T::kConvex) {
      const Vec2 v = 0.5 * (Q.segment.a + Q.segment.b);
      const double s = v.dot(f.u), y = v.dot(f.n) - f.h;
      return s > f.s0 - tol && s < f.s1 + tol && y > -tol && y < W + tol;
    }
    if (Q.type == T::kStraight) {
      if (ctx.grasper.friction > 0.0) return true;  // theta may turn by the friction cone
      const double grow = (P.l + Q.l + W + L) * (4.0 * kAngleTolerance) + tol;
      const double sa = Q.segment.a.dot(f.u), sb = Q.segment.b.dot(f.u);
      const double ya = Q.segment.a.dot(f.n) - f.h, yb = Q.segment.b.dot(f.n) - f.h;
      return std::max(sa, sb) > f.s0 - grow && std::min(sa, sb) < f.s1 + grow &&
             std::max(ya, yb) > -grow && std::min(ya, yb) < W + grow;
    }
    Interval s, y;  // C: its box against the bridge's admissible midpoints
    ProjectBox(ctx.set.geometry[q].region, f.u, f.n, &s, &y);
    return s.hi > f.s0 - 0.5 * L - tol && s.lo < f.s1 + 0.5 * L + tol && y.hi > f.h - tol &&
           y.lo < f.h + W + tol;
  }
  if (P.type != T::kConcave || Q.type != T::kConcave) return true;
  const Interval& wp = ctx.set.geometry[p].ends_within;
  const Interval& wq = ctx.set.geometry[q].ends_within;
  const Interval fan = IntersectCircular(wp, {wq.lo - M_PI, wq.hi - M_PI});
  if (fan.Empty()) return false;
  const Box2& bp = ctx.set.geometry[p].region;
  const Box2& bq = ctx.set.geometry[q].region;
  const Vec2 lo = bq.lo - bp.hi - Vec2::Constant(tol), hi = bq.hi - bp.lo + Vec2::Constant(tol);
  if (lo.cwiseMax(-hi).cwiseMax(Vec2::Zero()).norm() > W + tol) return false;
  // The fan spans at most pi/2: the box is outside it when all its corners lie strictly
  // clockwise of the first direction or strictly counter-clockwise of the last.
  const Vec2 n_lo = LeftNormal(fan.lo - 1e-9), n_hi = LeftNormal(fan.hi + 1e-9);
  const Vec2 corners[4] = {lo, {hi.x(), lo.y()}, hi, {lo.x(), hi.y()}};
  bool before = true, after = true;
  for (const Vec2& c : corners) {
    before = before && Cross(n_lo, c) < 0.0;
    after = after && Cross(n_hi, c) > 0.0;
  }
  return !before && !after;
}

}  // namespace

void ValidateGrasper(const Grasper& g) {
  // The messages are built only on failure (a planner call validates its grasper).
  const auto positive = [](double v, const char* name) {
    if (!(std::isfinite(v) && v > 0.0)) {
      throw InputError(std::string("grasper ") + name + " must be finite and > 0, got " +
                       Number(v));
    }
  };
  positive(g.finger_length, "finger_length");
  positive(g.finger_thickness, "finger_thickness");
  positive(g.max_opening, "max_opening");
  if (!(std::isfinite(g.friction) && g.friction >= 0.0)) {
    throw InputError("grasper friction must be finite and >= 0, got " + Number(g.friction));
  }
}

const char* GraspTypeName(GraspType type) {
  switch (type) {
    case GraspType::kTrapezoid:
      return "trapezoid";
    case GraspType::kTriangle:
      return "triangle";
    case GraspType::kButterfly:
      return "butterfly";
    case GraspType::kTunnel:
      return "tunnel";
  }
  return "?";
}

double GraspReach(const Grasper& grasper) {
  return std::hypot(grasper.max_opening, grasper.finger_length);
}

std::vector<Grasp> FindGraspsAllPairs(const Silhouette& silhouette, const Grasper& grasper) {
  ValidateGrasper(grasper);
  const Context ctx(silhouette, grasper, &ThreadScratch());
  const int n = static_cast<int>(ctx.set.primitives.size());
  std::vector<Grasp>& grasps = ThreadScratch().grasps;
  grasps.clear();
  for (int p = 0; p < n; ++p) {
    for (int q = 0; q < n; ++q) {
      if (p == q || !Admissible(ctx, p, q) || !OrientationsMeet(ctx, p, q)) continue;
      Solve(ctx, p, q, &grasps);
    }
  }
  return SortedGrasps(&grasps);
}

std::vector<Grasp> FindGrasps(const Silhouette& silhouette, const Grasper& grasper) {
  ValidateGrasper(grasper);
  Scratch& scratch = ThreadScratch();
  const Context ctx(silhouette, grasper, &scratch);
  const int n = static_cast<int>(ctx.set.primitives.size());
  const std::vector<StraightFrame>& frames = ctx.frames;
  std::vector<Box2>& regions = scratch.regions;
  regions.resize(static_cast<size_t>(n));
  for (int k = 0; k < n; ++k) regions[k] = ctx.set.geometry[k].region;

  // 1. Bucket the primitives by space: each in the cells of its contact region grown by
  //    half the reach, so two primitives of one grasp share at least one cell (for any cell
  //    size). A pair is handled only in the first cell its two cell ranges share (no
  //    duplicates to sort out). Cells of side kCellReaches * reach, counted from the lower
  //    corner of all regions (the cell coordinates stay below 2^31 whatever the coordinates),
  //    and doubled while the primitives would fill more than 16 cells each on average: a very
  //    long edge or a tiny grasper cannot make the bucketing outgrow the input. Larger cells
  //    put each primitive in fewer cells (fewer entries to distribute and merge, fewer pairs
  //    met in several cells) and let through more pairs too far apart for a grasp, which the
  //    box-gap test drops cheaply: 3 reaches was the fastest of 1, 1.5, 2, 3 and 4 on star
  //    rings, gear rims and perforated plates of 1e2..1e4 vertices (and no slower on compact
  //    random star polygons, where every primitive is within a few reaches of all others).
  const double reach = GraspReach(grasper) * (1.0 + 1e-9) + ctx.eps;
  Box2 all{Vec2::Zero(), Vec2::Zero()};
  for (int k = 0; k < n; ++k) {
    all.lo = k == 0 ? regions[k].lo : all.lo.cwiseMin(regions[k].lo);
    all.hi = k == 0 ? regions[k].hi : all.hi.cwiseMax(regions[k].hi);
  }
  const Vec2 origin = all.lo - Vec2::Constant(reach);
  const double extent = (all.hi - all.lo).maxCoeff() + 2.0 * reach;
  double cell = std::max(kCellReaches * reach, extent * 0x1.0p-30);
  const auto coord = [&cell](double v) {
    const double q = v / cell;  // >= 0 here: std::floor is the truncation
    return q >= 0.0 && q < 0x1.0p62 ? static_cast<int64_t>(q) : static_cast<int64_t>(std::floor(q));
  };
  const auto range_of = [&](const Box2& r) {
    return CellRange{
        coord(r.lo.x() - origin.x() - 0.5 * reach), coord(r.hi.x() - origin.x() + 0.5 * reach),
        coord(r.lo.y() - origin.y() - 0.5 * reach), coord(r.hi.y() - origin.y() + 0.5 * reach)};
  };
  std::vector<CellRange>& ranges = scratch.ranges;
  ranges.resize(static_cast<size_t>(n));
  for (;;) {
    double total = 0.0;  // cells over all primitives
    for (int k = 0; k < n; ++k) {
      const CellRange& g = ranges[k] = range_of(regions[k]);
      total += static_cast<double>(g.x1 - g.x0 + 1) * static_cast<double>(g.y1 - g.y0 + 1);
    }
    if (total <= 16.0 * n + 1024.0 || cell >= extent) break;
    cell *= 2.0;
  }
  CellTable& table = scratch.table;
  table.Clear();
  table.Reserve(static_cast<size_t>(n));
  // The cells of each primitive (CSR), as indices into the table, with the CellEntryFlags
  // kFirstColumn and kFirstRow of each.
  std::vector<int>& prim_cells = scratch.prim_cells;
  std::vector<unsigned char>& prim_cell_flags = scratch.prim_cell_flags;
  std::vector<int>& prim_cells_start = scratch.prim_cells_start;
  prim_cells.clear();
  prim_cell_flags.clear();
  prim_cells_start.assign(static_cast<size_t>(n) + 1, 0);
  for (int k = 0; k < n; ++k) {
    const CellRange& g = ranges[k];
    for (int64_t ix = g.x0; ix <= g.x1; ++ix) {
      for (int64_t iy = g.y0; iy <= g.y1; ++iy) {
        prim_cells.push_back(table.Insert(CellTable::Key(ix, iy)));
        prim_cell_flags.push_back(static_cast<unsigned char>((ix == g.x0 ? kFirstColumn : 0u) |
                                                             (iy == g.y0 ? kFirstRow : 0u)));
      }
    }
    prim_cells_start[k + 1] = static_cast<int>(prim_cells.size());
  }
  const int cells = table.Size();

  // 2. The orientation sets as pieces of [0, 2 pi), one sorted list per role (finger 1:
  //    S or C; finger 2: S, V or C, shifted by pi), so that only admissible type pairs
  //    meet: (S, S), (S, V), (S, C), (C, C). Each list is sorted once by lower end, then
  //    distributed to the cells in that order, so that every cell's lists are sorted.
  enum Role { kFirstS, kFirstC, kSecondS, kSecondV, kSecondC, kRoles };
  std::array<std::vector<OrientationPiece>, kRoles>& pieces = scratch.pieces;
  for (auto& list : pieces) list.clear();
  // Per primitive and finger: whether its set wraps (then its pieces pair only through the
  // wrapped ones when the other set wraps too: two wrapping sets meet at 0 anyway).
  std::vector<char>& wraps = scratch.wraps;
  wraps.assign(2 * static_cast<size_t>(n), 0);
  const auto add_pieces = [&](const Interval& in, int prim, int role) {
    std::vector<OrientationPiece>& out = pieces[static_cast<size_t>(role)];
    // fmod returns an |in.lo| < 2 pi unchanged.
    double lo = std::abs(in.lo) < kTwoPi ? in.lo : std::fmod(in.lo, kTwoPi);
    if (lo < 0.0) lo += kTwoPi;
    const double hi = lo + in.Width();
    out.push_back({lo, std::min(hi, kTwoPi), prim, prim});
    if (hi > kTwoPi) {
      out.push_back({0.0, hi - kTwoPi, ~prim, prim});
      wraps[2 * static_cast<size_t>(prim) + (role >= kSecondS ? 1 : 0)] = 1;
    }
  };
  for (int k = 0; k < n; ++k) {
    const Interval& o = ctx.join_orientation[k];
    const Interval grown{o.lo - kPairSlack, o.hi + kPairSlack};
    const Interval turned{grown.lo - M_PI, grown.hi - M_PI};
    switch (ctx.set.primitives[k].type) {
      case PrimitiveType::kStraight:
        add_pieces(grown, k, kFirstS);
        add_pieces(turned, k, kSecondS);
        break;
      case PrimitiveType::kConvex:
        add_pieces(turned, k, kSecondV);
        break;
      case PrimitiveType::kConcave:
        add_pieces(grown, k, kFirstC);
        add_pieces(turned, k, kSecondC);
        break;
    }
  }
  for (auto& list : pieces) SortPieces(&list, &scratch);
  // Per (cell, role), its pieces in sorted order, contiguous: cell_entries[cell_start[c *
  // kRoles + r] .. cell_start[c * kRoles + r + 1]).
  std::vector<int>& cell_start = scratch.cell_start;
  std::vector<CellEntry>& entries = scratch.cell_entries;
  cell_start.assign(static_cast<size_t>(cells) * kRoles + 1, 0);
  for (int r = 0; r < kRoles; ++r) {
    for (const OrientationPiece& piece : pieces[r]) {
      for (int c = prim_cells_start[piece.prim]; c < prim_cells_start[piece.prim + 1]; ++c) {
        ++cell_start[static_cast<size_t>(prim_cells[c]) * kRoles + r + 1];
      }
    }
  }
  for (size_t i = 0; i + 1 < cell_start.size(); ++i) cell_start[i + 1] += cell_start[i];
  entries.resize(static_cast<size_t>(cell_start.back()));
  std::vector<int>& fill = scratch.fill;
  fill.assign(cell_start.begin(), cell_start.end() - 1);
  for (int r = 0; r < kRoles; ++r) {
    for (const OrientationPiece& piece : pieces[r]) {
      const int prim = piece.prim;
      unsigned flags = piece.tagged < 0 ? kWrappedPiece : 0u;
      if (wraps[2 * static_cast<size_t>(prim) + (r >= kSecondS ? 1 : 0)]) flags |= kWraps;
      for (int c = prim_cells_start[prim]; c < prim_cells_start[prim + 1]; ++c) {
        const int cell_index = prim_cells[c];
        entries[fill[static_cast<size_t>(cell_index) * kRoles + r]++] = {
            piece.lo, piece.hi, prim, flags | prim_cell_flags[c]};
      }
    }
  }

  // 3. In each cell, pair each finger-1 set only with the finger-2 sets inside its angular
  //    window (interval join: every overlapping pair has one interval whose lower end lies
  //    inside the other; found by a merge of the two sorted lists), keep the pair in the
  //    first cell both share, filter by the contacts' positions (MayPair) and solve.
  std::vector<Grasp>& grasps = ThreadScratch().grasps;
  grasps.clear();
  constexpr unsigned kCorner = kFirstColumn | kFirstRow;
  const double reach_squared = reach * reach;
  const auto emit = [&](const CellEntry& x, const CellEntry& y, bool same_type) {
    if (((x.flags | y.flags) & kCorner) != kCorner) return;  // handled in another cell
    const int p = x.prim, q = y.prim;
    if (same_type && !(p < q)) return;  // (S, S) and (C, C): each physical pair once
    if ((x.flags & y.flags & kWraps) && !(x.flags & y.flags & kWrappedPiece)) return;
    if (BoxGapExceeds(regions[p], regions[q], reach, reach_squared)) return;
    if (!MayPair(ctx, frames, p, q) || !OrientationsMeet(ctx, p, q)) return;
    Solve(ctx, p, q, &grasps);
  };
  for (int c = 0; c < cells; ++c) {
    const auto join = [&](int ra, int rb) {
      const CellEntry* a = entries.data() + cell_start[static_cast<size_t>(c) * kRoles + ra];
      const CellEntry* a_end =
          entries.data() + cell_start[static_cast<size_t>(c) * kRoles + ra + 1];
      const CellEntry* b = entries.data() + cell_start[static_cast<size_t>(c) * kRoles + rb];
      const CellEntry* b_end =
          entries.data() + cell_start[static_cast<size_t>(c) * kRoles + rb + 1];
      if (a == a_end || b == b_end) return;
      const bool same_type = (ra == kFirstS && rb == kSecondS) || (ra == kFirstC && rb == kSecondC);
      const CellEntry* j = b;  // second's lower end in [x.lo, x.hi]
      for (const CellEntry* x = a; x != a_end; ++x) {
        while (j != b_end && j->lo < x->lo) ++j;
        for (const CellEntry* y = j; y != b_end && y->lo <= x->hi; ++y) emit(*x, *y, same_type);
      }
      const CellEntry* i = a;  // first's lower end in (y.lo, y.hi]
      for (const CellEntry* y = b; y != b_end; ++y) {
        while (i != a_end && i->lo <= y->lo) ++i;
        for (const CellEntry* x = i; x != a_end && x->lo <= y->hi; ++x) emit(*x, *y, same_type);
      }
    };
    join(kFirstS, kSecondS);
    join(kFirstS, kSecondV);
    join(kFirstS, kSecondC);
    join(kFirstC, kSecondC);
  }
  return SortedGrasps(&grasps);
}

}  // namespace binpick::core
