// Physical execution of one planned top-down grasp in MuJoCo, and its outcome.
//
// Phases (hand frame H and names: sim/gripper_model.h; motion parameters: GripperDef):
//  1. approach: from wherever the hand is, up to the transport height, over the grasp,
//     turning to theta; the fingers open to aperture + 2 approach_margin meanwhile; any
//     contact felt on the way is an approach collision;
//  2. descent: fast to guarded_height above the part's measured top, then at
//     descent_speed to the requested fingertip height; it stops on the first contact the
//     hand feels. A contact higher than the measured top plus landing_tolerance aborts
//     the pick (approach_collision), whatever it touched; a lower one ends the descent
//     there (sim/pick/hand_sensing.h: decisions from what the hand senses, never from
//     which body it touched);
//  3. close: the finger set points close at closing_speed until both fingers touch, then
//     the force rises to the grip force (actuator limit) and the grip settles; with a
//     grip check (PickRequest::grip_check_tolerance), fingers that closed far inside the
//     planned aperture release and the hand backs off (outcome missed);
//  4. lift: slowly over guarded_height, where a hold check (PickRequest::hold_check) watches
//     the wrist's torque and puts back a part the pads cannot hold (outcome missed), and
//     at whose end a lift check (PickRequest::lift_check) may put back a part that the
//     sensor does not see rise;
//     then to lift_height above the rim, hold, optional shake;
//  5. transport over the table, place: lowered until a carried part touches the table
//     (guarded), the fingers open, the hand retreats; settle.
// The simulation is checked at every step: NaN, huge velocities or accelerations and any
// MuJoCo warning end the pick as physics_failure (never an exception, never a success).
//
// The solver settings (timestep, cone, impratio, noslip, condim of the parts) are the
// compiled model's: the scenario's `physics` section; the pads' are the GripperDef's.
#pragma once

#include <mujoco/mujoco.h>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <functional>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "sim/pick/gripper_def.h"
#include "sim/pick/gripper_model.h"
#include "sim/pick/hand_sensing.h"
#include "sim/scene/part_sleep.h"
#include "sim/scene/step_observer.h"
#include "sim/pick/outcome.h"

namespace binpick::sim {

/// Any qvel entry (m/s or rad/s) beyond this is a physics failure: far beyond anything a
/// cell does (a small pin squirting out of a grip spins at a few tens of rad/s), far below
/// what a diverging solver produces.
inline constexpr double kMaxPhysicalSpeed = 200.0;

/// Moments of a pick at which an observer sees the state: the grip has settled (before
/// the lift), the hand has lifted, held and shaken, the pick has ended (parts placed, hand
/// retreated, table settled). A pick that ends early reaches only the earlier ones.
enum class PickCheckpoint { kClosed, kLifted, kPlaced };

/// "closed", "lifted", "placed".
const char* PickCheckpointName(PickCheckpoint checkpoint);

/// What one look of the lift check says (PickRequest::lift_check).
enum class LiftVerdict { kHolds, kPutBack, kLookAgain };
struct LiftAnswer {
  LiftVerdict verdict = LiftVerdict::kHolds;
  std::string reason;  ///< kPutBack: the record's detail.
};

/// A planned top-down grasp and the cell around it, in the world frame W.
struct PickRequest {
  /// Grasp centre (midpoint between the two contact lines), xy.
  Eigen::Vector2d center_W = Eigen::Vector2d::Zero();
  /// Direction u = (cos, sin)(theta) of the fingers' contact edges; the fingers close
  /// along n = (-sin, cos)(theta) (core::Grasp's convention). theta and theta + pi are the
  /// same grasp for this symmetric gripper.
  double theta = 0.0;
  /// Planned distance between the two contact lines, m.
  double aperture = 0.0;
  /// Distance between the fingers' faces before the descent, m; NaN (the default):
  /// min(aperture + 2 approach_margin, max_opening).
  double pre_opening = std::numeric_limits<double>::quiet_NaN();
  /// Measured height of the part's top near the grasp (world z).
  double part_top_z = 0.0;
  /// Height the fingertips descend to (world z); see DescentTipHeight.
  double tip_z = 0.0;
  /// MuJoCo body id of the intended part (ground truth: it labels the outcome, never
  /// steers the pick); -1 when no part lies under the silhouette's origin (any part
  /// lifted is then wrong_part).
  int target_body = -1;
  /// Body ids of every workpiece in the scene (the target included).
  std::vector<int> part_bodies;
  /// Height of the bin's rim (top of the walls) and of its inner floor, world z.
  double rim_z = 0.75;
  double floor_z = 0.0;
  /// A contact felt during the guarded descent higher than part_top_z + this (m) aborts
  /// the pick (approach_collision), whatever was touched; one lower is where the fingers
  /// meet the planned contacts, and they close from there (JudgeLanding).
  double landing_tolerance = kLandingHeightTolerance;
  /// When the guarded descent aborts (landing_tolerance above): back off to guarded_height
  /// above the part's top and end as approach_collision with PickResult::backed_off set,
  /// so that the caller can try another grasp. The descent stops on the first contact
  /// felt, at descent speed: nothing was gripped, and the hand can leave as it came.
  bool back_off_on_abort = false;
  /// Grip check after closing (m; negative: none): if the fingers close to less than
  /// `aperture - grip_check_tolerance`, they are not on the planned contacts; the pick
  /// then releases, backs off above the part and ends as missed with
  /// PickResult::grip_check_failed set (see GripCheckTolerance).
  double grip_check_tolerance = -1.0;
  /// Hold check over the slow first guarded_height of the lift, at every step: once the
  /// wrist's torque about the fingers' edges exceeds what the pads can hold
  /// (sim/pick/hold_check.h), the lift stops, the part is lowered back, the fingers open,
  /// the hand backs off above it and the pick ends as missed with
  /// PickResult::hold_check_failed set.
  bool hold_check = false;
  /// Lift check, if set (sim/pick/lift_check.h): called with the state when the slow
  /// first guarded_height of the lift is done and the hold check has passed; `lift` is how
  /// far the hand rose (m). kPutBack stops the lift there: the part is lowered back and
  /// released as by the hold check, and the pick ends as missed with
  /// PickResult::lift_check_failed set and the reason as its detail. kLookAgain (only when
  /// `last_look` is false) lifts slowly by another guarded_height, the hold check still
  /// watching, and calls it again with `last_look` true.
  std::function<LiftAnswer(const mjData&, double lift, bool last_look)> lift_check;
  /// Called, if set, at each checkpoint the pick reaches (snapshots, debugging); it must
  /// not change the state.
  std::function<void(PickCheckpoint, const mjData&)> on_checkpoint;
  /// Parts at rest sleep during the pick (sim/part_sleep.h), if set: it must be built on
  /// the model the pick runs on, whose contact bitmasks it switches while the pick runs
  /// (restored when ExecutePick returns). Null: every part is simulated at every step.
  PartSleep* sleep = nullptr;
  /// Sees every step and phase of the pick (replays), if set; not owned.
  StepObserver* step_observer = nullptr;
};

/// The grip check's tolerance for a planned aperture: max(kGripCheckMinTolerance,
/// kGripCheckRelativeTolerance * aperture). A clean grip closes to within a few mm of the
/// planned aperture (the silhouette's error plus the pads' compliance); fingers that
/// slide past the planned contacts close 20 mm or more further.
inline constexpr double kGripCheckMinTolerance = 0.008;
inline constexpr double kGripCheckRelativeTolerance = 0.15;
double GripCheckTolerance(double aperture);

/// Fingertip height for a grasp: the part's top minus the insertion depth, but no lower
/// than the highest point measured in the fingers' landing zones plus the landing
/// clearance.
double DescentTipHeight(const GripperDef& def, double part_top_z, double landing_max_z);

/// Margin of the landing zones around a finger's footprint, and their gap to the planned
/// contact line.
inline constexpr double kLandingMargin = 0.002;
inline constexpr double kLandingContactGap = 0.0;

/// Where one finger comes down and sweeps while closing: a rectangle centred at
/// `center_W`, with half-extents `half_size` along (u, n) of the grasp. Along u it is the
/// finger's length plus kLandingMargin each side; along n it runs from kLandingContactGap
/// outside the contact line to the back of the opened finger plus kLandingMargin.
struct LandingZone {
  Eigen::Vector2d center_W = Eigen::Vector2d::Zero();
  Eigen::Vector2d half_size = Eigen::Vector2d::Zero();
  double theta = 0.0;
  /// Largest distance between neighbouring sample points.
  double spacing = 0.0075;
  /// Points to measure: an even grid over the zone, corners included, at most `spacing`
  /// apart along u and n.
  std::vector<Eigen::Vector2d> SamplePoints() const;
};

/// The landing zones of the two fingers for a grasp (opened to aperture +
/// 2 approach_margin, capped at max_opening): finger 1 on the -n side, finger 2 on +n.
std::array<LandingZone, 2> FingerLandingZones(const GripperDef& def,
                                              const Eigen::Vector2d& center_W, double theta,
                                              double aperture);

/// Pose of the part in the hand frame at a checkpoint, and how far it moved in the hand
/// since the grip was closed.
struct PartInHand {
  Eigen::Vector3d p_HP = Eigen::Vector3d::Zero();
  Eigen::Quaterniond q_HP = Eigen::Quaterniond::Identity();
  double slip_mm = 0.0;   ///< |p_HP - p_HP(after close)|, mm.
  double slip_deg = 0.0;  ///< rotation angle of q_HP(after close)^-1 q_HP, degrees.
};

/// Everything measured during one pick.
struct PickResult {
  PickOutcome outcome = PickOutcome::kPhysicsFailure;
  std::string detail;  ///< one line: why this outcome.
  /// Target part pose in the hand after closing, after lift + hold + shake, after the
  /// transport (before placing); empty where the target was not in the hand.
  std::optional<PartInHand> after_close, after_lift, after_transport;
  /// How far the closing fingers pushed the target in the world, mm and degrees.
  double closing_push_mm = 0.0;
  double closing_push_deg = 0.0;
  /// The descent stopped on a contact before the requested height (the body touched).
  bool descent_stopped = false;
  /// Height of the highest contact felt where it stopped (NaN: it did not stop), and the
  /// body touched there (ground truth, for the record only).
  double descent_contact_z = std::numeric_limits<double>::quiet_NaN();
  int descent_contact_body = -1;
  double tip_z_reached = 0.0;       ///< fingertip height at the end of the descent.
  bool target_gripped = false;      ///< both fingers touched the target after closing.
  bool grip_check_failed = false;   ///< the grip check released the part (outcome missed).
  bool hold_check_failed = false;   ///< the hold check put the part back (outcome missed).
  bool lift_check_failed = false;   ///< the lift check put the part back (outcome missed).
  /// The descent aborted and the hand backed off (PickRequest::back_off_on_abort).
  bool backed_off = false;
  int lift_check_looks = 0;         ///< readings the lift check took: 0 (none), 1 or 2.
  /// The hold check's reading nearest to (or past) its limit: tilt torque and limit, N m
  /// (NaN: no hold check was made).
  double hold_torque = std::numeric_limits<double>::quiet_NaN();
  double hold_limit = std::numeric_limits<double>::quiet_NaN();
  double grip_opening = 0.0;        ///< finger opening after closing, m.
  std::vector<int> lifted_bodies;   ///< parts carried after lift + hold + shake.
  std::vector<int> carried_bodies;  ///< parts carried at the end of the transport.
  std::vector<int> table_bodies;    ///< parts on the table at the end.
  double sim_time = 0.0;            ///< simulated seconds of the whole pick.
  long steps = 0;                   ///< mj_step calls.
  double asleep_fraction = 0.0;     ///< part-steps spent asleep (PickRequest::sleep).
  double wall_time = 0.0;           ///< seconds.
};

/// Runs one pick on `data` (modified in place; it ends in the final settled state).
/// `model` must contain the gripper (BuildGripperMjcf) and `ids` its FindGripperIds.
/// A request whose aperture is not in (0, max_opening] returns no_grasp without
/// simulating. Throws std::invalid_argument for a request naming bodies outside the model.
PickResult ExecutePick(const mjModel& model, mjData* data, const GripperIds& ids,
                       const GripperDef& def, const PickRequest& request);

}  // namespace binpick::sim
