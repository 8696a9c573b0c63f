// `binpick trials`: Monte-Carlo pick trials of a scenario, in parallel, with the paired
// comparison of ranking criteria (see eval/trial_runner.h and the README, "Trials").
//
// Each trial settles one pile and lets every criterion pick from it
// (eval/pick_trial_worker.h: one sim::PickTrial, i.e. one compiled scene and mjData, per
// thread).
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "core/errors.h"
#include "eval/cli/command_registry.h"
#include "eval/cli/options.h"
#include "eval/io/output_file.h"
#include "eval/report/snapshots.h"
#include "eval/run/evaluate_all.h"
#include "eval/run/pick_trial_worker.h"
#include "eval/run/trial_runner.h"
#include "eval/stats/offline_ranking.h"
#include "eval/stats/summary.h"
#include "sim/pick/grasp_source.h"
#include "sim/scene/scenario.h"

namespace binpick::eval::cli {
namespace {

struct TrialsArgs {
  SceneOptions scene;        // seed_given false: the scenario's trials.seed
  std::int64_t trials = -1;  // -1: the scenario's trials.count
  int threads = -1;  // -1: the scenario's trials.threads; 0: one per hardware thread
  std::string out = "binpick-trials";
  std::string criteria;  // "": the scenario's planner.criterion
  std::string shard = "0/1";
  bool resume = false;
  std::vector<std::string> sets;
  int clear = 0;         // --clear[=K]: K, the failures in a row that end a clearing run; 0: off
  int evaluate_all = 0;  // --evaluate-all K: candidates per criterion; 0: off
  std::vector<std::string> planners;  // --planner P: grasp sources added to the criteria
  double planner_timeout = 30.0;
  int planner_attempts = 1;  // --planner-attempts K
  bool planner_log = false;  // --planner-log: DIR/planner_logs/<trial>_<name>.log
  std::int64_t snapshots = 0;  // --snapshots K: the first K trials and some failures
  bool replay = false;         // --replay: a replay.html beside each trial's snapshots
};

// After the table: each criterion's clearing figures (--clear).
void PrintClearing(const nlohmann::ordered_json& summary) {
  for (const auto& item : summary.at("criteria").items()) {
    const auto it = item.value().find("clearing");
    if (it == item.value().end() || it->is_null()) continue;
    const nlohmann::ordered_json& c = *it;
    const auto number = [](const nlohmann::ordered_json& v, double scale) {
      return v.is_number() ? v.get<double>() * scale : -1.0;
    };
    std::printf(
        "clearing %s: %lld/%lld parts picked (clearance %.1f%%), %lld/%lld bins emptied, "
        "reliability %.1f%% of %lld attempts, %.0f picks/h\n",
        item.key().c_str(), static_cast<long long>(c.at("picked").get<std::int64_t>()),
        static_cast<long long>(c.at("parts").get<std::int64_t>()),
        number(c.at("clearance_rate"), 100.0),
        static_cast<long long>(c.at("cleared_runs").get<std::int64_t>()),
        static_cast<long long>(c.at("runs").get<std::int64_t>()),
        number(c.at("reliability"), 100.0),
        static_cast<long long>(c.at("attempts").get<std::int64_t>()),
        number(c.at("picks_per_hour"), 1.0));
  }
}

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

// The run's options from the arguments and the scenario's "trials" and "planner"
// sections (the arguments win); throws for a bad combination.
RunOptions RunOptionsFromArgs(const TrialsArgs& args, const nlohmann::json& scenario,
                              const std::string& file) {
  RunOptions options;
  options.out_dir = args.out;
  options.scenario_file = file;
  options.trials = args.trials >= 0
                       ? args.trials
                       : ScenarioValue<std::int64_t>(scenario, "trials", "count", 200, file);
  options.seed = args.scene.seed_given
                     ? args.scene.seed
                     : ScenarioValue<std::uint64_t>(scenario, "trials", "seed", 1, file);
  int threads =
      args.threads >= 0 ? args.threads : ScenarioValue<int>(scenario, "trials", "threads", 0, file);
  if (threads == 0) threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  options.threads = threads;
  options.criteria =
      ParseCriteriaList(args.criteria.empty() ? ScenarioValue<std::string>(
                                                    scenario, "planner", "criterion", "paper", file)
                                              : args.criteria);
  CheckCriteriaExist(options.criteria);
  // --planner: whole names (an exec: command may hold commas), after the criteria; a
  // NAME=exec:COMMAND planner is the criterion NAME.
  for (const std::string& planner : args.planners) {
    core::ThrowUnless(sim::IsGraspSourceName(planner),
                      "--planner: expected dense-antipodal, exec:COMMAND or NAME=exec:COMMAND, "
                      "got '" + planner + "'");
    const std::string label = sim::GraspSourceLabel(planner);
    core::ThrowUnless(std::find(options.criteria.begin(), options.criteria.end(), label) ==
                          options.criteria.end(),
                      "--planner: '" + label + "' is already among the criteria");
    options.criteria.push_back(label);
  }
  const int clear = args.clear;
  core::ThrowUnless(args.snapshots == 0 || (clear == 0 && args.evaluate_all == 0),
                    "--snapshots: plain trials only (not with --clear or --evaluate-all)");
  core::ThrowUnless(!args.replay || args.snapshots > 0,
                    "--replay: replays go with the snapshots; give --snapshots K too");
  options.shard = ParseShard(args.shard);
  options.resume = args.resume;
  core::ThrowUnless(options.trials >= 0, "--trials must be >= 0");
  core::ThrowUnless(options.threads >= 1, "--threads must be >= 0");

  // A clearing run is a different experiment: run.json records it with the overrides, so
  // --resume and merge refuse to mix it with plain trials or another K.
  if (clear > 0) options.overrides.push_back("--clear=" + std::to_string(clear));
  core::ThrowUnless(args.evaluate_all == 0 || clear == 0,
                    "--evaluate-all and --clear are different experiments: give one");
  if (args.evaluate_all > 0) {
    options.overrides.push_back("--evaluate-all=" + std::to_string(args.evaluate_all));
  }
  return options;
}

// Replays of the chosen trials of the run in `dir` after the run: the same pictures at
// any --threads.
void WriteSnapshotsAfterRun(const TrialsArgs& args, const std::string& dir, int threads) {
  SnapshotOptions shot_options;
  shot_options.replay = args.replay;
  const RunSnapshotsResult shots =
      WriteRunSnapshots(dir, args.snapshots, threads, shot_options);
  std::fprintf(stderr, "snapshots: %zu trials in %s/snapshots (%d frames, %.2f s each)\n",
               shots.trials.size(), dir.c_str(), shots.frames,
               shots.frames > 0 ? shots.render_seconds / shots.frames : 0.0);
  if (shots.replays > 0) {
    std::fprintf(stderr, "replays: %zu replay.html files, %.0f kB each on average\n",
                 shots.replays,
                 static_cast<double>(shots.replay_bytes) / 1024.0 /
                     static_cast<double>(shots.replays));
  }
  if (!shots.mismatched.empty()) {
    std::fprintf(stderr,
                 "binpick: warning: %zu replayed trials ended differently from their "
                 "records (see snapshots/index.json)\n",
                 shots.mismatched.size());
  }
}

void RunTrialsCommand(const TrialsArgs& args) {
  // The scenario (as JSON: the trial's factory validates it) and the sweep.
  const std::string file = ScenarioFile(args.scene);
  nlohmann::json scenario = nlohmann::json::parse(ReadFileOrThrow(file), nullptr, false);
  core::ThrowUnless(!scenario.is_discarded() && scenario.is_object(), file + ": not a JSON object");
  std::vector<SetOption> sets;
  for (const std::string& s : args.sets) sets.push_back(ParseSetOption(s));
  const std::vector<SweepPoint> points = SweepPoints(scenario, sets);

  RunOptions options = RunOptionsFromArgs(args, scenario, file);
  const int clear = args.clear;
  PlannerSettings planners;
  planners.timeout_s = args.planner_timeout;
  planners.attempts = args.planner_attempts;
  for (const std::string& p : args.planners) {
    if (sim::GraspSourceLabel(p) != p) planners.named.push_back(p);
  }
  if (args.planner_log) planners.log_dir = args.out;
  core::ThrowUnless((args.planner_attempts == 1 && !args.planner_log) ||
                        (clear == 0 && args.evaluate_all == 0),
                    "--planner-attempts and --planner-log: plain trials only (not with --clear "
                    "or --evaluate-all)");
  core::ThrowUnless(planners.named.empty() || (clear == 0 && args.evaluate_all == 0),
                    "--planner NAME=exec:COMMAND: plain trials only (not with --clear or "
                    "--evaluate-all)");
  const TrialWorkerFactory factory = clear > 0 ? ClearingWorkers(file, clear)
                                     : args.evaluate_all > 0
                                         ? EvaluateAllWorkers(file, args.evaluate_all)
                                         : PickTrialWorkers(file, planners);
  options.mujoco_version = MujocoVersion();

  // Ctrl-C / SIGTERM: finish the running trials, write valid files, exit 130 / 143.
  StopOnSignals signals;
  options.stop = signals.flag();
  options.progress = stderr;
  options.progress_is_terminal = ::isatty(STDERR_FILENO) != 0;
  const std::vector<RunResult> results = RunSweep(options, points, factory);
  for (size_t k = 0; k < results.size(); ++k) {
    if (!points[k].folder.empty()) std::printf("\n%s\n", points[k].folder.c_str());
    std::fputs(FormatSummaryTable(results[k].summary).c_str(), stdout);
    PrintClearing(results[k].summary);
    const std::string dir =
        points[k].folder.empty() ? options.out_dir : options.out_dir + "/" + points[k].folder;
    if (args.snapshots > 0 && signals.signal() == 0) {
      WriteSnapshotsAfterRun(args, dir, options.threads);
    }
    if (args.evaluate_all > 0 && signals.signal() == 0) {
      // Every criterion scored on the candidates, as `binpick rank` would.
      const nlohmann::ordered_json ranking = RankRunFolder(dir, options.criteria);
      WriteFileAtomically(dir + "/rank.json", ranking.dump(2) + "\n");
      std::fputs(FormatRankTable(ranking).c_str(), stdout);
    }
  }
  std::printf("results in %s/\n", args.out.c_str());
  if (signals.signal() != 0) {
    std::fprintf(stderr,
                 "binpick: stopped by signal %d; the files are valid; run the same command "
                 "with --resume to finish\n",
                 signals.signal());
    throw CLI::RuntimeError(128 + signals.signal());
  }
}

void SetupTrials(CLI::App& app) {
  auto args = std::make_shared<TrialsArgs>();
  SceneOptionsHelp help;
  help.scenario = "Scenario file (default scenarios/paper.json)";
  help.seed = "Master seed; trial i's randomness comes from (seed, i) alone";
  help.index_names = "";  // a run covers trials 0 .. N-1
  AddSceneOptions(app, &args->scene, help);
  AddIntOption(app, "--trials", &args->trials, NonNegative(),
               "Trials N over all shards (default: scenario's trials.count)");
  AddIntOption(app, "--threads", &args->threads, NonNegative(),
               "Threads (0: one per hardware thread)");
  AddOutputFolder(app, &args->out, "Output folder (default binpick-trials)");
  app.add_option("--criteria", args->criteria,
                 "Ranking criteria A,B,...; every one picks from the same pile (paired)");
  app.add_option("--shard", args->shard, "Run only trials with index % K == I (I/K)");
  app.add_flag("--resume", args->resume, "Continue the run in --out, redoing unfinished trials");
  app.add_option("--set", args->sets,
                 "PATH=V1,V2,...: set a scenario value; several values sweep it")
      ->allow_extra_args(false);
  AddIntFlag(app, "--clear", sim::kDefaultClearFailures, &args->clear, NonNegative(),
             "Clear each pile: pick until the bin is empty or K picks in a row fail "
             "(--clear=K; default K " +
                 std::to_string(sim::kDefaultClearFailures) + ")");
  app.add_option("--planner", args->planners,
                 "Grasp source picking from the same piles as the criteria: dense-antipodal, "
                 "exec:COMMAND or NAME=exec:COMMAND (named NAME in records; repeatable)")
      ->allow_extra_args(false);
  AddNumberOption(app, "--planner-timeout", &args->planner_timeout, Above(0.0, "seconds"),
                  "Seconds an exec: planner may take to reply (default 30)");
  AddIntOption(app, "--planner-attempts", &args->planner_attempts, Positive(),
               "Grasps of a planner's reply executed per pick: after a failed attempt the "
               "next are tried on the state it left (default 1)");
  app.add_flag("--planner-log", args->planner_log,
               "Write each exec: planner's stderr tail (16 KiB) to "
               "DIR/planner_logs/<trial>_<name>.log");
  AddIntOption(app, "--snapshots", &args->snapshots, NonNegative(),
               "Keep PNG snapshots of the first K trials and of the first 2 failures of each "
               "outcome in DIR/snapshots/ (rendered after the run by replaying them)");
  app.add_flag("--replay", args->replay,
               "With --snapshots: also a 3D replay (replay.html) of each of those trials");
  AddIntOption(app, "--evaluate-all", &args->evaluate_all, NonNegative(),
               "Execute each criterion's K best grasps (deduplicated) from the same settled "
               "pile; score criteria offline (rank.json, binpick rank)");
  app.callback([args] { RunTrialsCommand(*args); });
}

}  // namespace
BINPICK_REGISTER_COMMAND(trials, "trials", "Monte-Carlo pick trials with paired criteria",
                         SetupTrials);
}  // namespace binpick::eval::cli
