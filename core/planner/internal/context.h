// Internal to the grasp planner (namespace core::planner; users include core/planner/grasp.h):
// the planning context of one FindGrasps call (primitives, edge grid, tolerances), the
// thread-local memory it reuses, and the radix sort of the pairing's orientation pieces.
#pragma once

#include <array>
#include <cmath>
#include <cstdint>
#include <vector>

#include "core/geometry/segment_grid.h"
#include "core/planner/grasp.h"
#include "core/planner/internal/primitives_geometry.h"

namespace binpick::core::planner {

constexpr double kTwoPi = 2.0 * M_PI;
/// Orientations closer than this are treated as equal (edges this close to antiparallel
/// form a trapezoid; rounding of atan2 is ~1e-16).
constexpr double kAngleTolerance = 1e-9;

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
/// Sorts `list` by PieceBefore: a radix sort on a 22-bit key of lo, floor(lo 2^22 / (2 pi))
/// (lo in [0, 2 pi]; a rounded product by a positive constant is non-decreasing in lo, so
/// the key is too), stable, then each run of equal keys by the comparison. The result is
/// the unique sorted order, as std::sort's.
void SortPieces(std::vector<OrientationPiece>* list, Scratch* scratch);

/// The calling thread's Scratch.
Scratch& ThreadScratch();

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

/// A finger orientation phi with u = Direction(phi) and n = LeftNormal(phi), computed once
/// and passed down (one sincos per orientation instead of one per helper).
struct Frame {
  double phi = 0.0;
  Vec2 u = Vec2::Zero(), n = Vec2::Zero();
};
inline Frame FrameAt(double phi) { return {phi, Direction(phi), LeftNormal(phi)}; }

/// Interval lists the grasp solvers reuse from one pair to the next on the same thread.
struct WindowBuffers {
  std::vector<Interval> forbidden, forbidden1, forbidden2, free, negated, pieces, next;
  std::vector<Interval> valley_free, valley_forbidden;  ///< WholeValleyBlocked
};
/// The calling thread's WindowBuffers.
inline WindowBuffers& Buffers() {
  thread_local WindowBuffers buffers;
  return buffers;
}

}  // namespace binpick::core::planner
