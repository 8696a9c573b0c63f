#include "eval/run/trials_request.h"

#include <algorithm>
#include <thread>

#include "core/checks.h"
#include "core/errors.h"
#include "eval/io/output_file.h"
#include "eval/run/evaluate_all.h"
#include "eval/stats/offline_ranking.h"
#include "sim/pick/grasp_source.h"

namespace binpick::eval {
namespace {

template <typename T>
T ScenarioValue(const nlohmann::json& scenario, const char* section, const char* key, T fallback,
                const std::string& file) {
  const auto s = scenario.find(section);
  if (s == scenario.end() || !s->is_object()) return fallback;
  const auto v = s->find(key);
  if (v == s->end()) return fallback;
  try {
    return v->get<T>();
  } catch (const nlohmann::json::exception&) {
    throw core::InputError(file + ": " + section + "." + key + ": wrong type, got " + v->dump());
  }
}

// Whether `name` is the criterion of a NAME=exec:COMMAND planner.
bool IsPlannerLabel(const TrialsRequest& r, const std::string& name) {
  return std::any_of(r.planners.begin(), r.planners.end(), [&](const std::string& p) {
    return sim::GraspSourceLabel(p) == name && p != name;
  });
}

// Grasp sources after the criteria: whole names (an exec: command may hold commas).
void AddGraspSources(const TrialsRequest& r, std::vector<std::string>* criteria) {
  const auto add = [criteria](const std::string& option, const std::string& name) {
    core::ThrowUnless(std::find(criteria->begin(), criteria->end(), name) == criteria->end(),
                      option + ": '" + name + "' is already among the criteria");
    criteria->push_back(name);
  };
  for (const std::string& planner : r.planners) {
    core::ThrowUnless(sim::IsGraspSourceName(planner),
                      "--planner: expected dense-antipodal, exec:COMMAND or NAME=exec:COMMAND, "
                      "got '" + planner + "'");
    add("--planner", sim::GraspSourceLabel(planner));  // NAME=exec:...: the criterion NAME
  }
  for (const std::string& name : r.in_process_sources) {
    core::ThrowUnless(!name.empty(), r.in_process_option + ": expected a name, got ''");
    add(r.in_process_option, name);
  }
}

// The flags' own ranges (the command line's parsers check them too) and combinations.
void CheckModes(const TrialsRequest& r, const std::vector<std::string>& criteria) {
  core::ThrowUnless(r.clear >= 0, "--clear: expected K >= 1, got " + std::to_string(r.clear));
  core::ThrowUnless(r.evaluate_all >= 0,
                    "--evaluate-all: expected K >= 1, got " + std::to_string(r.evaluate_all));
  core::ThrowUnless(r.snapshots >= 0,
                    "--snapshots: expected K >= 0, got " + std::to_string(r.snapshots));
  core::ThrowUnless(r.planner_timeout_s > 0.0, "--planner-timeout: expected seconds > 0, got " +
                                                   core::FormatNumber(r.planner_timeout_s));
  core::ThrowUnless(r.snapshots == 0 || (r.clear == 0 && r.evaluate_all == 0),
                    "--snapshots: plain trials only (not with --clear or --evaluate-all)");
  core::ThrowUnless(!r.replay || r.snapshots > 0,
                    "--replay: replays go with the snapshots; give --snapshots K too");
  core::ThrowUnless(r.evaluate_all == 0 || r.clear == 0,
                    "--evaluate-all and --clear are different experiments: give one");
  core::ThrowUnless(r.planner_attempts >= 1, "--planner-attempts: expected K >= 1, got " +
                                                 std::to_string(r.planner_attempts));
  if (r.clear == 0 && r.evaluate_all == 0) return;
  const std::string option = r.clear > 0 ? "--clear" : "--evaluate-all";
  core::ThrowUnless(r.planner_attempts == 1 && !r.planner_log,
                    "--planner-attempts and --planner-log: plain trials only (not with " +
                        option + ")");
  for (const std::string& name : criteria) {
    const bool source = sim::IsGraspSourceName(name) || IsPlannerLabel(r, name) ||
                        std::find(r.in_process_sources.begin(), r.in_process_sources.end(),
                                  name) != r.in_process_sources.end();
    core::ThrowUnless(!source, option + ": '" + name +
                                   "' is a grasp source; " + option +
                                   " runs the paper's ranking criteria only");
  }
}

RunOptions OptionsFromRequest(const TrialsRequest& r, const nlohmann::json& scenario,
                              const std::string& file) {
  RunOptions options;
  options.out_dir = r.out;
  options.scenario_file = file;
  options.trials = r.trials ? *r.trials
                            : ScenarioValue<std::int64_t>(scenario, "trials", "count", 200, file);
  options.seed = r.seed ? *r.seed : ScenarioValue<std::uint64_t>(scenario, "trials", "seed", 1, file);
  int threads = r.threads ? *r.threads : ScenarioValue<int>(scenario, "trials", "threads", 0, file);
  if (threads == 0) threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  options.threads = threads;
  options.criteria = ParseCriteriaList(
      r.criteria.empty() ? ScenarioValue<std::string>(scenario, "planner", "criterion", "paper", file)
                         : r.criteria);
  AddGraspSources(r, &options.criteria);
  CheckModes(r, options.criteria);
  options.shard = ParseShard(r.shard);
  options.resume = r.resume;
  core::ThrowUnless(options.trials >= 0, "--trials must be >= 0");
  core::ThrowUnless(options.threads >= 1, "--threads must be >= 0");
  // In-process sources are known to the caller only: the others must exist here.
  std::vector<std::string> known;
  for (const std::string& name : options.criteria) {
    if (std::find(r.in_process_sources.begin(), r.in_process_sources.end(), name) ==
            r.in_process_sources.end() &&
        !IsPlannerLabel(r, name)) {
      known.push_back(name);
    }
  }
  CheckCriteriaExist(known);
  // A clearing run is a different experiment: run.json records it with the overrides, so
  // --resume and merge refuse to mix it with plain trials or another K.
  if (r.clear > 0) options.overrides.push_back("--clear=" + std::to_string(r.clear));
  if (r.evaluate_all > 0) {
    options.overrides.push_back("--evaluate-all=" + std::to_string(r.evaluate_all));
  }
  options.mujoco_version = MujocoVersion();
  return options;
}

}  // namespace

PlannerSettings PlannerSettingsOf(const TrialsRequest& r) {
  PlannerSettings planners;
  planners.timeout_s = r.planner_timeout_s;
  planners.attempts = r.planner_attempts;
  for (const std::string& p : r.planners) {
    if (sim::GraspSourceLabel(p) != p) planners.named.push_back(p);
  }
  if (r.planner_log) planners.log_dir = r.out;
  return planners;
}

PreparedTrials PrepareTrials(const TrialsRequest& r, const nlohmann::json& scenario,
                             const std::string& file) {
  PreparedTrials p;
  p.points = SweepPoints(scenario, r.sets);
  p.options = OptionsFromRequest(r, scenario, file);
  p.factory = r.clear > 0          ? ClearingWorkers(file, r.clear)
              : r.evaluate_all > 0 ? EvaluateAllWorkers(file, r.evaluate_all)
                                   : PickTrialWorkers(file, PlannerSettingsOf(r), r.setup);
  return p;
}

std::string PointFolder(const std::string& out, const SweepPoint& point) {
  return point.folder.empty() ? out : out + "/" + point.folder;
}

PointExtras FinishTrialsPoint(const TrialsRequest& r, const RunOptions& options,
                              const std::string& dir) {
  PointExtras extras;
  if (r.snapshots > 0) {
    // Replays of the chosen trials after the run: the same pictures at any thread count.
    SnapshotOptions shot_options;
    shot_options.replay = r.replay;
    // The replays pick as the run did: the same planners, named ones and attempts too.
    shot_options.setup_trial = [planners = PlannerSettingsOf(r), setup = r.setup](
                                   sim::PickTrial& trial) {
      ApplyPlannerSettings(planners, &trial);
      if (setup) setup(trial);
    };
    extras.snapshots = WriteRunSnapshots(dir, r.snapshots, options.threads, shot_options);
  }
  if (r.evaluate_all > 0) {
    extras.ranking = RankRunFolder(dir, options.criteria);
    WriteFileAtomically(dir + "/rank.json", extras.ranking->dump(2) + "\n");
  }
  return extras;
}

}  // namespace binpick::eval
