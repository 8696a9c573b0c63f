// Checks of a grasp made with the random-access laser before it is executed, on what the
// cell can measure: is the palm's path clear, and are both contacts on the traced part's
// own surface? Each returns "" when the grasp passes, or the reason it is rejected; the
// caller moves on to the next grasp of the ranking.
//
// They answer the two failures the landing-zone check cannot see:
// - a neighbour higher than the fingertips but under the palm (the palm spans the full
//   opening, far wider than the landing zones), which stops the descent;
// - a silhouette that crossed onto a neighbour of about the same height where the two
//   touch (a break is only seen where the height jumps by more than dz), so that the
//   grasp lands on the neighbour: between the search's origin and a contact on the
//   neighbour the laser finds the gap between the two parts.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "core/geometry/silhouette.h"
#include "core/planner/grasp.h"
#include "sim/pick/gripper_def.h"

namespace binpick::sim {

/// One laser reading at (x, y): the measured height, or nullopt for no return.
using HeightReading = std::function<std::optional<double>(const Eigen::Vector2d&)>;

class LaserSensor;
/// `sensor`'s readings as heights (not owned; must outlive the function).
HeightReading LaserHeights(LaserSensor* sensor);

/// The checks before a grasp, by what their readings are for.
enum class ReadingPurpose { kHeights, kLanding, kContacts, kPalm };

/// The verification readings of a pick by check (they sum to
/// PointsByPhase::verification): the part's heights at the centre and along the contacts,
/// the landing zones, the walks to the contacts, the palm's footprint, and the lift check's
/// probes read again after the lift.
struct PointsByCheck {
  std::int64_t heights = 0;
  std::int64_t landing = 0;
  std::int64_t contacts = 0;
  std::int64_t palm = 0;
  std::int64_t lift = 0;

  std::int64_t Total() const { return heights + landing + contacts + palm + lift; }
  PointsByCheck& operator+=(const PointsByCheck& o) {
    heights += o.heights;
    landing += o.landing;
    contacts += o.contacts;
    palm += o.palm;
    lift += o.lift;
    return *this;
  }
  PointsByCheck& operator-=(const PointsByCheck& o) {
    heights -= o.heights;
    landing -= o.landing;
    contacts -= o.contacts;
    palm -= o.palm;
    lift -= o.lift;
    return *this;
  }
};

/// The laser readings taken while one part's grasps are checked, in the state they were
/// taken in (nothing moves between the checks). A grid point with a reading already within
/// `radius` of it takes that reading instead of a new one: the grasps of one part overlap,
/// the palm's footprint covers the landing zones and the walks, and the silhouette's own
/// trace lies along the contacts.
///
/// A reading where `reusable` is false (next to the silhouette, where it may see either
/// the part's top or what lies beside it) is never taken for another point: a grid point
/// on one side of an edge must not take a reading from the other side.
class ReadingCache {
 public:
  using Reusable = std::function<bool(const Eigen::Vector2d&)>;
  explicit ReadingCache(HeightReading measure, Reusable reusable = nullptr)
      : measure_(std::move(measure)), reusable_(std::move(reusable)) {}
  /// Remembers a reading taken before, in the same state (the silhouette's trace).
  void Remember(const Eigen::Vector2d& xy, std::optional<double> z);
  /// A new reading at `xy`, remembered.
  std::optional<double> At(const Eigen::Vector2d& xy);
  /// The nearest remembered reading within `radius` of `xy`, or a new one at `xy`.
  std::optional<double> Near(const Eigen::Vector2d& xy, double radius);
  /// `Near` with a fixed radius, as a HeightReading.
  HeightReading Within(double radius);
  /// The check the next new readings are for, and the new readings taken so far by check
  /// (the remembered ones are not counted; `lift` stays 0).
  void Charge(ReadingPurpose check) { charged_ = check; }
  const PointsByCheck& measured() const { return measured_; }

 private:
  struct Reading {
    Eigen::Vector2d xy;
    std::optional<double> z;
  };
  HeightReading measure_;
  Reusable reusable_;
  std::vector<Reading> readings_;
  ReadingPurpose charged_ = ReadingPurpose::kHeights;
  PointsByCheck measured_;
};

/// A part's verification readings by check: the new readings of `cache`, and the rest of
/// the `sensor_points` its sensor took (the lift check's probes, read during the pick).
PointsByCheck ReadingsByCheck(const ReadingCache& cache, std::int64_t sensor_points);

/// Default grid spacing of the palm check (`planner.palm_check_spacing`), the margin the
/// footprint is grown by on every side, and how far above its bottom a reading must stay
/// below.
inline constexpr double kPalmCheckSpacing = 0.01;
inline constexpr double kPalmCheckMargin = 0.005;
inline constexpr double kPalmCheckClearance = 0.002;

/// Rejects the grasp when a reading over the palm's footprint at the grasp (grown by
/// kPalmCheckMargin) is higher than the palm's bottom, finger_depth above `tip_z`, less
/// kPalmCheckClearance. The readings form a grid at most `spacing` apart, taken farthest
/// first (core::FarthestFirst) so that an obstruction ends the check early.
std::string PalmObstruction(const GripperDef& gripper, const core::Grasp& grasp, double tip_z,
                            const HeightReading& height, double spacing = kPalmCheckSpacing);

/// Step of the walks from the origin to the contacts; how far across a gap the walk looks
/// for the part's surface on both sides (a bore of the part, not a gap between parts);
/// how far around a traced hole readings are ignored.
inline constexpr double kWalkStep = 0.005;
inline constexpr double kBoreReach = 0.03;
inline constexpr double kHoleMargin = 0.003;

/// Walks from the search's origin to a point `inset` inside the middle of each contact,
/// one reading every kWalkStep, and rejects the grasp when a reading lies more than `dz`
/// below the highest readings on both sides of it (a gap between two surfaces), unless
/// the part's surface closes the gap on both sides across the walk within kBoreReach
/// (a bore). Readings inside the silhouette's holes are not taken.
std::string GapToContacts(const core::Silhouette& silhouette, const Eigen::Vector3d& origin,
                          const core::Grasp& grasp, double dz, double inset,
                          const HeightReading& height);

}  // namespace binpick::sim
