#include "core/silhouette/heightmap.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <utility>

#include "core/checks.h"
#include "core/errors.h"

namespace binpick::core {

std::uint64_t SplitMix64(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

Vec2 HeightMap::MinCorner() const { return origin_W - Vec2(0.5 * cell, 0.5 * cell); }

Vec2 HeightMap::MaxCorner() const {
  return Node(cols - 1, rows - 1) + Vec2(0.5 * cell, 0.5 * cell);
}

std::optional<double> HeightMap::HeightAt(const Vec2& p_W) const {
  const Vec2 q = (p_W - origin_W) / cell;
  if (!q.allFinite()) return std::nullopt;
  const double col = std::round(q.x());
  const double row = std::round(q.y());
  if (col < 0.0 || row < 0.0 || col > cols - 1 || row > rows - 1) return std::nullopt;
  const double h = At(static_cast<int>(col), static_cast<int>(row));
  if (std::isnan(h)) return std::nullopt;
  return h;
}

void ValidateHeightMap(const HeightMap& map) {
  RequirePositive(map.cell, "cell", {"height map: ", " must be a finite number > 0"});
  ThrowUnless(map.cols >= 1 && map.rows >= 1, "height map: cols and rows must be >= 1, got " +
                                                  std::to_string(map.cols) + " x " +
                                                  std::to_string(map.rows));
  ThrowUnless(map.origin_W.allFinite(), "height map: origin must be finite");
  const size_t expected = static_cast<size_t>(map.cols) * static_cast<size_t>(map.rows);
  ThrowUnless(map.z.size() == expected,
              "height map: z has " + std::to_string(map.z.size()) +
                  " values, expected cols*rows = " + std::to_string(expected));
  for (size_t i = 0; i < map.z.size(); ++i) {
    ThrowUnless(!std::isinf(map.z[i]), "height map: z[" + std::to_string(i) + "] is infinite");
  }
}

HeightMap MakeFlatHeightMap(double cell, const Vec2& origin_W, int cols, int rows, double z) {
  HeightMap map;
  map.cell = cell;
  map.origin_W = origin_W;
  map.cols = cols;
  map.rows = rows;
  map.z.assign(static_cast<size_t>(std::max(cols, 0)) * static_cast<size_t>(std::max(rows, 0)), z);
  ValidateHeightMap(map);
  return map;
}

bool InsideRings(const std::vector<std::vector<Vec2>>& rings, const Vec2& p) {
  bool inside = false;
  for (const auto& ring : rings) {
    const size_t n = ring.size();
    for (size_t i = 0, j = n - 1; i < n; j = i++) {
      const Vec2& a = ring[i];
      const Vec2& b = ring[j];
      if ((a.y() > p.y()) != (b.y() > p.y()) &&
          p.x() < (b.x() - a.x()) * (p.y() - a.y()) / (b.y() - a.y()) + a.x()) {
        inside = !inside;
      }
    }
  }
  return inside;
}

void PaintRegion(HeightMap& map, const std::vector<std::vector<Vec2>>& rings, double z,
                 const Vec2& slope) {
  // Only the nodes inside the rings' bounding box can change.
  Vec2 lo = Vec2::Constant(std::numeric_limits<double>::infinity());
  Vec2 hi = -lo;
  for (const auto& ring : rings) {
    for (const Vec2& p : ring) {
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
    }
  }
  if (!(lo.allFinite() && hi.allFinite())) return;
  const Vec2 qlo = (lo - map.origin_W) / map.cell;
  const Vec2 qhi = (hi - map.origin_W) / map.cell;
  const int c0 = std::max(0, static_cast<int>(std::floor(qlo.x())));
  const int r0 = std::max(0, static_cast<int>(std::floor(qlo.y())));
  const int c1 = std::min(map.cols - 1, static_cast<int>(std::ceil(qhi.x())));
  const int r1 = std::min(map.rows - 1, static_cast<int>(std::ceil(qhi.y())));
  for (int r = r0; r <= r1; ++r) {
    for (int c = c0; c <= c1; ++c) {
      const Vec2 p = map.Node(c, r);
      if (InsideRings(rings, p)) map.At(c, r) = z + slope.dot(p);
    }
  }
}

HeightMapSensor::HeightMapSensor(HeightMap map, const HeightMapSensorOptions& options)
    : map_(std::move(map)), options_(options) {
  ValidateHeightMap(map_);
  ThrowUnless(
      std::isfinite(options.noise_sigma) && options.noise_sigma >= 0.0,
      "height map sensor: noise sigma must be >= 0, got " + std::to_string(options.noise_sigma));
  ThrowUnless(options.dropout_probability >= 0.0 && options.dropout_probability < 1.0,
              "height map sensor: drop-out probability must be in [0, 1), got " +
                  std::to_string(options.dropout_probability));
  ThrowUnless(
      std::isfinite(options.spot_radius) && options.spot_radius >= 0.0,
      "height map sensor: spot radius must be >= 0, got " + std::to_string(options.spot_radius));
}

std::optional<Vec3> HeightMapSensor::Measure(const Vec2& target_W) {
  ThrowUnless(target_W.allFinite(), "range sensor: measurement target is not finite");
  // Three random words per measurement, from (seed, index) alone.
  const std::uint64_t base = SplitMix64(options_.seed ^ SplitMix64(index_++));
  const double u_drop = UnitDouble(SplitMix64(base + 1));
  const double u1 = UnitDouble(SplitMix64(base + 2));
  const double u2 = UnitDouble(SplitMix64(base + 3));

  const std::optional<double> centre = map_.HeightAt(target_W);
  if (!centre) return std::nullopt;
  if (u_drop < options_.dropout_probability) return std::nullopt;

  double z = *centre;
  if (options_.spot_radius > 0.0) {
    // Mean height under the spot: centre and 8 rim points that return.
    double sum = z;
    int count = 1;
    for (int k = 0; k < 8; ++k) {
      const double a = 0.25 * M_PI * k;
      const auto h = map_.HeightAt(target_W + options_.spot_radius * Direction(a));
      if (h) {
        sum += *h;
        ++count;
      }
    }
    z = sum / count;
  }
  if (options_.noise_sigma > 0.0) {
    // Box-Muller on (0, 1] x [0, 1).
    const double gauss = std::sqrt(-2.0 * std::log(1.0 - u1)) * std::cos(2.0 * M_PI * u2);
    z += options_.noise_sigma * gauss;
  }
  return Vec3(target_W.x(), target_W.y(), z);
}

}  // namespace binpick::core
