#include "core/geometry/segment_grid.h"

#include <algorithm>
#include <cassert>
#include <cmath>

namespace binpick::core {

void CellTable::Reserve(size_t keys) {
  keys_.reserve(keys);
  key_slots_.reserve(keys);
  size_t size = 16;
  while (size < 2 * keys) size *= 2;
  // Grow, or shrink a table left much larger by an earlier, bigger use (lookups in a
  // sparse table miss the cache).
  if (size > slots_.size() || (keys_.empty() && slots_.size() > 4 * size)) Rehash(size);
}

int CellTable::Insert(uint64_t key) {
  if (2 * (keys_.size() + 1) > slots_.size()) Rehash(std::max<size_t>(16, 2 * slots_.size()));
  size_t i = Hash(key) & (slots_.size() - 1);
  while (slots_[i].index >= 0) {
    if (slots_[i].key == key) return slots_[i].index;
    i = (i + 1) & (slots_.size() - 1);
  }
  slots_[i] = {key, static_cast<int>(keys_.size())};
  keys_.push_back(key);
  key_slots_.push_back(i);
  return slots_[i].index;
}

void CellTable::Rehash(size_t slots) {
  if (keys_.empty() && slots < slots_.size()) {
    std::vector<Slot>(slots, kEmpty).swap(slots_);  // release the larger table
  } else {
    slots_.assign(slots, kEmpty);
  }
  for (size_t k = 0; k < keys_.size(); ++k) {
    size_t i = Hash(keys_[k]) & (slots_.size() - 1);
    while (slots_[i].index >= 0) i = (i + 1) & (slots_.size() - 1);
    slots_[i] = {keys_[k], static_cast<int>(k)};
    key_slots_[k] = i;
  }
}

template <typename F>
void SegmentGrid::ForEachCellOf(const Segment2& s, F&& f) const {
  // Column by column: for each column of cells the y-range of the segment inside it (a
  // long diagonal segment costs O(length / cell) cells, not the square of that).
  Vec2 a = s.a, b = s.b;
  if (a.x() > b.x()) std::swap(a, b);
  const double slack = 1e-9 * cell_;  // guards against rounding at cell borders
  const int64_t x0 = CellCoord(a.x() - slack), x1 = CellCoord(b.x() + slack);
  const double dx = b.x() - a.x();
  for (int64_t ix = x0; ix <= x1; ++ix) {
    double ya = a.y(), yb = b.y();
    if (dx > 0.0) {
      const double xa = std::max(a.x(), static_cast<double>(ix) * cell_);
      const double xb = std::min(b.x(), static_cast<double>(ix + 1) * cell_);
      ya = a.y() + (b.y() - a.y()) * ((xa - a.x()) / dx);
      yb = a.y() + (b.y() - a.y()) * ((xb - a.x()) / dx);
    }
    const int64_t y0 = CellCoord(std::min(ya, yb) - slack);
    const int64_t y1 = CellCoord(std::max(ya, yb) + slack);
    for (int64_t iy = y0; iy <= y1; ++iy) f(ix, iy);
  }
}

SegmentGrid::SegmentGrid(std::vector<Segment2> segments, double cell) {
  segments_ = std::move(segments);
  Assign(segments_, cell);
}

void SegmentGrid::Assign(const std::vector<Segment2>& segments, double cell) {
  assert(cell > 0.0 && std::isfinite(cell));
  if (&segments != &segments_) segments_.assign(segments.begin(), segments.end());
  cell_ = cell;
  stamp_.assign(segments_.size(), 0u);
  current_stamp_ = 0;
  // Two passes over the segments' cells (count, then fill): a flat member array per cell.
  entry_cell_.clear();
  entry_cell_.reserve(3 * segments_.size());
  entry_segment_.clear();
  entry_segment_.reserve(3 * segments_.size());
  table_.Clear();
  dense_.clear();
  if (!segments_.empty()) {
    // The cells of the bounding box, one cell of margin beyond the slack of ForEachCellOf.
    Vec2 lo = segments_[0].a, hi = segments_[0].a;
    for (const Segment2& s : segments_) {
      lo = lo.cwiseMin(s.a.cwiseMin(s.b));
      hi = hi.cwiseMax(s.a.cwiseMax(s.b));
    }
    const int64_t x0 = CellCoord(lo.x()) - 1, x1 = CellCoord(hi.x()) + 1;
    const int64_t y0 = CellCoord(lo.y()) - 1, y1 = CellCoord(hi.y()) + 1;
    const double count = static_cast<double>(x1 - x0 + 1) * static_cast<double>(y1 - y0 + 1);
    if (count <= 16.0 * static_cast<double>(segments_.size()) + 4096.0) {
      dense_x0_ = x0;
      dense_y0_ = y0;
      dense_nx_ = x1 - x0 + 1;
      dense_ny_ = y1 - y0 + 1;
      dense_.assign(static_cast<size_t>(dense_nx_ * dense_ny_), -1);
    }
  }
  int cells = 0;
  const auto fill_entries = [&] {
    bool inside = true;
    for (int i = 0; i < static_cast<int>(segments_.size()) && inside; ++i) {
      ForEachCellOf(segments_[i], [&](int64_t ix, int64_t iy) {
        const int c = InsertCell(ix, iy, &cells);
        inside = inside && c >= 0;
        entry_cell_.push_back(c);
        entry_segment_.push_back(i);
      });
    }
    return inside;
  };
  if (dense_.empty() || !fill_entries()) {
    // The hash table (also when a cell fell outside the dense box: coordinates far from the
    // origin, whose rounding exceeds the box's margin).
    dense_.clear();
    entry_cell_.clear();
    entry_segment_.clear();
    cells = 0;
    table_.Reserve(2 * segments_.size() + 1);
    fill_entries();
  }
  start_.assign(static_cast<size_t>(cells) + 1, 0);
  for (const int c : entry_cell_) ++start_[static_cast<size_t>(c) + 1];
  for (int c = 0; c < cells; ++c) start_[c + 1] += start_[c];
  members_.resize(entry_cell_.size());
  fill_.assign(start_.begin(), start_.end() - 1);
  for (size_t e = 0; e < entry_cell_.size(); ++e) {
    members_[fill_[entry_cell_[e]]++] = entry_segment_[e];
  }
}

int SegmentGrid::InsertCell(int64_t ix, int64_t iy, int* cells) {
  if (!dense_.empty()) {
    if (ix < dense_x0_ || ix >= dense_x0_ + dense_nx_ || iy < dense_y0_ ||
        iy >= dense_y0_ + dense_ny_) {
      return -1;  // outside the box (Assign falls back to the hash table)
    }
    int& slot = dense_[static_cast<size_t>((ix - dense_x0_) * dense_ny_ + (iy - dense_y0_))];
    if (slot < 0) slot = (*cells)++;
    return slot;
  }
  const int index = table_.Insert(CellTable::Key(ix, iy));
  *cells = table_.Size();
  return index;
}

double SegmentGrid::SuggestCellSize(const std::vector<Segment2>& segments) {
  if (segments.empty()) return 1.0;
  double total = 0.0;
  Vec2 lo = segments[0].a, hi = segments[0].a;
  for (const auto& s : segments) {
    total += (s.b - s.a).norm();
    lo = lo.cwiseMin(s.a.cwiseMin(s.b));
    hi = hi.cwiseMax(s.a.cwiseMax(s.b));
  }
  const double mean = total / static_cast<double>(segments.size());
  const Vec2 extent = hi - lo;
  // Twice the mean edge length (O(1) segments per cell along the boundary), but never
  // below 2^-20 of the extent (keeps cell coordinates bounded for degenerate inputs).
  const double floor_size = std::max(extent.x(), extent.y()) * 0x1.0p-20;
  const double cell = std::max(2.0 * mean, floor_size);
  return cell > 0.0 ? cell : 1.0;
}

}  // namespace binpick::core
