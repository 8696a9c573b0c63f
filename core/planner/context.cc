// The planning context and its thread-local scratch (core/planner/internal/context.h).
#include "core/planner/internal/context.h"

#include <algorithm>

namespace binpick::core::planner {
namespace {

/// The order of the orientation pieces in a list: by lower end, then by tag (each tag occurs
/// once in a list, so this is a strict total order and the sorted list is unique).
bool PieceBefore(const OrientationPiece& a, const OrientationPiece& b) {
  return a.lo < b.lo || (a.lo == b.lo && a.tagged < b.tagged);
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

}  // namespace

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

Context::Context(const Silhouette& s, const Grasper& g, Scratch* scratch)
    : grasper(g),
      set(scratch->set),
      orientation(scratch->orientation),
      join_orientation(scratch->join_orientation),
      frames(scratch->frames),
      valley_state(scratch->valley_state),
      grid(scratch->grid) {
  BuildPrimitives(s, g, &set, /*vertex_parameters=*/false);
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

}  // namespace binpick::core::planner
