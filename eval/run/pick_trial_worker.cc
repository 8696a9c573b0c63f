#include "eval/run/pick_trial_worker.h"

#include <mujoco/mujoco.h>

#include <cctype>
#include <filesystem>
#include <system_error>

#include "core/errors.h"
#include "core/file_io.h"
#include "core/planner/ranking.h"

namespace binpick::eval {

sim::Scenario ScenarioFromJson(const nlohmann::json& scenario, const std::string& file) {
  return sim::ParseScenario(scenario, file);
}

PickTrialWorker::PickTrialWorker(const sim::Scenario& scenario, double planner_timeout_s,
                                 const PickTrialSetup& setup)
    : trial_(scenario) {
  trial_.set_planner_timeout(planner_timeout_s);
  if (setup) setup(trial_);
}

void ApplyPlannerSettings(const PlannerSettings& planners, sim::PickTrial* trial) {
  trial->set_planner_timeout(planners.timeout_s);
  trial->set_planner_attempts(planners.attempts);
  for (const std::string& spec : planners.named) {
    trial->AddGraspSource(
        sim::MakeGraspSource(spec, trial->scene().scenario(), planners.timeout_s));
  }
}

PickTrialWorker::PickTrialWorker(const sim::Scenario& scenario, const PlannerSettings& planners,
                                 const PickTrialSetup& setup)
    : trial_(scenario), log_dir_(planners.log_dir) {
  ApplyPlannerSettings(planners, &trial_);
  if (setup) setup(trial_);
}

std::string PlannerLogName(std::int64_t index, const std::string& criterion) {
  std::string name = criterion;
  for (char& c : name) {
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '.' && c != '_' && c != '-') c = '_';
  }
  return std::to_string(index) + "_" + name.substr(0, 100) + ".log";
}

std::vector<TrialRecord> PickTrialWorker::Run(const TrialContext& context) {
  const std::vector<sim::PickTrialResult> results =
      trial_.Run(context.seed, context.index, *context.criteria);
  std::vector<TrialRecord> records;
  records.reserve(results.size());
  for (const sim::PickTrialResult& result : results) {
    records.push_back(PickTrialResultToRecord(result));
    // Only external planners run a process (and so have a CPU time).
    if (log_dir_.empty() || !result.planning_cpu_time_s) continue;
    const std::string dir = log_dir_ + "/planner_logs";
    std::error_code ec;
    std::filesystem::create_directories(dir, ec);
    core::WriteFileAtomically(dir + "/" + PlannerLogName(context.index, result.criterion),
                              result.planner_stderr);
  }
  return records;
}

TrialWorkerFactory PickTrialWorkers(const std::string& scenario_file, double planner_timeout_s,
                                    PickTrialSetup setup) {
  return [scenario_file, planner_timeout_s, setup](const nlohmann::json& scenario,
                                                   int) -> std::unique_ptr<TrialWorker> {
    return std::make_unique<PickTrialWorker>(ScenarioFromJson(scenario, scenario_file),
                                             planner_timeout_s, setup);
  };
}

TrialWorkerFactory PickTrialWorkers(const std::string& scenario_file,
                                    const PlannerSettings& planners, PickTrialSetup setup) {
  return [scenario_file, planners, setup](const nlohmann::json& scenario,
                                          int) -> std::unique_ptr<TrialWorker> {
    return std::make_unique<PickTrialWorker>(ScenarioFromJson(scenario, scenario_file), planners,
                                             setup);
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
  // Per attempt, in order: what happened, why, and the model the pick aimed at (null when
  // it aimed at none), so that a run's failures can be told apart as the bin empties.
  nlohmann::json outcomes = nlohmann::json::array();
  nlohmann::json details = nlohmann::json::array();
  nlohmann::json targets = nlohmann::json::array();
  for (const sim::PickTrialResult& pick : result.picks) {
    outcomes.push_back(sim::PickOutcomeName(pick.outcome));
    details.push_back(pick.detail);
    targets.push_back(pick.target_model.empty() ? nlohmann::json(nullptr)
                                                : nlohmann::json(pick.target_model));
  }
  r.details["clear"] = {{"k", max_failures},
                        {"end", sim::ClearingEndName(result.end)},
                        {"parts", result.parts_in_bin},
                        {"picked", result.picked},
                        {"parts_left", result.parts_left},
                        {"attempts", result.picks.size()},
                        {"simulated_time_s", result.simulated_time_s},
                        {"points", result.points},
                        {"outcomes", outcomes},
                        {"details", details},
                        {"targets", targets}};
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
