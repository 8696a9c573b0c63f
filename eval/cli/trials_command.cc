// `binpick trials`: Monte-Carlo pick trials of a scenario, in parallel, with the paired
// comparison of ranking criteria (see eval/trial_runner.h and the README, "Trials").
//
// Each trial settles one pile and lets every criterion pick from it
// (eval/pick_trial_worker.h: one sim::PickTrial, i.e. one compiled scene and mjData, per
// thread).
#include <unistd.h>

#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "core/errors.h"
#include "eval/cli/command_registry.h"
#include "eval/cli/options.h"
#include "eval/io/output_file.h"
#include "eval/report/snapshots.h"
#include "eval/run/trial_runner.h"
#include "eval/run/trials_request.h"
#include "sim/pick/clearing_run.h"
#include "eval/stats/offline_ranking.h"
#include "eval/stats/summary.h"

namespace binpick::eval::cli {
namespace {

// The command line's arguments: the request, with the scene options and --set as given.
struct TrialsArgs {
  SceneOptions scene;        // seed_given false: the scenario's trials.seed
  std::int64_t trials = -1;  // -1: the scenario's trials.count
  int threads = -1;  // -1: the scenario's trials.threads; 0: one per hardware thread
  std::vector<std::string> sets;
  TrialsRequest request;  // the rest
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

// What the snapshots' replay did (stderr).
void PrintSnapshots(const RunSnapshotsResult& shots, const std::string& dir) {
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

// The request from the arguments.
TrialsRequest RequestFromArgs(const TrialsArgs& args) {
  TrialsRequest request = args.request;
  if (args.trials >= 0) request.trials = args.trials;
  if (args.scene.seed_given) request.seed = args.scene.seed;
  if (args.threads >= 0) request.threads = args.threads;
  for (const std::string& s : args.sets) request.sets.push_back(ParseSetOption(s));
  return request;
}

void RunTrialsCommand(const TrialsArgs& args) {
  // The scenario (as JSON: the trial's factory validates it) and the sweep.
  const std::string file = ScenarioFile(args.scene);
  nlohmann::json scenario = nlohmann::json::parse(ReadFileOrThrow(file), nullptr, false);
  core::ThrowUnless(!scenario.is_discarded() && scenario.is_object(), file + ": not a JSON object");
  const TrialsRequest request = RequestFromArgs(args);
  PreparedTrials run = PrepareTrials(request, scenario, file);
  RunOptions& options = run.options;

  // Ctrl-C / SIGTERM: finish the running trials, write valid files, exit 130 / 143.
  StopOnSignals signals;
  options.stop = signals.flag();
  options.progress = stderr;
  options.progress_is_terminal = ::isatty(STDERR_FILENO) != 0;
  const std::vector<RunResult> results = RunSweep(options, run.points, run.factory);
  for (size_t k = 0; k < results.size(); ++k) {
    if (!run.points[k].folder.empty()) std::printf("\n%s\n", run.points[k].folder.c_str());
    std::fputs(FormatSummaryTable(results[k].summary).c_str(), stdout);
    PrintClearing(results[k].summary);
    if (signals.signal() != 0) continue;
    const std::string dir = PointFolder(options.out_dir, run.points[k]);
    const PointExtras extras = FinishTrialsPoint(request, options, dir);
    if (extras.snapshots) PrintSnapshots(*extras.snapshots, dir);
    if (extras.ranking) std::fputs(FormatRankTable(*extras.ranking).c_str(), stdout);
  }
  std::printf("results in %s/\n", options.out_dir.c_str());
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
  AddOutputFolder(app, &args->request.out, "Output folder (default binpick-trials)");
  app.add_option("--criteria", args->request.criteria,
                 "Ranking criteria A,B,...; every one picks from the same pile (paired)");
  app.add_option("--shard", args->request.shard, "Run only trials with index % K == I (I/K)");
  app.add_flag("--resume", args->request.resume, "Continue the run in --out, redoing unfinished trials");
  app.add_option("--set", args->sets,
                 "PATH=V1,V2,...: set a scenario value; several values sweep it")
      ->allow_extra_args(false);
  AddIntFlag(app, "--clear", sim::kDefaultClearFailures, &args->request.clear, NonNegative(),
             "Clear each pile: pick until the bin is empty or K picks in a row fail "
             "(--clear=K; default K " +
                 std::to_string(sim::kDefaultClearFailures) + ")");
  app.add_option("--planner", args->request.planners,
                 "Grasp source picking from the same piles as the criteria: dense-antipodal, "
                 "exec:COMMAND or NAME=exec:COMMAND (named NAME in records; repeatable)")
      ->allow_extra_args(false);
  AddNumberOption(app, "--planner-timeout", &args->request.planner_timeout_s, Above(0.0, "seconds"),
                  "Seconds an exec: planner may take to reply (default 30)");
  AddIntOption(app, "--planner-attempts", &args->request.planner_attempts, Positive(),
               "Grasps of a planner's reply executed per pick: after a failed attempt the "
               "next are tried on the state it left (default 1)");
  app.add_flag("--planner-log", args->request.planner_log,
               "Write each exec: planner's stderr tail (16 KiB) to "
               "DIR/planner_logs/<trial>_<name>.log");
  AddIntOption(app, "--snapshots", &args->request.snapshots, NonNegative(),
               "Keep PNG snapshots of the first K trials and of the first 2 failures of each "
               "outcome in DIR/snapshots/ (rendered after the run by replaying them)");
  app.add_flag("--replay", args->request.replay,
               "With --snapshots: also a 3D replay (replay.html) of each of those trials");
  AddIntOption(app, "--evaluate-all", &args->request.evaluate_all, NonNegative(),
               "Execute each criterion's K best grasps (deduplicated) from the same settled "
               "pile; score criteria offline (rank.json, binpick rank)");
  app.callback([args] { RunTrialsCommand(*args); });
}

}  // namespace
BINPICK_REGISTER_COMMAND(trials, "trials", "Monte-Carlo pick trials with paired criteria",
                         SetupTrials);
}  // namespace binpick::eval::cli
