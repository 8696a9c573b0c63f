#include "core/segment_grid.h"

#include <algorithm>
#include <cassert>
#include <cmath>

namespace binpick::core {

SegmentGrid::SegmentGrid(std::vector<Segment2> segments, double cell)
    : segments_(std::move(segments)), cell_(cell), stamp_(segments_.size(), 0u) {
  assert(cell_ > 0.0 && std::isfinite(cell_));
  cells_.reserve(2 * segments_.size() + 1);
  for (int i = 0; i < static_cast<int>(segments_.size()); ++i) {
    // Register the segment in the cells it passes through, column by column: for each
    // column of cells the y-range of the segment inside it (a long diagonal segment
    // costs O(length / cell) cells, not the square of that).
    Vec2 a = segments_[i].a, b = segments_[i].b;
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
      for (int64_t iy = y0; iy <= y1; ++iy) {
        cells_[Key(ix, iy)].push_back(i);
      }
    }
  }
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

int64_t SegmentGrid::CellCoord(double v) const {
  return static_cast<int64_t>(std::floor(v / cell_));
}

}  // namespace binpick::core
