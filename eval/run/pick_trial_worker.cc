#include "eval/run/pick_trial_worker.h"

#include <mujoco/mujoco.h>

#include "core/errors.h"
#include "core/planner/grasp.h"
#include "core/planner/ranking.h"

namespace binpick::eval {
namespace {

std::optional<double> SlipMm(const std::optional<sim::PartInHand>& pose) {
  return pose ? std::optional<double>(pose->slip_mm) : std::nullopt;
}
std::optional<double> SlipDeg(const std::optional<sim::PartInHand>& pose) {
  return pose ? std::optional<double>(pose->slip_deg) : std::nullopt;
}
nlohmann::json OrNull(const std::optional<double>& value) {
  return value ? nlohmann::json(*value) : nlohmann::json(nullptr);
}

}  // namespace

TrialRecord PickTrialResultToRecord(const sim::PickTrialResult& result) {
  TrialRecord r;
  r.criterion = result.criterion;
  r.outcome = sim::PickOutcomeName(result.outcome);
  const sim::PickResult* e = result.execution ? &*result.execution : nullptr;
  if (e != nullptr) {
    r.slip_mm = SlipMm(e->after_transport);
    r.slip_deg = SlipDeg(e->after_transport);
  }
  r.points = result.points;
  r.sensing_time_s = result.sensing_time_s;
  r.planning_time_s = result.planning_time_s;
  r.simulated_time_s = result.simulated_time_s;
  r.wall_time_s = result.wall_time_s;
  if (result.grasp) {
    r.grasp_type = core::GraspTypeName(result.grasp->type);
    r.grasp_score = result.grasp->score;
  } else if (result.planned_grasp) {
    r.grasp_type = "planned";  // a grasp source's (dense-antipodal, exec:...)
    r.grasp_score = result.planned_grasp->score;
  }

  // Deterministic extras (no wall-clock value: see trial_record.h).
  nlohmann::json d;
  d["detail"] = result.detail;
  d["pile_status"] = result.pile_status;
  d["pile_draws"] = result.pile_draws;
  d["pile_discarded"] = result.pile_discarded;
  d["grasps_found"] = result.grasps_found;
  d["grasps_skipped"] = result.grasps_skipped;
  d["target_part"] = result.target_part;
  d["target_model"] = result.target_model;
  d["parts_tried"] = result.parts_tried;
  d["attempts"] = nlohmann::json::parse(sim::PartAttemptsToJson(result.attempts).dump());
  if (e != nullptr) {
    d["slip_after_close_mm"] = OrNull(SlipMm(e->after_close));
    d["slip_after_lift_mm"] = OrNull(SlipMm(e->after_lift));
    d["slip_after_lift_deg"] = OrNull(SlipDeg(e->after_lift));
    d["target_gripped"] = e->target_gripped;
    d["steps"] = e->steps;
    d["asleep_fraction"] = e->asleep_fraction;
  }
  r.details = std::move(d);
  return r;
}

sim::Scenario ScenarioFromJson(const nlohmann::json& scenario, const std::string& file) {
  return sim::ParseScenario(scenario, file);
}

PickTrialWorker::PickTrialWorker(const sim::Scenario& scenario, double planner_timeout_s)
    : trial_(scenario) {
  trial_.set_planner_timeout(planner_timeout_s);
}

std::vector<TrialRecord> PickTrialWorker::Run(const TrialContext& context) {
  const std::vector<sim::PickTrialResult> results =
      trial_.Run(context.seed, context.index, *context.criteria);
  std::vector<TrialRecord> records;
  records.reserve(results.size());
  for (const sim::PickTrialResult& result : results) {
    records.push_back(PickTrialResultToRecord(result));
  }
  return records;
}

TrialWorkerFactory PickTrialWorkers(const std::string& scenario_file, double planner_timeout_s) {
  return [scenario_file, planner_timeout_s](const nlohmann::json& scenario,
                                            int) -> std::unique_ptr<TrialWorker> {
    return std::make_unique<PickTrialWorker>(ScenarioFromJson(scenario, scenario_file),
                                             planner_timeout_s);
  };
}

TrialRecord ClearingResultToRecord(const sim::ClearingResult& result, int max_failures) {
  TrialRecord r;
  if (!result.picks.empty()) r = PickTrialResultToRecord(result.picks.front());
  r.criterion = result.criterion;
  if (result.picks.empty()) {
    r.outcome = sim::PickOutcomeName(sim::PickOutcome::kPhysicsFailure);
    r.details = nlohmann::json::object();
  }
  r.wall_time_s = result.wall_time_s;
  nlohmann::json outcomes = nlohmann::json::array();
  for (const sim::PickTrialResult& pick : result.picks) {
    outcomes.push_back(sim::PickOutcomeName(pick.outcome));
  }
  r.details["clear"] = {{"k", max_failures},
                        {"end", sim::ClearingEndName(result.end)},
                        {"parts", result.parts_in_bin},
                        {"picked", result.picked},
                        {"parts_left", result.parts_left},
                        {"attempts", result.picks.size()},
                        {"simulated_time_s", result.simulated_time_s},
                        {"points", result.points},
                        {"outcomes", outcomes}};
  return r;
}

ClearingWorker::ClearingWorker(const sim::Scenario& scenario, int max_failures)
    : run_(scenario), max_failures_(max_failures) {}

std::vector<TrialRecord> ClearingWorker::Run(const TrialContext& context) {
  const std::vector<sim::ClearingResult> results =
      run_.Run(context.seed, context.index, *context.criteria, max_failures_);
  std::vector<TrialRecord> records;
  for (const sim::ClearingResult& result : results) {
    records.push_back(ClearingResultToRecord(result, max_failures_));
  }
  return records;
}

TrialWorkerFactory ClearingWorkers(const std::string& scenario_file, int max_failures) {
  core::ThrowUnless(max_failures >= 1,
                    "--clear: K must be >= 1, got " + std::to_string(max_failures));
  return [scenario_file, max_failures](const nlohmann::json& scenario,
                                       int) -> std::unique_ptr<TrialWorker> {
    return std::make_unique<ClearingWorker>(ScenarioFromJson(scenario, scenario_file),
                                            max_failures);
  };
}

std::string MujocoVersion() { return mj_versionString(); }

void CheckCriteriaExist(const std::vector<std::string>& criteria) {
  for (const std::string& name : criteria) {
    if (!sim::IsGraspSourceName(name)) core::FindCriterion(name);
  }
}

}  // namespace binpick::eval
