// The step driver of a pick (internal to sim/pick/execution*.cc): it moves the commanded
// hand pose and the finger set points, steps MuJoCo and watches every step for
// instability. Header-only so that Step and MoveHand inline into the phases' loops as
// they did when everything lived in one file.
#pragma once

#include <mujoco/mujoco.h>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <functional>
#include <string>
#include <vector>

#include "core/checks.h"
#include "sim/pick/execution.h"
#include "sim/pick/hand_sensing.h"

namespace binpick::sim::pick_internal {

// Instability thresholds: far beyond anything a bin-picking cell does (hand moves at
// < 1 m/s, parts fall a few decimetres), far below what a diverging solver produces.
constexpr double kMaxSpeed = kMaxPhysicalSpeed;  // any qvel entry, m/s or rad/s.
constexpr double kMaxAcceleration = 1.0e5;       // any qacc entry, m/s^2 or rad/s^2.
// Hand rotation limits (yaw), rad/s and rad/s^2.
constexpr double kMaxYawRate = 2.0;
constexpr double kMaxYawAcceleration = 10.0;
// A finger "touches" when its contacts with non-gripper bodies push with this much, N.
constexpr double kTouchForce = 0.5;
// After both fingers touch, the set point runs this far (in units of grip/kp) past the
// contact, over kGripRampTime: the actuator then sits at its force limit.
constexpr double kGripOvershoot = 1.5;
constexpr double kGripRampTime = 0.2;
constexpr double kGripSettleTime = 0.2;
// Parts at rest on the table: during kRestWindow, the centre of mass stayed within
// kRestSpeed x kRestWindow of where it was at the window's start and the part within
// kRestAngularSpeed x kRestWindow of its orientation (2 mm and 1.1 degrees).
// A window, as for the pile's stillness (sim/pile.h): a part lying still jitters under
// the soft contacts, its instantaneous speed flickering above these for a step or two.
constexpr double kRestSpeed = 0.01;        // m/s.
constexpr double kRestAngularSpeed = 0.1;  // rad/s.
constexpr double kRestWindow = 0.2;        // s.
// Hand retreat after releasing, m.
constexpr double kRetreat = 0.1;
// Slack below the fingertips assumed for a held part's lowest point when placing, m.
constexpr double kHangSlack = 0.02;

inline double WrapPi(double a) {
  a = std::fmod(a + core::kPi, 2.0 * core::kPi);
  if (a < 0.0) a += 2.0 * core::kPi;
  return a - core::kPi;
}

// Minimum-jerk profile s(tau), tau in [0, 1].
inline double MinJerk(double tau) {
  tau = std::clamp(tau, 0.0, 1.0);
  return tau * tau * tau * (10.0 + tau * (-15.0 + 6.0 * tau));
}

inline double RotationDegrees(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b) {
  const double w = std::min(1.0, std::abs((a.conjugate() * b).w()));
  return 2.0 * std::acos(w) * 180.0 / core::kPi;
}

enum class MoveEnd { kDone, kStopped, kFailed };

// Drives the hand and fingers step by step and watches the simulation.
class PickRunner {
 public:
  PickRunner(const mjModel& m, mjData* d, const GripperIds& ids, const GripperDef& def,
             const PickRequest& req)
      : m_(m), d_(d), ids_(ids), def_(def), req_(req) {
    for (int i = 0; i < mjNWARNING; ++i) warnings0_[i] = d_->warning[i].number;
    cmd_pos_ = Eigen::Vector3d(d_->mocap_pos + 3 * ids_.mocap);
    const mjtNum* q = d_->mocap_quat + 4 * ids_.mocap;
    cmd_yaw_ = 2.0 * std::atan2(q[3], q[0]);
    closing_ = closing_target_ = d_->ctrl[ids_.actuator[0]];
    is_part_.assign(static_cast<size_t>(m_.nbody), false);
    for (int b : req_.part_bodies) is_part_[static_cast<size_t>(b)] = true;
  }

  bool failed() const { return !failure_.empty(); }
  const std::string& failure() const { return failure_; }
  double dt() const { return m_.opt.timestep; }
  long steps() const { return steps_; }
  double cmd_yaw() const { return cmd_yaw_; }
  const Eigen::Vector3d& cmd_pos() const { return cmd_pos_; }
  double closing() const { return closing_; }

  // Finger set point: ramp the closing command c towards `target` at `rate` (m/s).
  void SetClosing(double target, double rate) {
    closing_target_ = std::clamp(target, 0.0, MaxClosing());
    closing_rate_ = rate;
  }
  bool ClosingReached() const { return closing_ == closing_target_; }
  double MaxClosing() const { return m_.actuator_ctrlrange[2 * ids_.actuator[0] + 1]; }

  // One simulation step with the current commands; false once the simulation failed.
  bool Step() {
    if (failed()) return false;
    const double step = closing_rate_ * dt();
    closing_ += std::clamp(closing_target_ - closing_, -step, step);
    for (int i = 0; i < 2; ++i) d_->ctrl[ids_.actuator[i]] = closing_;
    WriteMocap();
    mj_step(&m_, d_);
    if (req_.sleep != nullptr) req_.sleep->AfterStep(d_);
    if (req_.step_observer != nullptr) req_.step_observer->OnStep(m_, *d_);
    ++steps_;
    Check();
    return !failed();
  }

  // Steps for `duration` seconds (or until `stop` returns true).
  MoveEnd Idle(double duration, const std::function<bool()>& stop = {}) {
    const long n = std::lround(duration / dt());
    for (long i = 0; i < n; ++i) {
      if (!Step()) return MoveEnd::kFailed;
      if (stop && stop()) return MoveEnd::kStopped;
    }
    return MoveEnd::kDone;
  }

  // Minimum-jerk move of the commanded tool pose to (target, yaw); `guard` is checked
  // after every step and stops the hand where it is.
  MoveEnd MoveHand(const Eigen::Vector3d& target, double yaw, double speed,
                   const std::function<bool()>& guard = {}) {
    const Eigen::Vector3d p0 = cmd_pos_;
    const double yaw0 = cmd_yaw_;
    const double dist = (target - p0).norm();
    const double dyaw = yaw - yaw0;
    const double acc = def_.hand_acceleration;
    const double duration = std::max(
        {1.875 * dist / speed, std::sqrt(5.7735 * dist / acc), 1.875 * std::abs(dyaw) / kMaxYawRate,
         std::sqrt(5.7735 * std::abs(dyaw) / kMaxYawAcceleration), dt()});
    const long n = std::max(1L, std::lround(std::ceil(duration / dt())));
    for (long i = 1; i <= n; ++i) {
      const double s = MinJerk(static_cast<double>(i) / static_cast<double>(n));
      cmd_pos_ = p0 + s * (target - p0);
      cmd_yaw_ = yaw0 + s * dyaw;
      if (!Step()) return MoveEnd::kFailed;
      if (guard && guard()) {
        cmd_pos_ = HandPosition();
        return MoveEnd::kStopped;
      }
    }
    return MoveEnd::kDone;
  }

  // Shake along the hand's y axis around the commanded pose.
  MoveEnd Shake(const ShakeDef& shake) {
    if (shake.amplitude <= 0.0 || shake.cycles <= 0) return MoveEnd::kDone;
    const Eigen::Vector3d center = cmd_pos_;
    const Eigen::Vector3d axis(-std::sin(cmd_yaw_), std::cos(cmd_yaw_), 0.0);
    const double period = 1.0 / shake.frequency;
    const double duration = shake.cycles * period;
    const long n = std::lround(duration / dt());
    for (long i = 1; i <= n; ++i) {
      const double t = static_cast<double>(i) * dt();
      // Amplitude ramps over the first and last half period (no velocity jumps).
      const double envelope = std::min({1.0, 2.0 * t / period, 2.0 * (duration - t) / period});
      cmd_pos_ = center + axis * (shake.amplitude * std::max(0.0, envelope) *
                                  std::sin(2.0 * core::kPi * t / period));
      if (!Step()) return MoveEnd::kFailed;
    }
    cmd_pos_ = center;
    return MoveEnd::kDone;
  }

  Eigen::Vector3d HandPosition() const { return Eigen::Vector3d(d_->xpos + 3 * ids_.hand_body); }
  Eigen::Quaterniond HandOrientation() const {
    const mjtNum* q = d_->xquat + 4 * ids_.hand_body;
    return Eigen::Quaterniond(q[0], q[1], q[2], q[3]);
  }
  Eigen::Vector3d BodyPosition(int b) const { return Eigen::Vector3d(d_->xpos + 3 * b); }
  Eigen::Vector3d BodyCom(int b) const { return Eigen::Vector3d(d_->xipos + 3 * b); }
  Eigen::Quaterniond BodyOrientation(int b) const {
    const mjtNum* q = d_->xquat + 4 * b;
    return Eigen::Quaterniond(q[0], q[1], q[2], q[3]);
  }
  double Opening() const { return d_->qpos[ids_.finger_qpos[0]] + d_->qpos[ids_.finger_qpos[1]]; }

  bool IsPart(int body) const { return is_part_[static_cast<size_t>(body)]; }

  // Calls f(contact, gripper_is_geom1, force) for every contact between the gripper and
  // anything else; force is mj_contactForce's (normal first, in the contact frame).
  template <typename F>
  void ForEachGripperContactForce(F f) const {
    for (int i = 0; i < d_->ncon; ++i) {
      const mjContact& c = d_->contact[i];
      const bool g1 = ids_.IsGripperBody(m_.geom_bodyid[c.geom1]);
      if (g1 == ids_.IsGripperBody(m_.geom_bodyid[c.geom2])) continue;
      mjtNum force[6];
      mj_contactForce(&m_, d_, i, force);
      f(c, g1, force);
    }
  }

  // Calls f(gripper_geom, other_body, other_geom, normal_force) for every contact between
  // the gripper and anything else.
  template <typename F>
  void ForEachGripperContact(F f) const {
    ForEachGripperContactForce([&](const mjContact& c, bool g1, const mjtNum* force) {
      const int mine = g1 ? c.geom1 : c.geom2, other = g1 ? c.geom2 : c.geom1;
      f(mine, m_.geom_bodyid[other], other, force[0]);
    });
  }

  // What the hand senses now: fingertips, opening, per-finger and palm contact forces and
  // heights, the wrist's force and torque (about the TCP, midway between the fingertips);
  // never which body a contact is with.
  HandSensing SenseHand() const {
    HandSensing hand;
    const Eigen::Quaterniond q = HandOrientation();
    const Eigen::Vector3d tcp = HandPosition();
    for (int f = 0; f < 2; ++f) {
      const double y = f == 0 ? -d_->qpos[ids_.finger_qpos[0]] : d_->qpos[ids_.finger_qpos[1]];
      const Eigen::Vector3d tip = tcp + q * Eigen::Vector3d(0.0, y, 0.0);
      hand.fingertip_W[static_cast<size_t>(f)] = {tip.x(), tip.y(), tip.z()};
    }
    hand.opening = Opening();
    Eigen::Vector3d wrist = Eigen::Vector3d::Zero(), torque = Eigen::Vector3d::Zero();
    ForEachGripperContactForce([&](const mjContact& c, bool g1, const mjtNum* force) {
      const int body = m_.geom_bodyid[g1 ? c.geom1 : c.geom2];
      ContactSensing& sensed = body == ids_.finger_body[0]   ? hand.fingers[0]
                               : body == ids_.finger_body[1] ? hand.fingers[1]
                                                             : hand.palm;
      Touch(c.pos[2], force[0], &sensed);
      // The contact frame's rows are its axes, the normal first, from geom1 to geom2.
      Eigen::Vector3d f_W = Eigen::Vector3d::Zero();
      for (int k = 0; k < 3; ++k) {
        f_W += force[k] * Eigen::Vector3d(c.frame[3 * k], c.frame[3 * k + 1], c.frame[3 * k + 2]);
      }
      const Eigen::Vector3d on_hand = g1 ? Eigen::Vector3d(-f_W) : f_W;
      wrist += on_hand;
      torque += (Eigen::Vector3d(c.pos[0], c.pos[1], c.pos[2]) - tcp).cross(on_hand);
    });
    hand.wrist_force = wrist.norm();
    hand.wrist_torque = {torque.x(), torque.y(), torque.z()};
    return hand;
  }

  // Ground truth, for the record only: the body at the highest pushing contact of the
  // gripper (-1: none).
  int BodyAtHighestContact() const {
    int best = -1;
    double best_z = 0.0;
    ForEachGripperContactForce([&](const mjContact& c, bool g1, const mjtNum* force) {
      if (force[0] > 0.0 && (best < 0 || c.pos[2] > best_z)) {
        best = m_.geom_bodyid[g1 ? c.geom2 : c.geom1];
        best_z = c.pos[2];
      }
    });
    return best;
  }

  // True when finger i (any of its pad tiles) presses on a non-gripper body (any body if
  // `body` < 0).
  bool FingerTouches(int finger, int body = -1) const {
    double force = 0.0;
    ForEachGripperContact([&](int geom, int other, int, double fn) {
      if (m_.geom_bodyid[geom] == ids_.finger_body[finger] && (body < 0 || other == body)) {
        force += fn;
      }
    });
    return force > kTouchForce;
  }

  // True when any contact touches the table geom and a body satisfying `pred`.
  template <typename Pred>
  bool TableTouchedBy(Pred pred) const {
    for (int i = 0; i < d_->ncon; ++i) {
      const mjContact& c = d_->contact[i];
      if (c.geom1 == ids_.table_geom && pred(m_.geom_bodyid[c.geom2])) return true;
      if (c.geom2 == ids_.table_geom && pred(m_.geom_bodyid[c.geom1])) return true;
    }
    return false;
  }

 private:
  // Adds a contact at height z pushing with normal force fn (N) to `sensed`.
  static void Touch(double z, double fn, ContactSensing* sensed) {
    if (!(fn > 0.0)) return;  // a contact within the margin that does not push: not felt.
    const bool first = !(sensed->force > 0.0);
    sensed->force += fn;
    sensed->high_z = first ? z : std::max(sensed->high_z, z);
    sensed->low_z = first ? z : std::min(sensed->low_z, z);
  }

  void WriteMocap() {
    for (int k = 0; k < 3; ++k) d_->mocap_pos[3 * ids_.mocap + k] = cmd_pos_[k];
    mjtNum* q = d_->mocap_quat + 4 * ids_.mocap;
    q[0] = std::cos(0.5 * cmd_yaw_);
    q[1] = 0.0;
    q[2] = 0.0;
    q[3] = std::sin(0.5 * cmd_yaw_);
  }

  // Instability: any new MuJoCo warning, NaN, huge velocity or acceleration. (Deep
  // penetrations are not a criterion: a part dropped from the lift height legitimately
  // sinks centimetres into MuJoCo's soft floor contact for a moment.)
  void Check() {
    static const char* const kWarningNames[mjNWARNING] = {"inertia",
                                                          "contact buffer full",
                                                          "constraint buffer full",
                                                          "visual geom buffer full",
                                                          "bad qpos",
                                                          "bad qvel",
                                                          "bad qacc",
                                                          "bad ctrl"};
    for (int i = 0; i < mjNWARNING; ++i) {
      if (d_->warning[i].number > warnings0_[i]) {
        Fail(std::string("MuJoCo warning: ") + kWarningNames[i]);
        return;
      }
    }
    for (int i = 0; i < m_.nq; ++i) {
      if (!std::isfinite(d_->qpos[i])) return Fail("non-finite qpos");
    }
    for (int i = 0; i < m_.nv; ++i) {
      if (!std::isfinite(d_->qvel[i]) || !std::isfinite(d_->qacc[i])) {
        return Fail("non-finite qvel or qacc");
      }
      if (std::abs(d_->qvel[i]) > kMaxSpeed) {
        return Fail("velocity " + std::to_string(d_->qvel[i]) + " at dof " + std::to_string(i));
      }
      if (std::abs(d_->qacc[i]) > kMaxAcceleration) {
        return Fail("acceleration " + std::to_string(d_->qacc[i]) + " at dof " + std::to_string(i));
      }
    }
  }
  void Fail(const std::string& why) {
    failure_ = why + " at t = " + std::to_string(d_->time) + " s";
  }

  const mjModel& m_;
  mjData* d_;
  const GripperIds& ids_;
  const GripperDef& def_;
  const PickRequest& req_;
  int warnings0_[mjNWARNING] = {};
  std::vector<bool> is_part_;
  Eigen::Vector3d cmd_pos_;
  double cmd_yaw_ = 0.0;
  double closing_ = 0.0;
  double closing_target_ = 0.0;
  double closing_rate_ = 0.0;
  long steps_ = 0;
  std::string failure_;
};

}  // namespace binpick::sim::pick_internal
