#include "sim/pick/gripper_model.h"

#include <algorithm>
#include <cstdio>
#include <sstream>
#include <stdexcept>

#include "core/checks.h"
#include "core/errors.h"

namespace binpick::sim {
namespace {

// 17 significant digits, so that the MJCF reproduces the definition (text pinned by
// recorded scenes).
std::string Num(double x) { return core::FormatNumber(x, 17); }

std::string Vec(std::initializer_list<double> values) {
  std::string s;
  for (double v : values) s += (s.empty() ? "" : " ") + Num(v);
  return s;
}

// Extra closing travel beyond fully closed, so that closed fingers still press.
constexpr double kClosingOvertravel = 0.03;

}  // namespace

Eigen::Vector2d PalmHalfExtents(const GripperDef& def) {
  return Eigen::Vector2d(0.5 * def.finger_length + 0.005,
                         0.5 * def.max_opening + def.finger_thickness);
}

GripperMjcf BuildGripperMjcf(const GripperDef& def) {
  const double half_open = 0.5 * def.max_opening;
  const double t = def.finger_thickness;
  const double depth = def.finger_depth;
  const double kp = def.finger_stiffness;
  const Eigen::Vector3d& park = def.park_position;
  const PadPhysicsDef& pad = def.pad;
  constexpr double kPalmHalfHeight = 0.01;

  std::ostringstream body;
  // Mocap body: the commanded pose of the tool centre point.
  body << "<body name=\"gripper_mocap\" mocap=\"true\" pos=\""
       << Vec({park.x(), park.y(), park.z()}) << "\"/>\n";
  // Hand: free body held by the weld; the palm above the fingers.
  body << "<body name=\"gripper_hand\" pos=\"" << Vec({park.x(), park.y(), park.z()}) << "\">\n"
       << "  <freejoint name=\"gripper_hand_free\"/>\n"
       << "  <geom name=\"gripper_palm\" type=\"box\" group=\"" << kGripperGeomGroup << "\" size=\""
       << Vec({PalmHalfExtents(def).x(), PalmHalfExtents(def).y(), kPalmHalfHeight}) << "\" pos=\""
       << Vec({0.0, 0.0, depth + kPalmHalfHeight}) << "\" mass=\"" << Num(def.hand_mass)
       << "\" rgba=\"0.3 0.3 0.35 1\"/>\n";
  // Fingers: slide joints with q = half-opening (ref = fully open), pads as boxes. The
  // pads' priority makes a pad-part contact use the pad's parameters (gripper_def.h).
  for (int i = 0; i < 2; ++i) {
    const double side = i == 0 ? -1.0 : 1.0;  // finger 1 on the -y side.
    const std::string name = "gripper_finger" + std::to_string(i + 1);
    body << "  <body name=\"" << name << "\" pos=\"" << Vec({0.0, side * half_open, 0.0}) << "\">\n"
         << "    <joint name=\"" << name << "_slide\" type=\"slide\" axis=\""
         << Vec({0.0, side, 0.0}) << "\" ref=\"" << Num(half_open) << "\" limited=\"true\" range=\""
         << Vec({0.0, half_open}) << "\" damping=\"" << Num(def.finger_damping) << "\" armature=\""
         << Num(def.finger_armature) << "\"/>\n"
         << "    <geom name=\"" << name << "_pad\" type=\"box\" group=\"" << kGripperGeomGroup
         << "\" priority=\"1\" size=\"" << Vec({0.5 * def.finger_length, 0.5 * t, 0.5 * depth})
         << "\" pos=\"" << Vec({0.0, side * 0.5 * t, 0.5 * depth}) << "\" mass=\""
         << Num(def.finger_mass) << "\" condim=\"" << pad.condim << "\" friction=\""
         << Vec({def.pad_friction, pad.torsional_friction, pad.rolling_friction}) << "\" solref=\""
         << Vec({pad.solref_timeconst, pad.solref_dampratio}) << "\" solimp=\""
         << Vec({pad.solimp_dmin, pad.solimp_dmax, pad.solimp_width}) << "\" margin=\""
         << Num(pad.margin) << "\" rgba=\"0.8 0.5 0.2 1\"/>\n"
         << "  </body>\n";
  }
  body << "</body>\n";
  // Table beside the bin: a static box whose top is at table_height.
  const double table_half_height = 0.5 * std::max(def.table_height, 0.02);
  body << "<geom name=\"table_top\" type=\"box\" group=\"" << kTableGeomGroup << "\" size=\""
       << Vec({0.5 * def.table_size.x(), 0.5 * def.table_size.y(), table_half_height})
       << "\" pos=\""
       << Vec({def.table_center.x(), def.table_center.y(), def.table_height - table_half_height})
       << "\" rgba=\"0.55 0.45 0.35 1\"/>\n";

  std::ostringstream actuator;
  // force = kp (max_opening/2 - c - q): a position servo on the half-opening, capped.
  for (int i = 0; i < 2; ++i) {
    const std::string name = "gripper_finger" + std::to_string(i + 1);
    actuator << "<general name=\"" << name << "_act\" joint=\"" << name
             << "_slide\" ctrllimited=\"true\" ctrlrange=\""
             << Vec({0.0, half_open + kClosingOvertravel})
             << "\" forcelimited=\"true\" forcerange=\"" << Vec({-def.grip_force, def.grip_force})
             << "\" gaintype=\"fixed\" gainprm=\"" << Num(-kp)
             << "\" biastype=\"affine\" biasprm=\"" << Vec({kp * half_open, -kp, 0.0}) << "\"/>\n";
  }

  GripperMjcf out;
  out.worldbody = body.str();
  out.actuator = actuator.str();
  out.equality =
      "<weld name=\"gripper_weld\" body1=\"gripper_mocap\" body2=\"gripper_hand\" "
      "solref=\"0.01 1\"/>\n";
  out.contact = "<exclude body1=\"gripper_finger1\" body2=\"gripper_finger2\"/>\n";
  return out;
}

std::string InsertGripperMjcf(const std::string& mjcf, const GripperMjcf& gripper) {
  std::string xml = mjcf;
  const auto insert = [&xml](const std::string& section, const std::string& text) {
    const std::string close = "</" + section + ">";
    const size_t at = xml.rfind(close);
    if (at != std::string::npos) {
      xml.insert(at, text);
      return;
    }
    // A self-closing or missing section: add one before </mujoco>.
    const size_t end = xml.rfind("</mujoco>");
    core::ThrowUnless(end != std::string::npos, "gripper MJCF: the scene has no </mujoco>");
    xml.insert(end, "<" + section + ">\n" + text + close + "\n");
  };
  core::ThrowUnless(xml.find("<worldbody") != std::string::npos,
                    "gripper MJCF: the scene has no <worldbody>");
  insert("worldbody", gripper.worldbody);
  insert("actuator", gripper.actuator);
  insert("equality", gripper.equality);
  insert("contact", gripper.contact);
  return xml;
}

GripperIds FindGripperIds(const mjModel& model) {
  const auto id = [&model](mjtObj type, const char* name) {
    const int i = mj_name2id(&model, type, name);
    if (i < 0) throw std::runtime_error(std::string("gripper model: no element named ") + name);
    return i;
  };
  GripperIds ids;
  const int mocap_body = id(mjOBJ_BODY, "gripper_mocap");
  ids.mocap = model.body_mocapid[mocap_body];
  if (ids.mocap < 0) throw std::runtime_error("gripper model: gripper_mocap is not a mocap body");
  ids.hand_body = id(mjOBJ_BODY, "gripper_hand");
  const int hand_joint = id(mjOBJ_JOINT, "gripper_hand_free");
  ids.hand_qpos = model.jnt_qposadr[hand_joint];
  ids.hand_dof = model.jnt_dofadr[hand_joint];
  ids.palm_geom = id(mjOBJ_GEOM, "gripper_palm");
  for (int i = 0; i < 2; ++i) {
    const std::string name = "gripper_finger" + std::to_string(i + 1);
    ids.finger_body[i] = id(mjOBJ_BODY, name.c_str());
    const int joint = id(mjOBJ_JOINT, (name + "_slide").c_str());
    ids.finger_qpos[i] = model.jnt_qposadr[joint];
    ids.finger_dof[i] = model.jnt_dofadr[joint];
    ids.finger_geom[i] = id(mjOBJ_GEOM, (name + "_pad").c_str());
    ids.actuator[i] = id(mjOBJ_ACTUATOR, (name + "_act").c_str());
  }
  ids.table_geom = id(mjOBJ_GEOM, "table_top");
  return ids;
}

}  // namespace binpick::sim
