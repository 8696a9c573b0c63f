// A uniform hashed grid over 2-D segments: the spatial index behind the crossing check of
// NormalizeSilhouette and the finger collision checks of the grasp planner.
#pragma once

#include <cstdint>
#include <unordered_map>
#include <vector>

#include "core/geometry.h"

namespace binpick::core {

/// Axis-aligned box [lo, hi].
struct Box2 {
  Vec2 lo = Vec2::Zero();
  Vec2 hi = Vec2::Zero();
};

/// Buckets segments by the grid cells their bounding boxes overlap. Only non-empty cells
/// are stored, so the memory is O(number of segments + total cells overlapped).
class SegmentGrid {
 public:
  /// `cell` > 0 is the cell side in metres.
  SegmentGrid(std::vector<Segment2> segments, double cell);

  /// A cell size giving O(1) segments per cell on average for these segments.
  static double SuggestCellSize(const std::vector<Segment2>& segments);

  const std::vector<Segment2>& segments() const { return segments_; }
  double cell() const { return cell_; }

  /// Calls visit(index) once for every segment whose cell range meets `box` (a superset of
  /// the segments meeting the box). Not thread-safe (uses an internal visit stamp).
  template <typename Visit>
  void ForEachCandidate(const Box2& box, Visit&& visit) const;

 private:
  int64_t CellCoord(double v) const;
  static uint64_t Key(int64_t ix, int64_t iy) {
    return (static_cast<uint64_t>(ix) << 32) ^ (static_cast<uint64_t>(iy) & 0xffffffffULL);
  }

  std::vector<Segment2> segments_;
  double cell_;
  std::unordered_map<uint64_t, std::vector<int>> cells_;
  mutable std::vector<uint32_t> stamp_;
  mutable uint32_t current_stamp_ = 0;
};

template <typename Visit>
void SegmentGrid::ForEachCandidate(const Box2& box, Visit&& visit) const {
  if (++current_stamp_ == 0) {  // wrapped: reset the stamps
    std::fill(stamp_.begin(), stamp_.end(), 0u);
    current_stamp_ = 1;
  }
  const int64_t x0 = CellCoord(box.lo.x()), x1 = CellCoord(box.hi.x());
  const int64_t y0 = CellCoord(box.lo.y()), y1 = CellCoord(box.hi.y());
  for (int64_t ix = x0; ix <= x1; ++ix) {
    for (int64_t iy = y0; iy <= y1; ++iy) {
      const auto it = cells_.find(Key(ix, iy));
      if (it == cells_.end()) continue;
      for (const int s : it->second) {
        if (stamp_[s] == current_stamp_) continue;
        stamp_[s] = current_stamp_;
        visit(s);
      }
    }
  }
}

/// Bounding box of a segment.
inline Box2 SegmentBox(const Segment2& s) { return {s.a.cwiseMin(s.b), s.a.cwiseMax(s.b)}; }

}  // namespace binpick::core
