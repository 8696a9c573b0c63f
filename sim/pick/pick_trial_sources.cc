// sim::PickTrial with grasp sources other than the paper's pipeline (sim/grasp_source.h):
// the same settled pile, gripper, execution and outcomes; the sensing is the source's.
#include <chrono>
#include <cmath>

#include "core/errors.h"
#include "sim/pick/external_planner.h"
#include "sim/pick/pick_trial.h"

namespace binpick::sim {

void PickTrial::set_planner_timeout(double seconds) {
  core::ThrowUnless(std::isfinite(seconds) && seconds > 0.0,
                    "--planner-timeout: expected seconds > 0, got " + std::to_string(seconds));
  planner_timeout_s_ = seconds;
  sources_.clear();
}

void PickTrial::AddGraspSource(std::unique_ptr<GraspSource> source) {
  core::ThrowUnless(source != nullptr, "AddGraspSource: expected a grasp source, got null");
  added_sources_.push_back(std::move(source));
}

GraspSource* PickTrial::Source(const std::string& name) {
  for (const auto& added : added_sources_) {
    if (added->name() == name) return added.get();
  }
  if (!IsGraspSourceName(name)) return nullptr;
  for (auto& [known, source] : sources_) {
    if (known == name) return source.get();
  }
  sources_.emplace_back(name, MakeGraspSource(name, scene_.scenario(), planner_timeout_s_));
  return sources_.back().second.get();
}

namespace {

// Outcomes after which the hand is empty and the pile still in the bin: the next grasps
// of the same reply may be tried on the state the attempt left.
bool Retryable(PickOutcome outcome) {
  return outcome == PickOutcome::kMissed || outcome == PickOutcome::kApproachCollision ||
         outcome == PickOutcome::kDroppedLift;
}

}  // namespace

void PickTrial::set_planner_attempts(int attempts) {
  core::ThrowUnless(attempts >= 1,
                    "--planner-attempts: expected an integer >= 1, got " + std::to_string(attempts));
  planner_attempts_ = attempts;
}

void PickTrial::ExecutePlanned(const PlannedGrasp& grasp, PickRequest request, int part,
                               mjData* data, PickTrialResult* r) {
  const Scenario& scenario = scene_.scenario();
  r->target_part = part;
  const ScenePart& target = scene_.parts()[static_cast<size_t>(part)];
  r->target_model = scene_.workpieces()[static_cast<size_t>(target.workpiece)].name;
  r->planned_grasp = grasp;
  r->part_top_z = request.part_top_z;
  r->grip_z = request.tip_z;
  request.target_body = target.body_id;
  FillCellRequest(r->criterion, &request);
  r->execution = ExecutePick(*pick_model_, data, ids_, scenario.gripper, request);
  r->outcome = r->execution->outcome;
  r->detail = r->execution->detail;
  r->simulated_time_s += r->execution->sim_time;
}

void PickTrial::PickWithSource(GraspSource& source, const mjData& state, std::uint64_t seed,
                               const std::function<void()>& prepare, mjData* data,
                               PickTrialResult* r) {
  const GripperDef& gripper = scene_.scenario().gripper;
  ++r->parts_tried;
  const SourcePlan plan = source.Plan(scene_, state, seed);
  r->points += plan.points;
  r->sensing_time_s += plan.sensing_time_s;
  r->simulated_time_s += plan.sensing_time_s;
  r->planning_time_s += plan.planning_time_s;
  r->planning_cpu_time_s = plan.planning_cpu_time_s;
  r->planner_info = plan.info;
  if (plan.request_protocol != kPlannerProtocol) r->planner_request_protocol = plan.request_protocol;
  r->planner_stderr = plan.stderr_log;
  if (!plan.error.empty()) {
    r->outcome = PickOutcome::kPlannerError;
    r->detail = plan.error;
    return;
  }
  r->grasps_found = static_cast<int>(plan.grasps.size());
  int not_executable = 0, on_no_part = 0, executed = 0;
  std::string first_reason;
  for (size_t i = 0; i < plan.grasps.size(); ++i) {
    const PlannedGrasp& grasp = plan.grasps[i];
    std::string why;
    std::optional<PickRequest> request =
        ToPickRequest(grasp, gripper, PartTopFromDepth(plan.depth, grasp, gripper), &why);
    if (!request) {
      if (first_reason.empty()) first_reason = why;
      ++not_executable;
      continue;
    }
    // After a failed attempt the intended part is the one under the grasp now.
    const int part = TargetPartAt(scene_, executed == 0 ? state : *data, grasp);
    if (part < 0) {
      ++on_no_part;  // aimed at the floor or the bin: nothing to pick there.
      continue;
    }
    r->grasps_skipped = not_executable + on_no_part;
    if (executed == 0) prepare();
    ExecutePlanned(grasp, *request, part, data, r);
    ++executed;
    if (planner_attempts_ > 1) {
      PartAttempt a;
      a.target_part = r->target_part;
      a.target_model = r->target_model;
      a.grasps_found = r->grasps_found;
      a.result = PickOutcomeName(r->outcome);
      a.detail = "grasp " + std::to_string(i) + ": " + r->detail;
      a.grip_opening = r->execution->grip_opening;
      a.aperture = grasp.opening;
      r->attempts.push_back(std::move(a));
    }
    if (executed >= planner_attempts_ || !Retryable(r->outcome)) return;
  }
  if (executed > 0) return;  // the list ran out: the last attempt's outcome stands.
  r->grasps_skipped = not_executable + on_no_part;
  r->outcome = PickOutcome::kNoGrasp;
  r->detail = plan.grasps.empty()
                  ? "the planner returned no grasp"
                  : "no executable grasp among the " + std::to_string(plan.grasps.size()) + ": " +
                        std::to_string(not_executable) + " not executable" +
                        (first_reason.empty() ? "" : " (first: " + first_reason + ")") + ", " +
                        std::to_string(on_no_part) + " aimed at no part";
}

}  // namespace binpick::sim
