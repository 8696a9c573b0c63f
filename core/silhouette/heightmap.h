// A height map on a regular grid, and a range sensor that reads it (for tests, the
// benchmark and `binpick silhouette --heightmap`).
//
// Frame and units: world frame, x and y horizontal, z up; metres. Node (col, row) lies
// at origin_W + (col, row) * cell; row 0 is at y = origin_W.y (y up). A NaN height is a
// node with no return.
#pragma once

#include <cstdint>
#include <optional>
#include <vector>

#include "core/geometry/geometry.h"
#include "core/silhouette/range_sensor.h"

namespace binpick::core {

struct HeightMap {
  double cell = 0.0;             ///< grid spacing, m (> 0).
  Vec2 origin_W = Vec2::Zero();  ///< position of node (0, 0).
  int cols = 0;                  ///< nodes along x.
  int rows = 0;                  ///< nodes along y.
  std::vector<double> z;         ///< cols * rows heights, row-major; NaN = no return.

  double At(int col, int row) const { return z[Index(col, row)]; }
  double& At(int col, int row) { return z[Index(col, row)]; }
  Vec2 Node(int col, int row) const {
    return origin_W + cell * Vec2(static_cast<double>(col), static_cast<double>(row));
  }
  /// Corners of the area the nodes cover (half a cell beyond the outer nodes).
  Vec2 MinCorner() const;
  Vec2 MaxCorner() const;
  /// Height of the node nearest to `p_W`; nullopt outside the map or on a NaN node.
  std::optional<double> HeightAt(const Vec2& p_W) const;

 private:
  size_t Index(int col, int row) const {
    return static_cast<size_t>(row) * static_cast<size_t>(cols) + static_cast<size_t>(col);
  }
};

/// Throws InputError for cell <= 0 or non-finite, cols or rows < 1, a size mismatch, a
/// non-finite origin or an infinite height (NaN is allowed: no return).
void ValidateHeightMap(const HeightMap& map);

/// A cols x rows map with every node at height `z`.
HeightMap MakeFlatHeightMap(double cell, const Vec2& origin_W, int cols, int rows, double z);

/// Sets the nodes inside the region bounded by `rings` (even-odd rule, so a ring inside
/// another is a hole) to the plane z + slope.dot(p), p the node position. Later paints
/// cover earlier ones, like a part lying on another.
void PaintRegion(HeightMap& map, const std::vector<std::vector<Vec2>>& rings, double z,
                 const Vec2& slope = Vec2::Zero());

/// True when `p` is inside the region bounded by `rings` (even-odd rule).
bool InsideRings(const std::vector<std::vector<Vec2>>& rings, const Vec2& p);

struct HeightMapSensorOptions {
  double noise_sigma = 0.0;          ///< Gaussian noise on z, m (0: none).
  double dropout_probability = 0.0;  ///< chance of "no return" per measurement, [0, 1).
  /// Spot radius, m: > 0 models mixed returns, the reading is the mean height under the
  /// spot (centre and 8 points on its rim), so a spot straddling a step reads between.
  double spot_radius = 0.0;
  std::uint64_t seed = 0;  ///< seeds noise and drop-outs.
};

/// Reads the height map along vertical beams: Measure(x, y) returns (x, y, z) with z
/// from the nearest node, plus the options' noise, drop-outs and mixed returns. The
/// k-th measurement's noise depends only on (seed, k): the same call sequence gives the
/// same readings.
class HeightMapSensor : public RangeSensor {
 public:
  /// Throws InputError for an invalid map or options.
  HeightMapSensor(HeightMap map, const HeightMapSensorOptions& options);

  std::optional<Vec3> Measure(const Vec2& target_W) override;

  const HeightMap& map() const { return map_; }

 private:
  HeightMap map_;
  HeightMapSensorOptions options_;
  std::uint64_t index_ = 0;
};

/// splitmix64 step: a well-mixed 64-bit hash, used to derive random streams from seeds.
std::uint64_t SplitMix64(std::uint64_t x);

/// Maps 64 random bits to a double in [0, 1) (53 bits), identically on every platform.
inline double UnitDouble(std::uint64_t bits) { return static_cast<double>(bits >> 11) * 0x1.0p-53; }

}  // namespace binpick::core
