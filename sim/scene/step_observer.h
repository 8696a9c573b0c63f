// An observer of the simulation, step by step (replays, debugging): the pile's settling
// (GeneratePile) and a pick (ExecutePick) call it after each mj_step and when a phase
// starts. A null observer pointer costs one comparison per step.
#pragma once

#include <mujoco/mujoco.h>

namespace binpick::sim {

class StepObserver {
 public:
  virtual ~StepObserver() = default;
  /// A phase starts: "settle", "approach", "close", "lift", "transport", "place".
  virtual void OnPhase(const char* phase) = 0;
  /// One step of `model` has been made; `data` must not be changed.
  virtual void OnStep(const mjModel& model, const mjData& data) = 0;
};

}  // namespace binpick::sim
