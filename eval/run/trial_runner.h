// The Monte-Carlo trial runner: trials in parallel, one worker (later one mjData) per
// thread, each trial's randomness from (seed, index) alone, every criterion picking from
// the same trial (a paired design), each trial's lines appended to DIR/trials.jsonl and
// flushed as soon as it ends, and resumable after a crash or kill.
//
// What runs a trial is abstract (TrialWorker); the runner knows nothing of physics.
//
// Files in DIR (see the README, "Trials"):
//   run.json       the configuration (written before the first trial).
//   trials.jsonl   one line per trial and criterion. During a run, lines appear in
//                  completion order; when the run ends (or is stopped) the file is
//                  rewritten sorted by (index, criterion order), so the final file is
//                  byte-identical whatever the thread count, apart from wall-clock keys.
//   summary.json, summary.csv   see summary.h.
#pragma once

#include <atomic>
#include <csignal>
#include <cstdint>
#include <cstdio>
#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "eval/stats/summary.h"
#include "eval/io/trial_record.h"

namespace binpick::eval {

/// What a trial function is given.
struct TrialContext {
  std::uint64_t seed = 0;        ///< the run's master seed.
  std::int64_t index = 0;        ///< the trial index.
  std::uint64_t trial_seed = 0;  ///< TrialSeed(seed, index): seed every stream from this.
  const std::vector<std::string>* criteria = nullptr;  ///< every criterion, in order.
  const nlohmann::json* scenario = nullptr;            ///< after --set overrides.
  int thread = 0;                                      ///< the worker's thread, 0-based.
};

/// Runs trials on one thread; owns that thread's state (e.g. its mjData). One trial:
/// returns one record per criterion, in context.criteria's order, each with at least
/// `criterion` (or empty: the runner fills it in) and `outcome`. The runner fills seed,
/// index, trial_seed, versions and scenario_hash, and wall_time_s when it is negative
/// (with the trial's wall time divided by the number of criteria). Results must depend
/// only on the context (never on the thread or on earlier trials). A throw is recorded
/// as outcome kErrorOutcome for every criterion, with the message, and the run goes on.
class TrialWorker {
 public:
  virtual ~TrialWorker() = default;
  virtual std::vector<TrialRecord> Run(const TrialContext& context) = 0;
};

/// Makes the worker of thread `thread` for a run on `scenario`. Called for every thread
/// on the calling thread before any file is written, so a bad scenario (core::InputError)
/// fails the run without output.
using TrialWorkerFactory =
    std::function<std::unique_ptr<TrialWorker>(const nlohmann::json& scenario, int thread)>;

/// A trial function that needs no per-thread state.
using TrialFunction = std::function<std::vector<TrialRecord>(const TrialContext&)>;

/// A factory whose workers all call `function` (which must be thread-safe).
TrialWorkerFactory StatelessTrials(TrialFunction function);

/// --shard I/K: this run does the trials with index % K == I (strided, so that every
/// shard gets a balanced mix of early and late indices and a partial shard still samples
/// the whole range).
struct Shard {
  std::int64_t index = 0;
  std::int64_t count = 1;
};

/// Parses "I/K" (0 <= I < K). Throws core::InputError naming the option and the value.
Shard ParseShard(const std::string& text);

/// Parses "A,B,..." into distinct non-empty names. Throws core::InputError.
std::vector<std::string> ParseCriteriaList(const std::string& text);

struct RunOptions {
  std::string out_dir;                                 ///< created if missing (with its parents).
  std::string scenario_file;                           ///< informative (run.json); not hashed.
  nlohmann::json scenario = nlohmann::json::object();  ///< after overrides.
  std::vector<std::string> overrides;  ///< the PATH=VALUE already applied, for run.json.
  std::int64_t trials = 200;           ///< N, over all shards; >= 0.
  std::uint64_t seed = 1;
  int threads = 1;                    ///< >= 1.
  std::vector<std::string> criteria;  ///< >= 1 distinct names.
  Shard shard;
  bool resume = false;         ///< continue DIR's run: keep its complete trials, redo the rest.
  std::string mujoco_version;  ///< written into every record.
  /// Polled between trials; when it becomes true, no new trial starts, running ones
  /// finish, and the files are completed as for a finished run (summary "complete":
  /// false). May be null.
  const std::atomic<bool>* stop = nullptr;
  std::FILE* progress = nullptr;           ///< progress output (stderr); null: silent.
  bool progress_is_terminal = false;       ///< redraw a bar, else print periodic lines.
  double progress_line_interval_s = 30.0;  ///< between plain lines when not a terminal.
};

struct RunResult {
  nlohmann::ordered_json summary;
  std::int64_t trials_run = 0;      ///< trials executed by this call.
  std::int64_t trials_resumed = 0;  ///< complete trials kept from DIR's earlier run.
  bool stopped = false;             ///< `stop` ended the run before the shard completed.
};

/// Runs the trials of `options.shard` and writes DIR's files.
///
/// Errors before any trial runs (nothing written): core::InputError for bad options
/// (threads < 1, trials < 0, no criteria, a bad shard), an unwritable or uncreatable
/// DIR, an existing run in DIR without `resume`, or with `resume` a DIR whose run.json
/// differs (seed, trials, criteria, scenario hash, shard, versions); whatever the factory
/// throws. A line of trials.jsonl that is cut off (no final newline: the process was
/// killed while writing it) is discarded and its trial redone; any other malformed line
/// is an error. A failure to write trials.jsonl during the run stops it and throws
/// std::runtime_error after the running trials end.
RunResult RunTrials(const RunOptions& options, const TrialWorkerFactory& factory);

/// While alive, SIGINT and SIGTERM set stop flag() instead of killing the process; a
/// second signal gets the default action (so a second Ctrl-C kills at once). Restores
/// the previous handlers when destroyed. One instance at a time.
class StopOnSignals {
 public:
  StopOnSignals();
  ~StopOnSignals();
  StopOnSignals(const StopOnSignals&) = delete;
  StopOnSignals& operator=(const StopOnSignals&) = delete;
  const std::atomic<bool>* flag() const;
  /// The signal that set the flag, or 0.
  int signal() const;

 private:
  using Handler = void (*)(int);
  Handler previous_int_ = nullptr;
  Handler previous_term_ = nullptr;
};

/// --set PATH=V1,V2,...: a scenario value and the values to give it. PATH is dotted
/// keys with optional [i] indices, e.g. `sensor.diodes` or `workpieces[0].count`;
/// each value is parsed as JSON when it is valid JSON (numbers, true, [1,2], {"a":1})
/// and taken as a string otherwise. Values are split at commas outside brackets,
/// braces and quotes.
struct SetOption {
  std::string path;
  std::vector<nlohmann::json> values;  ///< at least one.
};

/// Parses one --set argument. Throws core::InputError naming the argument.
SetOption ParseSetOption(const std::string& text);

/// Sets `path` in `scenario` to `value`. Missing object keys are created (the scenario
/// loader then rejects keys it does not know); array indices must exist. Throws
/// core::InputError naming the path when it runs through a non-object / non-array or
/// an index out of range.
void ApplySetValue(nlohmann::json& scenario, const std::string& path, const nlohmann::json& value);

/// One point of a sweep: a value for every --set option, in option order.
struct SweepPoint {
  std::vector<std::string> assignments;  ///< "PATH=VALUE" (VALUE as compact JSON).
  nlohmann::json scenario;               ///< the scenario with them applied.
  std::string folder;                    ///< sub-folder name of DIR, "" if no sweep.
};

/// The Cartesian product of the options' values, the first option varying slowest.
/// With no option, or when every option has a single value, one point whose folder is
/// "" (the run writes straight into DIR). Otherwise each point gets the folder
/// "NNN_PATH=VALUE_PATH=VALUE..." (NNN = point number from 000; characters other than
/// letters, digits and ".-_=" become '_'; cut to 120 characters).
std::vector<SweepPoint> SweepPoints(const nlohmann::json& scenario,
                                    const std::vector<SetOption>& options);

/// Runs every point of a sweep (each into DIR/<folder>, each resumable) and, if there is
/// more than one point, writes DIR/sweep.json: for every point its assignments, folder,
/// and every criterion's trials, successes, success_rate and wilson95. Stops after the
/// current point when `base.stop` is set. Returns the runs' results in point order.
std::vector<RunResult> RunSweep(const RunOptions& base, const std::vector<SweepPoint>& points,
                                const TrialWorkerFactory& factory);

}  // namespace binpick::eval
