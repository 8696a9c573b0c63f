// The physical pick trial (sim::PickTrial) as the trial runner's worker: one settled
// pile per trial index, every criterion picking from it (the paired design), each
// criterion's sim::PickTrialResult mapped onto one eval::TrialRecord.
//
// Threads: each thread's worker owns its sim::PickTrial, i.e. its own compiled scene and
// working mjData. sim::PickTrial compiles the model in its constructor, so a run with T
// threads compiles it T times (about a second each for the paper's cell, before the first
// trial); the mjModel is never shared between threads.
//
// Outcomes: a pile that explodes or a simulation that becomes unstable is the trial's own
// `physics_failure`; anything the trial throws is recorded by the runner as `error` with
// the message (trial_runner.h). Neither stops the run.
#pragma once

#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "eval/io/pick_record.h"
#include "eval/io/trial_record.h"
#include "eval/run/trial_runner.h"
#include "sim/pick/clearing_run.h"
#include "sim/pick/pick_trial.h"
#include "sim/scene/scenario.h"

namespace binpick::eval {

// PickTrialResultToRecord (one criterion's pick as a record): eval/io/pick_record.h.

/// Parses a scenario document (after --set overrides) as sim::LoadScenario would parse
/// the file `file`: errors name `file`, the JSON path and the value; relative mesh paths
/// resolve against `file`'s folder.
sim::Scenario ScenarioFromJson(const nlohmann::json& scenario, const std::string& file);

/// Prepares a PickTrial once, after it is built: adds grasp sources living in the
/// caller's process (a language binding's planner). Empty: nothing to do.
using PickTrialSetup = std::function<void(sim::PickTrial&)>;

/// How a run treats its grasp sources (the --planner options of `binpick trials`).
struct PlannerSettings {
  double timeout_s = 30.0;  ///< the longest an external planner may take to reply.
  int attempts = 1;         ///< --planner-attempts K (sim::PickTrial::set_planner_attempts).
  /// "NAME=exec:COMMAND" specs: criterion NAME picks with that command.
  std::vector<std::string> named;
  /// Non-empty: each external planner's stderr tail goes to
  /// DIR/planner_logs/<index>_<criterion>.log (characters other than letters, digits,
  /// '.', '_' and '-' of the criterion written as '_').
  std::string log_dir;
};

/// Gives `trial` the settings' timeout, attempts and named planners (not the logs).
void ApplyPlannerSettings(const PlannerSettings& planners, sim::PickTrial* trial);

/// The file name of a trial's planner log (see PlannerSettings::log_dir).
std::string PlannerLogName(std::int64_t index, const std::string& criterion);

/// Runs trials on one thread with its own sim::PickTrial.
class PickTrialWorker : public TrialWorker {
 public:
  /// Compiles the scene. Throws core::InputError for a bad scenario, sim::MujocoError if
  /// MuJoCo rejects the model.
  /// `planner_timeout_s`: the longest an external planner may take to reply.
  explicit PickTrialWorker(const sim::Scenario& scenario, double planner_timeout_s = 30.0,
                           const PickTrialSetup& setup = {});
  PickTrialWorker(const sim::Scenario& scenario, const PlannerSettings& planners,
                  const PickTrialSetup& setup = {});
  std::vector<TrialRecord> Run(const TrialContext& context) override;

 private:
  sim::PickTrial trial_;
  std::string log_dir_;
};

/// The factory for RunTrials / RunSweep: parses each scenario document given
/// (ScenarioFromJson with `scenario_file`) and makes one PickTrialWorker per thread.
TrialWorkerFactory PickTrialWorkers(const std::string& scenario_file,
                                    double planner_timeout_s = 30.0, PickTrialSetup setup = {});
TrialWorkerFactory PickTrialWorkers(const std::string& scenario_file,
                                    const PlannerSettings& planners, PickTrialSetup setup = {});

/// --clear: the record of one criterion's clearing run. The record's own fields are
/// those of the run's FIRST pick (so success_rate and the other per-pick statistics keep
/// their meaning: one pick from a settled pile), its wall_time_s the whole run's; and
/// details.clear holds the run: `k` (K), `end` ("cleared", "failures",
/// "physics_failure"), `parts` (in the bin when settled), `picked` (successes),
/// `parts_left`, `attempts`, `simulated_time_s` and `points` (summed over the attempts),
/// and `outcomes` (every attempt's outcome, in order).
TrialRecord ClearingResultToRecord(const sim::ClearingResult& result, int max_failures);

/// Runs clearing runs on one thread with its own sim::ClearingRun.
class ClearingWorker : public TrialWorker {
 public:
  ClearingWorker(const sim::Scenario& scenario, int max_failures);
  std::vector<TrialRecord> Run(const TrialContext& context) override;

 private:
  sim::ClearingRun run_;
  int max_failures_;
};

/// The factory of --clear K runs (K >= 1; core::InputError otherwise).
TrialWorkerFactory ClearingWorkers(const std::string& scenario_file, int max_failures);

/// The MuJoCo library's version ("2.2.2"): what records' mujoco_version holds.
std::string MujocoVersion();

/// Throws core::InputError naming the criterion when one of `criteria` is not a known
/// ranking criterion (core/ranking.h) or grasp source (sim/grasp_source.h), so a run with a
/// misspelt name fails before any trial instead of recording every trial as an error.
void CheckCriteriaExist(const std::vector<std::string>& criteria);

}  // namespace binpick::eval
