// Sleeping parts during a pick: MuJoCo 2.2.2 has no islands or sleeping, so a heap at rest
// costs a full collision and constraint solve on every step while the hand is elsewhere.
//
// A part that has been at rest for `time_to_sleep` (Box2D's rule and defaults) goes to
// sleep: its pose is held fixed, and its geoms stop colliding with static geometry and
// with other sleeping parts (the contact bitmasks are switched to a bit no geom of the
// model uses). It still collides with awake parts and the gripper, and wakes when the
// gripper touches it or an awake part that moves touches it. Sleeping changes the
// solver's work, not the physics of the parts that move: a sleeping part is one at rest
// that nothing moving touches.
#pragma once

#include <mujoco/mujoco.h>

#include <vector>

namespace binpick::sim {

struct PartSleepDef {
  /// A part is at rest below both speeds (of its body frame), m/s and rad/s.
  double rest_speed = 0.01;
  double rest_angular_speed = 2.0 * 3.14159265358979323846 / 180.0;
  /// Time at rest, without a gripper contact, before a part sleeps, s.
  double time_to_sleep = 0.5;
};

/// Puts the parts of one pick to sleep and wakes them. Begin() before the first step,
/// AfterStep() after every mj_step, End() when the pick is over (it restores the
/// model's contact bitmasks and wakes every part; the destructor does it too).
class PartSleep {
 public:
  /// `model` is changed between Begin() and End() (contact bitmasks of the part and
  /// gripper geoms). Part bodies must each have one free joint; others never sleep.
  /// Throws std::invalid_argument if every bit of the contact bitmasks is in use.
  PartSleep(mjModel* model, std::vector<int> part_bodies, PartSleepDef def = {});
  ~PartSleep();
  PartSleep(const PartSleep&) = delete;
  PartSleep& operator=(const PartSleep&) = delete;

  void Begin();
  void AfterStep(mjData* d);
  void End();

  const mjModel* model() const { return m_; }
  bool Asleep(int body) const;
  int NumAsleep() const;
  /// Part-steps spent asleep since Begin() over all part-steps (0 before any step).
  double AsleepFraction() const;

 private:
  struct Part {
    int body = -1;
    int qpos = -1;  ///< qpos address of the free joint (7 numbers).
    int dof = -1;   ///< dof address (6 numbers).
    bool asleep = false;
    int rest_steps = 0;
    mjtNum pose[7] = {};
  };
  void Sleep(Part& p, mjData* d);
  void Wake(Part& p);
  bool AtRest(const Part& p, const mjData& d) const;
  /// Whether geom g collides with anything under its own bitmasks (saved at construction).
  bool Collides(int g) const;

  mjModel* m_;
  PartSleepDef def_;
  int bit_ = 0;
  std::vector<Part> parts_;
  std::vector<int> part_of_body_;  ///< index into parts_, or -1.
  std::vector<int> saved_contype_, saved_conaffinity_;
  std::vector<bool> wakes_;               ///< per body: a dynamic non-part body (touching wakes).
  std::vector<bool> moving_, disturbed_;  ///< per part, this step (kept to reuse).
  bool active_ = false;
  long part_steps_ = 0, asleep_steps_ = 0;
};

}  // namespace binpick::sim
