// Definition of the two-finger parallel gripper and of how one pick is executed: finger
// geometry, grip force, pad contact physics, the speeds and heights of the phases
// (approach, guarded descent, close, lift, hold, shake, transport, place, settle) and the
// table beside the bin where picked parts are put down. Filled from the scenario's
// `gripper` section, validated once, then passed by value.
//
// Units: metres, seconds, newtons, radians, kilograms. World frame: z up, the floor at
// z = 0. Gripper frame: finger 1's contact edge along u = (cos theta, sin theta), the
// fingers close along the horizontal normal n (see core/grasp.h).
#pragma once

#include <Eigen/Core>
#include <nlohmann/json_fwd.hpp>
#include <string>

#include "core/planner/grasp.h"

namespace binpick::sim {

/// Contact physics of the finger pads (MuJoCo geom attributes of the pad boxes). The
/// pads have MuJoCo priority 1, so a pad-part contact takes the pad's friction, condim,
/// solref and solimp (the pad is the compliant side of the contact); without it MuJoCo
/// would average the pad's solref with the part's default 0.02 s and triple the pad's
/// time constant. The solver-wide settings (cone, impratio, noslip, timestep) belong to
/// the scenario's `physics` section.
struct PadPhysicsDef {
  /// Contact dimensionality: 3 (sliding only), 4 (+ torsional, needed so that off-centre
  /// grasps do not twist the part freely), 6 (+ rolling).
  int condim = 4;
  /// Torsional friction coefficient (MuJoCo's second friction value, in metres: about
  /// mu times the radius of the contact patch).
  double torsional_friction = 0.005;
  /// Rolling friction coefficient (used with condim 6 only).
  double rolling_friction = 0.0001;
  /// Contact solref (time constant, damping ratio): stiffer than MuJoCo's 0.02 default so
  /// that a 60 N grip sinks less than a millimetre into the part.
  double solref_timeconst = 0.004;
  double solref_dampratio = 1.0;
  /// Contact solimp (dmin, dmax, width).
  double solimp_dmin = 0.95;
  double solimp_dmax = 0.99;
  double solimp_width = 0.001;
  /// Contact margin of the pads (0: contacts only on penetration).
  double margin = 0.0;
};

/// Optional shake of the hand while holding the part above the bin (a test of the grasp):
/// a horizontal sinusoid along the closing direction n. Off when amplitude = 0.
struct ShakeDef {
  double amplitude = 0.0;  ///< m, peak displacement; 0 disables the shake.
  double frequency = 2.0;  ///< Hz.
  int cycles = 2;          ///< full periods.
};

/// The gripper and the pick execution. Defaults from issue 6.
struct GripperDef {
  // --- Fingers (the planner's grasper) ---
  /// L: length of a finger's contact edge, along u.
  double finger_length = 0.03;
  /// Finger thickness behind the contact face, along n.
  double finger_thickness = 0.01;
  /// Finger depth: vertical extent of the finger below the palm.
  double finger_depth = 0.06;
  /// Largest distance between the two contact faces.
  double max_opening = 0.12;
  /// Force each finger presses with when closed on a part (actuator force limit).
  double grip_force = 60.0;
  /// Closing (and opening) speed of each finger's set point.
  double closing_speed = 0.03;
  /// Coulomb friction of the pads. MuJoCo combines pad and part friction by the maximum.
  double pad_friction = 0.8;
  /// Mass of each finger and of the hand (palm).
  double finger_mass = 0.2;
  double hand_mass = 0.5;
  /// Position gain of the finger actuators (N/m); the force saturates at grip_force.
  double finger_stiffness = 5000.0;
  /// Reflected inertia of each finger's drive (MuJoCo joint armature, kg): a geared
  /// finger drive is much heavier along its slide than the finger itself. It also makes
  /// the pad contacts and the closed stop stiff (MuJoCo scales constraint stiffness with
  /// the effective mass).
  double finger_armature = 1.0;
  /// Viscous damping of the finger slide joints (N s/m); 2.2.2 has no actuator kv.
  double finger_damping = 150.0;
  /// Pad contact physics.
  PadPhysicsDef pad;

  // --- Motion ---
  /// Hand speed while descending to the grasp depth (guarded move).
  double descent_speed = 0.1;
  /// Hand speed over the first guarded_height of the lift (then transport_speed).
  double lift_speed = 0.1;
  /// Hand speed of the free moves (approach, transport, retreat).
  double transport_speed = 0.5;
  /// Peak acceleration of every hand move (minimum-jerk profiles).
  double hand_acceleration = 2.0;
  /// Fingertips go to the part's measured top minus this depth (limited by the heights
  /// measured where the fingers land).
  double insertion_depth = 0.015;
  /// The last part of the descent, from this height above the part's measured top, is
  /// made at descent_speed, and the first part of the lift at lift_speed; beyond it the
  /// hand moves at transport_speed.
  double guarded_height = 0.05;
  /// After the slow first guarded_height of the lift, compare the wrist's torque about the
  /// fingers' edges with what the pads can hold (sim/pick/hold_check.h) and put back a
  /// part they cannot (when another part can still be tried).
  bool hold_check = true;
  /// At the end of that slow lift, measure again the part's top next to the search's
  /// origin with the laser and put back a part that did not rise with the hand
  /// (sim/pick/lift_check.h; when another part can still be tried).
  bool lift_check = true;
  /// Looks the lift check may take: 2 lets a reading whose probes rose only part of the
  /// way (a part pivoting on the pile) be taken again one guarded_height higher; 1 decides
  /// on the first reading.
  int lift_check_looks = 2;
  /// Fingertips stay this much above the heights measured in the landing zones.
  double landing_clearance = 0.003;
  /// Extra opening on each side beyond the planned aperture before descending.
  double approach_margin = 0.01;
  /// After the lift the fingertips are this high above the bin rim (and during transport).
  double lift_height = 0.25;
  /// Time the part is held still above the bin after the lift.
  double hold_time = 0.5;
  /// Optional shake after the hold.
  ShakeDef shake;
  /// Time allowed for closing before it is declared done (fingers stalled or at the stop).
  double close_timeout = 2.0;
  /// Time the placed part is left to come to rest on the table.
  double settle_time = 0.5;
  /// Longest extra settling time if the part still moves after settle_time.
  double max_extra_settle_time = 1.5;
  /// Hand park position (fingertip centre) before and after the pick, world frame: above
  /// the table, out of the sensor's view of the bin.
  Eigen::Vector3d park_position = Eigen::Vector3d(0.7, 0.0, 1.0);

  // --- Table beside the bin ---
  /// Centre of the table top in xy, world frame.
  Eigen::Vector2d table_center = Eigen::Vector2d(0.7, 0.0);
  /// Table top size in x and y.
  Eigen::Vector2d table_size = Eigen::Vector2d(0.4, 0.4);
  /// Height of the table top above the floor.
  double table_height = 0.3;
  /// The part is lowered until it touches the table (or the fingertips reach the table
  /// top plus this clearance), then released.
  double place_clearance = 0.005;
  /// Speed of the final lowering onto the table.
  double place_speed = 0.05;
};

/// The planner's grasper for this gripper: finger length, thickness, maximum opening and
/// pad friction (MuJoCo's friction for a pad-part contact is the larger of the two, so
/// the pad's; the planner widens only its orientation tolerance with it).
core::Grasper ToGrasper(const GripperDef& def);

/// Parses the `gripper` section of a scenario. `j` must be an object; every key is
/// optional (default above); unknown keys, wrong types, non-finite numbers and values out
/// of range throw core::InputError "<file>: <json_path>.<key>: <what>, got <value>".
GripperDef ParseGripperDef(const nlohmann::json& j, const std::string& file,
                           const std::string& json_path);

/// The definition as JSON (every key, so a run records the gripper it used). Round-trips
/// through ParseGripperDef.
nlohmann::json GripperDefToJson(const GripperDef& def);

}  // namespace binpick::sim
