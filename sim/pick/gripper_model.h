// MJCF of the two-finger parallel gripper and of the table beside the bin, built from a
// GripperDef, as fragments to splice into a scene's MJCF; and the ids of its elements in a
// compiled model.
//
// The hand is a free body welded to a mocap body (the commanded pose); the fingers slide
// on joints of the hand along its y axis, each driven by a force-limited position
// actuator (the force limit is the grip force). MuJoCo 2.2.2 has no actuator kv, so the
// slide joints are damped instead.
//
// Hand frame H (the tool centre point): origin midway between the two fingertips, x along
// the fingers' contact edges (the planner's u), y along the closing direction of finger 1
// (the planner's n), z up. Finger 1's contact face is at y = -q1, finger 2's at y = +q2,
// where q1, q2 are the slide joint values (half-openings); the opening is q1 + q2.
// The fingers hang below the palm: fingertips at z = 0, palm bottom at z = finger_depth.
//
// Actuator control c (both fingers): the closing of the set point from fully open,
// target half-opening = max_opening / 2 - c; c = 0 (MuJoCo's initial ctrl) keeps the
// fingers open; c may exceed max_opening / 2 so that closed fingers press at the limit.
//
// Names: bodies "gripper_mocap", "gripper_hand", "gripper_finger1", "gripper_finger2";
// joints "gripper_hand_free", "gripper_finger1_slide", "gripper_finger2_slide"; geoms
// "gripper_palm", "gripper_finger1_pad", "gripper_finger2_pad" (group kGripperGeomGroup,
// invisible to the sensor's default groups; MuJoCo priority 1); actuators "gripper_finger1_act",
// "gripper_finger2_act"; equality "gripper_weld"; the table geom "table_top" (a static
// world geom, group kTableGeomGroup).
#pragma once

#include <mujoco/mujoco.h>

#include <Eigen/Core>
#include <array>
#include <string>

#include "sim/pick/gripper_def.h"

namespace binpick::sim {

inline constexpr int kGripperGeomGroup = 3;
inline constexpr int kTableGeomGroup = 1;

/// MJCF fragments, each to be inserted verbatim inside the element named.
struct GripperMjcf {
  std::string worldbody;  ///< inside <worldbody>: mocap body, hand with fingers, table.
  std::string actuator;   ///< inside <actuator>.
  std::string equality;   ///< inside <equality>.
  std::string contact;    ///< inside <contact>.
};

/// The gripper (at def.park_position, fingers open, hand frame aligned with the world)
/// and the table. Requires a model compiled with angles in radians or degrees alike (no
/// angles are written) and works with `<compiler autolimits>` true or false.
GripperMjcf BuildGripperMjcf(const GripperDef& def);

/// Half-extents of the palm along (u, n) of the grasp: it spans the fingers at full
/// opening, so it is the hand's widest footprint (it sits finger_depth above the tips).
Eigen::Vector2d PalmHalfExtents(const GripperDef& def);

/// Inserts the fragments into a complete MJCF document: each before the closing tag of
/// its section, adding the section before </mujoco> when the document has none. Throws
/// core::InputError if the document has no <worldbody> or no </mujoco>.
std::string InsertGripperMjcf(const std::string& mjcf, const GripperMjcf& gripper);

/// Ids of the gripper's elements in a compiled model.
struct GripperIds {
  int mocap = -1;  ///< index into mjData::mocap_pos / mocap_quat.
  int hand_body = -1;
  int hand_qpos = -1;  ///< first of the hand's 7 free-joint qpos.
  int hand_dof = -1;   ///< first of its 6 dofs.
  std::array<int, 2> finger_body{{-1, -1}};
  std::array<int, 2> finger_qpos{{-1, -1}};
  std::array<int, 2> finger_dof{{-1, -1}};
  std::array<int, 2> finger_geom{{-1, -1}};
  std::array<int, 2> actuator{{-1, -1}};
  int palm_geom = -1;
  int table_geom = -1;

  /// True for the hand and the finger bodies.
  bool IsGripperBody(int body) const {
    return body == hand_body || body == finger_body[0] || body == finger_body[1];
  }
};

/// Looks up every gripper element by name. Throws std::runtime_error naming the first
/// missing element (the model was not built with BuildGripperMjcf).
GripperIds FindGripperIds(const mjModel& model);

}  // namespace binpick::sim
