// A uniform hashed grid over 2-D segments: the spatial index behind the crossing check of
// NormalizeSilhouette and the finger collision checks of the grasp planner.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <type_traits>
#include <vector>

#include "core/geometry/geometry.h"

namespace binpick::core {

/// Axis-aligned box [lo, hi].
struct Box2 {
  Vec2 lo = Vec2::Zero();
  Vec2 hi = Vec2::Zero();
};

/// Open-addressing hash table of occupied grid cells: 64-bit cell key -> dense index
/// 0, 1, ... in order of first insertion (deterministic).
class CellTable {
 public:
  /// Key of cell (ix, iy); injective for |ix|, |iy| < 2^31.
  static uint64_t Key(int64_t ix, int64_t iy) {
    return (static_cast<uint64_t>(ix) << 32) ^ (static_cast<uint64_t>(iy) & 0xffffffffULL);
  }
  /// Prepares for about `keys` distinct keys (the table grows beyond that if needed).
  void Reserve(size_t keys);
  /// Removes every key, keeping the memory; O(number of keys), not of the table size.
  void Clear() {
    for (const size_t slot : key_slots_) slots_[slot] = kEmpty;
    keys_.clear();
    key_slots_.clear();
  }
  /// Index of `key`, inserted if new.
  int Insert(uint64_t key);
  /// Index of `key`, or -1.
  int Find(uint64_t key) const {
    if (slots_.empty()) return -1;
    for (size_t i = Hash(key) & (slots_.size() - 1);; i = (i + 1) & (slots_.size() - 1)) {
      const Slot& s = slots_[i];
      if (s.index < 0 || s.key == key) return s.index;
    }
  }
  int Size() const { return static_cast<int>(keys_.size()); }
  uint64_t KeyAt(int index) const { return keys_[static_cast<size_t>(index)]; }

 private:
  static uint64_t Hash(uint64_t z) {
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
  }
  void Rehash(size_t slots);
  /// A slot holds its key next to its index (-1: empty), so a lookup reads one place.
  struct Slot {
    uint64_t key;
    int index;
  };
  static constexpr Slot kEmpty{0, -1};
  std::vector<Slot> slots_;
  std::vector<uint64_t> keys_;
  std::vector<size_t> key_slots_;  ///< slot of each key
};

/// Buckets segments by the grid cells they pass through. Only non-empty cells are stored
/// (a hash table over a flat member array), so the memory is O(number of segments + total
/// cells overlapped). When the segments' bounding box holds few cells (at most 16 per
/// segment, plus 4,096), a dense array over it maps cells to the stored ones instead of the
/// hash table (one read per lookup; the same cells, members and visits).
class SegmentGrid {
 public:
  /// `cell` > 0 is the cell side in metres.
  SegmentGrid(std::vector<Segment2> segments, double cell);
  SegmentGrid() = default;  ///< empty; fill with Assign.

  /// Rebuilds the grid over `segments` (copied), reusing this grid's memory.
  void Assign(const std::vector<Segment2>& segments, double cell);

  /// A cell size giving O(1) segments per cell on average for these segments.
  static double SuggestCellSize(const std::vector<Segment2>& segments);

  const std::vector<Segment2>& segments() const { return segments_; }
  double cell() const { return cell_; }

  /// Calls visit(index) once for every segment whose cells meet `box` (a superset of the
  /// segments meeting the box). A visit that returns bool stops the walk by returning false.
  /// Not thread-safe (uses an internal visit stamp).
  template <typename Visit>
  void ForEachCandidate(const Box2& box, Visit&& visit) const;

 private:
  /// Index of stored cell (ix, iy), or -1.
  int FindCell(int64_t ix, int64_t iy) const {
    if (!dense_.empty()) {
      if (ix < dense_x0_ || ix >= dense_x0_ + dense_nx_ || iy < dense_y0_ ||
          iy >= dense_y0_ + dense_ny_) {
        return -1;
      }
      return dense_[static_cast<size_t>((ix - dense_x0_) * dense_ny_ + (iy - dense_y0_))];
    }
    return table_.Find(CellTable::Key(ix, iy));
  }
  /// Index of cell (ix, iy), stored if new (Assign); -1 if outside the dense box.
  int InsertCell(int64_t ix, int64_t iy, int* cells);

  int64_t CellCoord(double v) const {
    const double q = v / cell_;
    if (std::abs(q) < 0x1.0p52) {  // std::floor by truncation (exact in this range)
      const int64_t i = static_cast<int64_t>(q);
      return q < static_cast<double>(i) ? i - 1 : i;
    }
    return static_cast<int64_t>(std::floor(q));
  }
  /// Calls f(ix, iy) for every cell the segment passes through (column by column).
  template <typename F>
  void ForEachCellOf(const Segment2& s, F&& f) const;

  std::vector<Segment2> segments_;
  double cell_ = 1.0;
  CellTable table_;
  std::vector<int> start_;    ///< members of cell c: members_[start_[c] .. start_[c + 1])
  std::vector<int> members_;  ///< segment indices, ascending within a cell
  std::vector<int> entry_cell_, entry_segment_, fill_;  ///< construction scratch (kept for reuse)
  // The dense map (empty: the hash table is used): cell (ix, iy) of the box [x0, x0 + nx) x
  // [y0, y0 + ny) is stored cell dense_[(ix - x0) * ny + (iy - y0)], -1 if none.
  std::vector<int> dense_;
  int64_t dense_x0_ = 0, dense_y0_ = 0, dense_nx_ = 0, dense_ny_ = 0;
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
      const int c = FindCell(ix, iy);
      if (c < 0) continue;
      for (int k = start_[c]; k < start_[c + 1]; ++k) {
        const int s = members_[k];
        if (stamp_[s] == current_stamp_) continue;
        stamp_[s] = current_stamp_;
        if constexpr (std::is_same_v<decltype(visit(s)), bool>) {
          if (!visit(s)) return;
        } else {
          visit(s);
        }
      }
    }
  }
}

/// Bounding box of a segment.
inline Box2 SegmentBox(const Segment2& s) { return {s.a.cwiseMin(s.b), s.a.cwiseMax(s.b)}; }

}  // namespace binpick::core
