// `binpick trials` as one request, shared by the command line and the Python module: the
// run's options and workers from the arguments and the scenario (PrepareTrials), and what
// follows each point's run (snapshots, rank.json: FinishTrialsPoint). The caller runs
// RunSweep in between and prints what it wants.
#pragma once

#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "eval/report/snapshots.h"
#include "eval/run/pick_trial_worker.h"
#include "eval/run/trial_runner.h"

namespace binpick::eval {

/// The arguments of `binpick trials` (unset: the scenario's value). Error messages name
/// the options as the command line spells them (--clear, --set, ...).
struct TrialsRequest {
  std::string out = "binpick-trials";
  std::optional<std::int64_t> trials;  ///< unset: the scenario's trials.count
  std::optional<std::uint64_t> seed;   ///< unset: the scenario's trials.seed
  std::optional<int> threads;          ///< unset: trials.threads; 0: one per hardware thread
  std::string criteria;                ///< "A,B"; "": the scenario's planner.criterion
  std::vector<std::string> planners;   ///< --planner: grasp source names after the criteria
  double planner_timeout_s = 30.0;
  int planner_attempts = 1;  ///< --planner-attempts K (sim::PickTrial::set_planner_attempts)
  bool planner_log = false;  ///< --planner-log: OUT/planner_logs/<trial>_<name>.log
  std::string shard = "0/1";
  bool resume = false;
  std::vector<SetOption> sets;  ///< --set: several values sweep
  int clear = 0;                ///< --clear=K; 0: off
  int evaluate_all = 0;         ///< --evaluate-all K; 0: off
  std::int64_t snapshots = 0;   ///< --snapshots K; 0: off
  bool replay = false;          ///< --replay (with snapshots)
  /// Grasp sources living in the caller's process (a binding's planner), named after the
  /// planners; `setup` adds them to every PickTrial of the run and of its snapshots.
  std::vector<std::string> in_process_sources;
  std::string in_process_option = "--planner";  ///< what errors about them name
  PickTrialSetup setup;
};

/// A request made ready to run: the sweep's points, the options and the workers.
struct PreparedTrials {
  std::vector<SweepPoint> points;
  RunOptions options;
  TrialWorkerFactory factory;
};

/// Checks `request` against `scenario` (the file's JSON; `file` names it in errors) and
/// prepares the run. Throws core::InputError naming the option and the value, before any
/// file is written. Grasp sources (--planner, in-process ones) pick in plain trials only:
/// --clear and --evaluate-all run the paper's ranking criteria.
PreparedTrials PrepareTrials(const TrialsRequest& request, const nlohmann::json& scenario,
                             const std::string& file);

/// The grasp-source settings of a plain run: timeout, attempts, named planners, logs.
PlannerSettings PlannerSettingsOf(const TrialsRequest& request);

/// The folder of point `point` of a run into `out`.
std::string PointFolder(const std::string& out, const SweepPoint& point);

/// What follows one point's run in `dir`: its snapshots (request.snapshots > 0) and, with
/// --evaluate-all, rank.json (every criterion scored on the candidates, as `binpick rank`).
struct PointExtras {
  std::optional<RunSnapshotsResult> snapshots;
  std::optional<nlohmann::ordered_json> ranking;
};
PointExtras FinishTrialsPoint(const TrialsRequest& request, const RunOptions& options,
                              const std::string& dir);

}  // namespace binpick::eval
