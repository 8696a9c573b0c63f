// FindGrasps: the spatial bucketing of the primitives and the pairing of their orientation
// sets, O(n log n); each candidate pair is solved by planner::Solve (core/planner/grasp.cc).
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <vector>

#include "core/checks.h"
#include "core/planner/grasp.h"
#include "core/planner/internal/context.h"
#include "core/planner/internal/solvers.h"

namespace binpick::core {

// The planner's internal names (core/planner/internal/).
using namespace planner;  // NOLINT(google-build-using-namespace)

namespace {

/// Side of the pairing's cells, in grasp reaches (FindGrasps, step 1).
constexpr double kCellReaches = 3.0;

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

/// The finger roles of the orientation lists: finger 1 on S or C, finger 2 on S, V or C
/// (shifted by pi), so that only admissible type pairs meet: (S, S), (S, V), (S, C), (C, C).
enum Role { kFirstS, kFirstC, kSecondS, kSecondV, kSecondC, kRoles };

/// The cells of FindGrasps' pairing.
struct Cells {
  double reach = 0.0;  ///< grasp reach with its rounding slack
  int count = 0;       ///< cells that hold a primitive (CellTable size)
};

/// Step 1a (FindGrasps step 1): the cell side and each primitive's cell range, into
/// scratch->ranges.
void AssignCellRanges(int n, double reach, Scratch* scratch) {
  Scratch& sc = *scratch;
  const std::vector<Box2>& regions = sc.regions;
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
  std::vector<CellRange>& ranges = sc.ranges;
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
}

/// Step 1b: the cells of each primitive (CSR, scratch->prim_cells), as indices into
/// scratch->table, with the CellEntryFlags kFirstColumn and kFirstRow of each.
int AssignCells(int n, Scratch* scratch) {
  Scratch& sc = *scratch;
  const std::vector<CellRange>& ranges = sc.ranges;
  CellTable& table = sc.table;
  table.Clear();
  table.Reserve(static_cast<size_t>(n));
  std::vector<int>& prim_cells = sc.prim_cells;
  std::vector<unsigned char>& prim_cell_flags = sc.prim_cell_flags;
  std::vector<int>& prim_cells_start = sc.prim_cells_start;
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
  return table.Size();
}

/// Step 2a (FindGrasps step 2): each primitive's orientation sets as pieces of [0, 2 pi) in
/// scratch->pieces, one list per Role, each sorted by lower end; scratch->wraps marks the sets
/// that wrap.
void ListPieces(const Context& ctx, Scratch* scratch) {
  Scratch& sc = *scratch;
  const int n = static_cast<int>(ctx.set.primitives.size());
  // The orientation sets as pieces of [0, 2 pi), one sorted list per role (finger 1:
  //    S or C; finger 2: S, V or C, shifted by pi), so that only admissible type pairs
  //    meet: (S, S), (S, V), (S, C), (C, C). Each list is sorted once by lower end, then
  //    distributed to the cells in that order, so that every cell's lists are sorted.
  std::array<std::vector<OrientationPiece>, kRoles>& pieces = sc.pieces;
  for (auto& list : pieces) list.clear();
  // Per primitive and finger: whether its set wraps (then its pieces pair only through the
  // wrapped ones when the other set wraps too: two wrapping sets meet at 0 anyway).
  std::vector<char>& wraps = sc.wraps;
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
  for (auto& list : pieces) SortPieces(&list, scratch);
}

/// Step 2b: the pieces distributed to the cells of their primitive in sorted order, so that
/// every (cell, role) list is sorted: scratch->cell_entries[cell_start[c * kRoles + r] ..
/// cell_start[c * kRoles + r + 1]).
void DistributePieces(int cells, Scratch* scratch) {
  Scratch& sc = *scratch;
  const auto& pieces = sc.pieces;
  const std::vector<char>& wraps = sc.wraps;
  const std::vector<int>& prim_cells = sc.prim_cells;
  const std::vector<int>& prim_cells_start = sc.prim_cells_start;
  const std::vector<unsigned char>& prim_cell_flags = sc.prim_cell_flags;
  std::vector<int>& cell_start = sc.cell_start;
  std::vector<CellEntry>& entries = sc.cell_entries;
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
  std::vector<int>& fill = sc.fill;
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
}

/// Step 3 (FindGrasps): the candidate pairs of every cell, each solved into `grasps`.
void PairInCells(const Context& ctx, const Scratch& scratch, const Cells& grid,
                 std::vector<Grasp>* found) {
  const std::vector<StraightFrame>& frames = ctx.frames;
  const std::vector<Box2>& regions = scratch.regions;
  const std::vector<int>& cell_start = scratch.cell_start;
  const std::vector<CellEntry>& entries = scratch.cell_entries;
  const int cells = grid.count;
  const double reach = grid.reach;
  std::vector<Grasp>& grasps = *found;
  // In each cell, pair each finger-1 set only with the finger-2 sets inside its angular
  //    window (interval join: every overlapping pair has one interval whose lower end lies
  //    inside the other; found by a merge of the two sorted lists), keep the pair in the
  //    first cell both share, filter by the contacts' positions (MayPair) and solve.
  constexpr unsigned kCorner = kFirstColumn | kFirstRow;
  const double reach_squared = reach * reach;
  const auto emit = [&](const CellEntry& x, const CellEntry& y, bool same_type) {
    if (((x.flags | y.flags) & kCorner) != kCorner) return;  // handled in another cell
    const int p = x.prim, q = y.prim;
    if (same_type && !(p < q)) return;  // (S, S) and (C, C): each physical pair once
    if ((x.flags & y.flags & kWraps) && !(x.flags & y.flags & kWrappedPiece)) return;
    if (BoxGapExceeds(regions[p], regions[q], reach, reach_squared)) return;
    if (!MayPair(ctx, frames, p, q) || !planner::OrientationsMeet(ctx, p, q)) return;
    planner::Solve(ctx, p, q, &grasps);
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
}

}  // namespace

std::vector<Grasp> FindGrasps(const Silhouette& silhouette, const Grasper& grasper) {
  ValidateGrasper(grasper);
  Scratch& scratch = ThreadScratch();
  const Context ctx(silhouette, grasper, &scratch);
  const int n = static_cast<int>(ctx.set.primitives.size());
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
  AssignCellRanges(n, reach, &scratch);
  const Cells grid{reach, AssignCells(n, &scratch)};
  // 2. The orientation sets as sorted pieces, distributed to the cells (ListPieces,
  //    DistributePieces).
  ListPieces(ctx, &scratch);
  DistributePieces(grid.count, &scratch);
  // 3. In each cell, the candidate pairs by an interval join, each solved (PairInCells).
  std::vector<Grasp>& grasps = scratch.grasps;
  grasps.clear();
  PairInCells(ctx, scratch, grid, &grasps);
  return planner::SortedGrasps(&grasps);
}

}  // namespace binpick::core
