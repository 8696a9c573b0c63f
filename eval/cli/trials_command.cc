// `binpick trials`: Monte-Carlo pick trials of a scenario, in parallel, with the paired
// comparison of ranking criteria (see eval/trial_runner.h and the README, "Trials").
//
// The runner, the statistics, resuming, sharding and sweeps are complete and tested
// (tests/eval/trial_runner_test.cc, with a deterministic stand-in trial). The one
// missing piece is the complete physical pick trial (issue 6): until PickTrialFactory()
// returns it, the command checks its options and then says plainly that it cannot run.
#include <unistd.h>

#include <cstdio>
#include <memory>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "core/errors.h"
#include "eval/cli/command_registry.h"
#include "eval/output_file.h"
#include "eval/summary.h"
#include "eval/trial_runner.h"

namespace binpick::eval::cli {
namespace {

struct TrialsArgs {
  std::string scenario;
  std::int64_t trials = -1;  // -1: the scenario's trials.count
  std::uint64_t seed = 0;
  bool seed_given = false;
  int threads = -1;  // -1: the scenario's trials.threads; 0: one per hardware thread
  std::string out = "binpick-trials";
  std::string criteria;  // "": the scenario's planner.criterion
  std::string shard = "0/1";
  bool resume = false;
  std::vector<std::string> sets;
};

/// The trial that settles one pile and lets every criterion pick from it. Null until the
/// complete pick trial exists; wiring it in is this one function.
TrialWorkerFactory PickTrialFactory() { return nullptr; }

/// The MuJoCo version written into records; set together with PickTrialFactory.
std::string MujocoVersionForRecords() { return ""; }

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

void RunTrialsCommand(const TrialsArgs& args) {
  // The scenario (as JSON: the trial's factory validates it) and the sweep.
  nlohmann::json scenario = nlohmann::json::object();
  if (!args.scenario.empty()) {
    const std::string text = ReadFileOrThrow(args.scenario);
    scenario = nlohmann::json::parse(text, nullptr, false);
    core::ThrowUnless(!scenario.is_discarded() && scenario.is_object(),
                      args.scenario + ": not a JSON object");
  }
  std::vector<SetOption> sets;
  for (const std::string& s : args.sets) sets.push_back(ParseSetOption(s));
  const std::vector<SweepPoint> points = SweepPoints(scenario, sets);

  RunOptions options;
  options.out_dir = args.out;
  options.scenario_file = args.scenario.empty() ? "scenarios/paper.json" : args.scenario;
  options.trials = args.trials >= 0 ? args.trials
                                    : ScenarioValue<std::int64_t>(scenario, "trials", "count", 200,
                                                                  args.scenario);
  options.seed = args.seed_given
                     ? args.seed
                     : ScenarioValue<std::uint64_t>(scenario, "trials", "seed", 1, args.scenario);
  int threads = args.threads >= 0
                    ? args.threads
                    : ScenarioValue<int>(scenario, "trials", "threads", 0, args.scenario);
  if (threads == 0) threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  options.threads = threads;
  options.criteria = ParseCriteriaList(
      args.criteria.empty()
          ? ScenarioValue<std::string>(scenario, "planner", "criterion", "paper", args.scenario)
          : args.criteria);
  options.shard = ParseShard(args.shard);
  options.resume = args.resume;
  core::ThrowUnless(options.trials >= 0, "--trials must be >= 0");
  core::ThrowUnless(options.threads >= 1, "--threads must be >= 0");

  const TrialWorkerFactory factory = PickTrialFactory();
  if (!factory) {
    throw std::runtime_error(
        "trials: this build of binpick has no complete pick trial yet (issue 6), so no trial "
        "can run; the options are valid and nothing was written");
  }
  options.mujoco_version = MujocoVersionForRecords();

  // Ctrl-C / SIGTERM: finish the running trials, write valid files, exit 130 / 143.
  StopOnSignals signals;
  options.stop = signals.flag();
  options.progress = stderr;
  options.progress_is_terminal = ::isatty(STDERR_FILENO) != 0;
  const std::vector<RunResult> results = RunSweep(options, points, factory);
  for (size_t k = 0; k < results.size(); ++k) {
    if (!points[k].folder.empty()) std::printf("\n%s\n", points[k].folder.c_str());
    std::fputs(FormatSummaryTable(results[k].summary).c_str(), stdout);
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
  app.add_option("--scenario", args->scenario, "Scenario file (default scenarios/paper.json)");
  app.add_option("--trials", args->trials,
                 "Trials N over all shards (default: scenario's trials.count)");
  app.add_option_function<std::uint64_t>(
      "--seed",
      [args](std::uint64_t seed) {
        args->seed = seed;
        args->seed_given = true;
      },
      "Master seed; trial i's randomness comes from (seed, i) alone");
  app.add_option("--threads", args->threads, "Threads (0: one per hardware thread)");
  app.add_option("--out", args->out, "Output folder (default binpick-trials)");
  app.add_option("--criteria", args->criteria,
                 "Ranking criteria A,B,...; every one picks from the same pile (paired)");
  app.add_option("--shard", args->shard, "Run only trials with index % K == I (I/K)");
  app.add_flag("--resume", args->resume, "Continue the run in --out, redoing unfinished trials");
  app.add_option("--set", args->sets,
                 "PATH=V1,V2,...: set a scenario value; several values sweep it")
      ->allow_extra_args(false);
  app.callback([args] { RunTrialsCommand(*args); });
}

}  // namespace
BINPICK_REGISTER_COMMAND(trials, "trials",
                         "Monte-Carlo pick trials with paired criteria (needs the complete pick "
                         "trial: not built yet)",
                         SetupTrials);
}  // namespace binpick::eval::cli
