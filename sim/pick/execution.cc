#include "sim/pick/execution.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <functional>
#include <stdexcept>

namespace binpick::sim {
namespace {

// A part body named by its index in request.part_bodies (the scene's part number, as the
// records name parts), or "body N" for another body.
std::string PartIndexName(const PickRequest& request, int body) {
  const auto it = std::find(request.part_bodies.begin(), request.part_bodies.end(), body);
  if (it == request.part_bodies.end()) return "body " + std::to_string(body);
  return std::to_string(it - request.part_bodies.begin());
}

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

constexpr double kPi = 3.14159265358979323846;

double WrapPi(double a) {
  a = std::fmod(a + kPi, 2.0 * kPi);
  if (a < 0.0) a += 2.0 * kPi;
  return a - kPi;
}

// Minimum-jerk profile s(tau), tau in [0, 1].
double MinJerk(double tau) {
  tau = std::clamp(tau, 0.0, 1.0);
  return tau * tau * tau * (10.0 + tau * (-15.0 + 6.0 * tau));
}

double RotationDegrees(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b) {
  const double w = std::min(1.0, std::abs((a.conjugate() * b).w()));
  return 2.0 * std::acos(w) * 180.0 / kPi;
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
                                  std::sin(2.0 * kPi * t / period));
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

  // Calls f(gripper_geom, other_body, other_geom, normal_force) for every contact between
  // the gripper and anything else.
  template <typename F>
  void ForEachGripperContact(F f) const {
    for (int i = 0; i < d_->ncon; ++i) {
      const mjContact& c = d_->contact[i];
      const int b1 = m_.geom_bodyid[c.geom1];
      const int b2 = m_.geom_bodyid[c.geom2];
      const bool g1 = ids_.IsGripperBody(b1);
      const bool g2 = ids_.IsGripperBody(b2);
      if (g1 == g2) continue;
      mjtNum force[6];
      mj_contactForce(&m_, d_, i, force);
      if (g1) {
        f(c.geom1, b2, c.geom2, force[0]);
      } else {
        f(c.geom2, b1, c.geom1, force[0]);
      }
    }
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

}  // namespace

double GripCheckTolerance(double aperture) {
  return std::max(kGripCheckMinTolerance, kGripCheckRelativeTolerance * aperture);
}

double DescentTipHeight(const GripperDef& def, double part_top_z, double landing_max_z) {
  return std::max(part_top_z - def.insertion_depth, landing_max_z + def.landing_clearance);
}

std::vector<Eigen::Vector2d> LandingZone::SamplePoints() const {
  const Eigen::Vector2d u(std::cos(theta), std::sin(theta));
  const Eigen::Vector2d n(-std::sin(theta), std::cos(theta));
  // An even grid over the rectangle, corners included, no wider apart than `spacing`.
  const auto steps = [this](double half) {
    return std::max(1, static_cast<int>(std::ceil(2.0 * half / spacing - 1e-9)));
  };
  const int su = steps(half_size.x());
  const int sn = steps(half_size.y());
  std::vector<Eigen::Vector2d> points;
  for (int i = 0; i <= su; ++i) {
    for (int j = 0; j <= sn; ++j) {
      const double a = (2.0 * i / su - 1.0) * half_size.x();
      const double b = (2.0 * j / sn - 1.0) * half_size.y();
      points.push_back(center_W + u * a + n * b);
    }
  }
  return points;
}

std::array<LandingZone, 2> FingerLandingZones(const GripperDef& def,
                                              const Eigen::Vector2d& center_W, double theta,
                                              double aperture) {
  const double opening = std::min(aperture + 2.0 * def.approach_margin, def.max_opening);
  const Eigen::Vector2d n(-std::sin(theta), std::cos(theta));
  // Along n: from just outside the contact line (the finger sweeps through it while
  // closing) to the back of the opened finger, plus the margin.
  const double inner = 0.5 * aperture + kLandingContactGap;
  const double outer = 0.5 * opening + def.finger_thickness + kLandingMargin;
  std::array<LandingZone, 2> zones;
  for (int i = 0; i < 2; ++i) {
    const double side = i == 0 ? -1.0 : 1.0;
    zones[i].theta = theta;
    zones[i].half_size =
        Eigen::Vector2d(0.5 * def.finger_length + kLandingMargin, 0.5 * (outer - inner));
    zones[i].center_W = center_W + n * (side * 0.5 * (inner + outer));
  }
  return zones;
}

const char* PickCheckpointName(PickCheckpoint checkpoint) {
  switch (checkpoint) {
    case PickCheckpoint::kClosed:
      return "closed";
    case PickCheckpoint::kLifted:
      return "lifted";
    case PickCheckpoint::kPlaced:
      return "placed";
  }
  return "unknown";
}

PickResult ExecutePick(const mjModel& model, mjData* data, const GripperIds& ids,
                       const GripperDef& def, const PickRequest& request) {
  const auto wall_start = std::chrono::steady_clock::now();
  PickResult result;
  if (request.target_body <= 0 || request.target_body >= model.nbody) {
    throw std::invalid_argument("pick: target body " + std::to_string(request.target_body) +
                                " is not a body of the model");
  }
  for (int b : request.part_bodies) {
    if (b <= 0 || b >= model.nbody || ids.IsGripperBody(b)) {
      throw std::invalid_argument("pick: part body " + std::to_string(b) + " is not a part");
    }
  }
  if (std::find(request.part_bodies.begin(), request.part_bodies.end(), request.target_body) ==
      request.part_bodies.end()) {
    throw std::invalid_argument("pick: the target body is not among the part bodies");
  }
  if (request.sleep != nullptr && request.sleep->model() != &model) {
    throw std::invalid_argument("pick: the part sleep was built on another model");
  }
  // The model's contact bitmasks are restored however the pick ends.
  struct SleepScope {
    PartSleep* sleep;
    explicit SleepScope(PartSleep* s) : sleep(s) {
      if (sleep != nullptr) sleep->Begin();
    }
    ~SleepScope() {
      if (sleep != nullptr) sleep->End();
    }
    SleepScope(const SleepScope&) = delete;
    SleepScope& operator=(const SleepScope&) = delete;
  } sleep_scope(request.sleep);
  const auto finish = [&](PickOutcome outcome, const std::string& detail, const PickRunner* r,
                          double t0) {
    result.outcome = outcome;
    result.detail = detail;
    if (r != nullptr) {
      result.steps = r->steps();
      if (request.sleep != nullptr) result.asleep_fraction = request.sleep->AsleepFraction();
      result.sim_time = data->time - t0;
    }
    result.wall_time =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
    return result;
  };
  if (!(request.aperture > 0.0) || !(request.aperture <= def.max_opening)) {
    return finish(PickOutcome::kNoGrasp,
                  "aperture " + std::to_string(request.aperture) + " m outside (0, max_opening " +
                      std::to_string(def.max_opening) + " m]",
                  nullptr, 0.0);
  }

  const double t0 = data->time;
  mj_forward(&model, data);
  PickRunner run(model, data, ids, def, request);
  const auto failed = [&]() {
    return finish(PickOutcome::kPhysicsFailure, run.failure(), &run, t0);
  };
  const int target = request.target_body;
  const double half_max = 0.5 * def.max_opening;
  const double opening = std::min(request.aperture + 2.0 * def.approach_margin, def.max_opening);
  const double open_closing = half_max - 0.5 * opening;  // closing command of that opening.
  const double z_high = std::max(request.rim_z, def.table_height) + def.lift_height;
  const auto phase = [&](const char* name) {
    if (request.step_observer != nullptr) request.step_observer->OnPhase(name);
  };
  phase("approach");

  // 1. Approach: up, over the grasp, turned to theta (or theta + pi, whichever is nearer);
  // a contact with a part on the way is an approach collision.
  int collided = -1;
  const auto part_contact = [&]() {
    run.ForEachGripperContact([&](int, int other, int, double) {
      if (run.IsPart(other) && collided < 0) collided = other;
    });
    return collided >= 0;
  };
  const double yaw = run.cmd_yaw() + WrapPi(2.0 * (request.theta - run.cmd_yaw())) / 2.0;
  const Eigen::Vector3d above(request.center_W.x(), request.center_W.y(), z_high);
  run.SetClosing(open_closing, def.closing_speed);
  MoveEnd end = MoveEnd::kDone;
  if (run.cmd_pos().z() < z_high) {
    Eigen::Vector3d up = run.cmd_pos();
    up.z() = z_high;
    end = run.MoveHand(up, run.cmd_yaw(), def.transport_speed, part_contact);
  }
  if (end == MoveEnd::kDone) end = run.MoveHand(above, yaw, def.transport_speed, part_contact);
  while (end == MoveEnd::kDone && !run.ClosingReached()) {
    end = run.Step() ? MoveEnd::kDone : MoveEnd::kFailed;
  }
  if (end == MoveEnd::kFailed) return failed();
  if (end == MoveEnd::kStopped) {
    return finish(
        PickOutcome::kApproachCollision,
        "the gripper touched part " + PartIndexName(request, collided) + " while approaching", &run,
        t0);
  }

  // 2. Descent: fast to guarded_height above the part's top, then guarded; stop on the
  // first contact (another part: abort).
  int touched = -1;
  const auto any_contact = [&]() {
    run.ForEachGripperContact([&](int, int other, int, double) {
      if (touched < 0 || (run.IsPart(other) && other != target)) touched = other;
    });
    return touched >= 0;
  };
  const double z_guard = std::max(request.tip_z, request.part_top_z + def.guarded_height);
  if (z_guard < run.cmd_pos().z()) {
    end = run.MoveHand(Eigen::Vector3d(above.x(), above.y(), z_guard), yaw, def.transport_speed,
                       any_contact);
  }
  if (end == MoveEnd::kDone) {
    end = run.MoveHand(Eigen::Vector3d(above.x(), above.y(), request.tip_z), yaw, def.descent_speed,
                       any_contact);
  }
  if (end == MoveEnd::kFailed) return failed();
  if (end == MoveEnd::kStopped) {
    result.descent_stopped = true;
    result.descent_contact_body = touched;
    if (run.IsPart(touched) && touched != target) {
      return finish(PickOutcome::kApproachCollision,
                    "a finger landed on part " + PartIndexName(request, touched), &run, t0);
    }
  }
  if (run.Idle(0.05) == MoveEnd::kFailed) return failed();  // let the weld catch up.
  result.tip_z_reached = run.HandPosition().z();

  phase("close");
  // 3. Close: until both fingers touch, then up to the force limit, then settle.
  const Eigen::Vector3d p_target_open = run.BodyPosition(target);
  const Eigen::Quaterniond q_target_open = run.BodyOrientation(target);
  run.SetClosing(run.MaxClosing(), def.closing_speed);
  bool both = false;
  const double close_start = data->time;
  while (data->time - close_start < def.close_timeout) {
    if (!run.Step()) return failed();
    both = run.FingerTouches(0) && run.FingerTouches(1);
    if (both || run.ClosingReached()) break;
  }
  if (both) {
    const double extra = kGripOvershoot * def.grip_force / def.finger_stiffness;
    run.SetClosing(run.closing() + extra, extra / kGripRampTime);
    if (run.Idle(kGripRampTime + kGripSettleTime) == MoveEnd::kFailed) return failed();
  } else if (run.Idle(kGripSettleTime) == MoveEnd::kFailed) {
    return failed();
  }
  result.grip_opening = run.Opening();
  result.target_gripped = run.FingerTouches(0, target) && run.FingerTouches(1, target);
  result.closing_push_mm = (run.BodyPosition(target) - p_target_open).norm() * 1e3;
  result.closing_push_deg = RotationDegrees(q_target_open, run.BodyOrientation(target));
  const auto observe = [&](PickCheckpoint checkpoint) {
    if (request.on_checkpoint) request.on_checkpoint(checkpoint, *data);
  };
  observe(PickCheckpoint::kClosed);

  // Grip check (when asked for): fingers that closed far inside the planned aperture are
  // not on the planned contacts (the part is narrower at the fingertips than its outline:
  // they slid over a sloping face, or past a thin edge). Release, back off above the
  // part, and report it, so that the caller can try another grasp.
  if (request.grip_check_tolerance >= 0.0 &&
      result.grip_opening < request.aperture - request.grip_check_tolerance) {
    result.grip_check_failed = true;
    run.SetClosing(open_closing, def.closing_speed);
    while (!run.ClosingReached()) {
      if (!run.Step()) return failed();
    }
    const Eigen::Vector3d clear(above.x(), above.y(), std::max(run.cmd_pos().z(), z_guard));
    if (run.MoveHand(clear, yaw, def.lift_speed) == MoveEnd::kFailed) return failed();
    return finish(PickOutcome::kMissed,
                  "grip check: the fingers closed to " + std::to_string(result.grip_opening) +
                      " m on a grasp planned at " + std::to_string(request.aperture) +
                      " m; released",
                  &run, t0);
  }

  // Reference poses after closing, for slip and for "moved with the hand".
  const auto pose_in_hand = [&](int b) {
    PartInHand pose;
    const Eigen::Quaterniond q_WH = run.HandOrientation();
    pose.p_HP = q_WH.conjugate() * (run.BodyPosition(b) - run.HandPosition());
    pose.q_HP = q_WH.conjugate() * run.BodyOrientation(b);
    return pose;
  };
  const PartInHand close_pose = pose_in_hand(target);
  const auto checkpoint = [&]() {
    PartInHand pose = pose_in_hand(target);
    pose.slip_mm = (pose.p_HP - close_pose.p_HP).norm() * 1e3;
    pose.slip_deg = RotationDegrees(close_pose.q_HP, pose.q_HP);
    return pose;
  };
  if (run.FingerTouches(0, target) || run.FingerTouches(1, target)) result.after_close = close_pose;
  const Eigen::Vector3d hand_close = run.HandPosition();
  std::vector<Eigen::Vector3d> com_close;
  for (int b : request.part_bodies) com_close.push_back(run.BodyCom(b));
  // Parts whose displacement since closing followed the hand's (within half of it).
  const auto carried = [&]() {
    std::vector<int> bodies;
    const Eigen::Vector3d hand_move = run.HandPosition() - hand_close;
    for (size_t i = 0; i < request.part_bodies.size(); ++i) {
      const int b = request.part_bodies[i];
      const Eigen::Vector3d move = run.BodyCom(b) - com_close[i];
      if ((move - hand_move).norm() < 0.5 * hand_move.norm()) bodies.push_back(b);
    }
    return bodies;
  };
  const auto contains = [](const std::vector<int>& v, int b) {
    return std::find(v.begin(), v.end(), b) != v.end();
  };

  phase("lift");
  // 4. Lift (slowly over guarded_height, then at transport speed), hold, shake.
  const Eigen::Vector3d lift_start = run.cmd_pos();
  if (lift_start.z() + def.guarded_height < above.z() &&
      run.MoveHand(lift_start + Eigen::Vector3d(0.0, 0.0, def.guarded_height), yaw,
                   def.lift_speed) == MoveEnd::kFailed) {
    return failed();
  }
  if (run.MoveHand(above, yaw, def.transport_speed) == MoveEnd::kFailed) return failed();
  if (run.Idle(def.hold_time) == MoveEnd::kFailed) return failed();
  if (run.Shake(def.shake) == MoveEnd::kFailed) return failed();
  result.lifted_bodies = carried();
  observe(PickCheckpoint::kLifted);
  if (result.lifted_bodies.empty()) {
    return result.target_gripped
               ? finish(PickOutcome::kDroppedLift, "the gripped part was not lifted", &run, t0)
               : finish(PickOutcome::kMissed, "the fingers closed without lifting a part", &run,
                        t0);
  }
  if (!contains(result.lifted_bodies, target)) {
    return finish(PickOutcome::kWrongPart,
                  "lifted part " + PartIndexName(request, result.lifted_bodies[0]) +
                      " instead of the target part " + PartIndexName(request, target),
                  &run, t0);
  }
  result.after_lift = checkpoint();

  phase("transport");
  // 5. Transport over the table.
  const Eigen::Vector3d over_table(def.table_center.x(), def.table_center.y(), z_high);
  if (run.MoveHand(over_table, yaw, def.transport_speed) == MoveEnd::kFailed) return failed();
  result.carried_bodies = carried();
  if (contains(result.carried_bodies, target)) result.after_transport = checkpoint();

  phase("place");
  // Place: lower (guarded) until a carried part or a finger touches the table, release,
  // retreat, settle.
  const auto on_table = [&]() {
    return run.TableTouchedBy([&](int b) { return run.IsPart(b) || ids.IsGripperBody(b); });
  };
  const double hang = std::max(0.0, result.tip_z_reached - request.floor_z) + kHangSlack;
  const double z_fast = def.table_height + hang + def.guarded_height;
  end = MoveEnd::kDone;
  if (z_fast < run.cmd_pos().z()) {
    end = run.MoveHand(Eigen::Vector3d(over_table.x(), over_table.y(), z_fast), yaw,
                       def.transport_speed, on_table);
  }
  if (end == MoveEnd::kDone) {
    end = run.MoveHand(
        Eigen::Vector3d(over_table.x(), over_table.y(), def.table_height + def.place_clearance),
        yaw, def.place_speed, on_table);
  }
  if (end == MoveEnd::kFailed) return failed();
  run.SetClosing(open_closing, def.closing_speed);
  while (!run.ClosingReached()) {
    if (!run.Step()) return failed();
  }
  if (run.Idle(0.1) == MoveEnd::kFailed) return failed();
  Eigen::Vector3d retreat = run.cmd_pos();
  retreat.z() += kRetreat;
  if (run.MoveHand(retreat, yaw, def.transport_speed) == MoveEnd::kFailed) return failed();

  const auto table_parts = [&]() {
    std::vector<int> bodies;
    for (int b : request.part_bodies) {
      const Eigen::Vector3d c = run.BodyCom(b);
      if (std::abs(c.x() - def.table_center.x()) <= 0.5 * def.table_size.x() &&
          std::abs(c.y() - def.table_center.y()) <= 0.5 * def.table_size.y() &&
          c.z() > def.table_height && c.z() < def.table_height + def.table_size.norm()) {
        bodies.push_back(b);
      }
    }
    return bodies;
  };
  // Settle for settle_time, its last kRestWindow watched; then more windows (up to
  // max_extra_settle_time) until every part on the table held still over one.
  std::vector<int> still;  // table parts that held still over the last window.
  const auto watch_window = [&]() {
    const std::vector<int> bodies = table_parts();
    std::vector<Eigen::Vector3d> com0;
    std::vector<Eigen::Quaterniond> q0;
    for (int b : bodies) {
      com0.push_back(run.BodyCom(b));
      q0.push_back(run.BodyOrientation(b));
    }
    // Largest excursion from the window's first pose, over every step of the window.
    std::vector<double> moved(bodies.size(), 0.0), turned(bodies.size(), 0.0);
    const auto track = [&]() {
      for (size_t i = 0; i < bodies.size(); ++i) {
        moved[i] = std::max(moved[i], (run.BodyCom(bodies[i]) - com0[i]).norm());
        turned[i] = std::max(turned[i],
                             RotationDegrees(q0[i], run.BodyOrientation(bodies[i])) * kPi / 180.0);
      }
      return false;
    };
    if (run.Idle(kRestWindow, track) == MoveEnd::kFailed) return false;
    still.clear();
    for (size_t i = 0; i < bodies.size(); ++i) {
      if (moved[i] < kRestSpeed * kRestWindow && turned[i] < kRestAngularSpeed * kRestWindow) {
        still.push_back(bodies[i]);
      }
    }
    return true;
  };
  if (run.Idle(std::max(0.0, def.settle_time - kRestWindow)) == MoveEnd::kFailed) return failed();
  const int extra_windows =
      static_cast<int>(std::ceil(def.max_extra_settle_time / kRestWindow - 1e-9));
  for (int w = 0; w <= extra_windows; ++w) {
    if (!watch_window()) return failed();
    if (still == table_parts()) break;
  }
  result.table_bodies = table_parts();
  observe(PickCheckpoint::kPlaced);

  // Classify.
  bool other_out = false;
  for (const auto* set : {&result.lifted_bodies, &result.carried_bodies, &result.table_bodies}) {
    for (int b : *set) other_out = other_out || b != target;
  }
  if (other_out) {
    return finish(PickOutcome::kDoublePick, "another part left the bin with the target", &run, t0);
  }
  if (!contains(result.table_bodies, target)) {
    return finish(PickOutcome::kDroppedTransport,
                  contains(result.carried_bodies, target) ? "the part did not stay on the table"
                                                          : "the part fell during the transport",
                  &run, t0);
  }
  if (!contains(still, target)) {
    return finish(PickOutcome::kDroppedTransport, "the part did not come to rest on the table",
                  &run, t0);
  }
  return finish(PickOutcome::kSuccess, "the part rests alone on the table", &run, t0);
}

}  // namespace binpick::sim
