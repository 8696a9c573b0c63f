// The random-access range sensor that break-point following uses (paper section I-II):
// the caller names a horizontal position, the sensor returns the 3-D point it measured
// there, or "no return". Nothing else about the sensor (cameras, triangulation, noise
// model, rendering) is visible to the algorithm, so a simulated laser, a height map or a
// real device can serve.
//
// Frame and units: world frame W, right-handed, x and y horizontal, z up; metres.
#pragma once

#include <cstdint>
#include <optional>

#include "core/geometry/geometry.h"

namespace binpick::core {

/// A sensor that measures one surface point per call.
class RangeSensor {
 public:
  virtual ~RangeSensor() = default;

  /// Aims the beam at the horizontal position `target_W` (x, y in the world frame,
  /// metres) and measures the surface there.
  ///
  /// Returns p_WS, the measured surface point (world frame, metres, z up), or
  /// std::nullopt for "no return": nothing measured (the spot falls outside the field
  /// of view, is occluded from the cameras, lands on a drop-out, or the reading is
  /// rejected). "No return" is an ordinary answer, never an exception.
  ///
  /// For a vertical beam p_WS.xy equals target_W; an oblique beam may hit the surface
  /// a little away from it. The algorithm uses p_WS.z to tell top from bottom and the
  /// aimed positions for geometry. Noise, mixed returns at edges (the spot straddling a
  /// step) and drop-outs are the implementation's business. Not const: a sensor may
  /// keep state (noise stream, counters). Throws InputError only for a non-finite
  /// target.
  virtual std::optional<Vec3> Measure(const Vec2& target_W) = 0;
};

/// Wraps another sensor and counts the measurements made through it (including those
/// with no return). Does not own the wrapped sensor, which must outlive it.
class CountingRangeSensor : public RangeSensor {
 public:
  explicit CountingRangeSensor(RangeSensor& inner) : inner_(inner) {}

  std::optional<Vec3> Measure(const Vec2& target_W) override {
    ++count_;
    return inner_.Measure(target_W);
  }

  /// Number of Measure calls so far.
  std::int64_t count() const { return count_; }
  void ResetCount() { count_ = 0; }

 private:
  RangeSensor& inner_;
  std::int64_t count_ = 0;
};

}  // namespace binpick::core
