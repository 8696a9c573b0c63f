#include "eval/run/trial_runner.h"

#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstring>
#include <exception>
#include <filesystem>
#include <map>
#include <mutex>
#include <set>
#include <stdexcept>
#include <thread>

#include "core/errors.h"
#include "eval/io/output_file.h"
#include "eval/run/progress.h"
#include "eval/run/run_folder.h"

namespace binpick::eval {
namespace {

namespace fs = std::filesystem;

double NowSeconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

class StatelessWorker : public TrialWorker {
 public:
  explicit StatelessWorker(TrialFunction function) : function_(std::move(function)) {}
  std::vector<TrialRecord> Run(const TrialContext& context) override { return function_(context); }

 private:
  TrialFunction function_;
};

void ValidateOptions(const RunOptions& o) {
  core::ThrowUnless(!o.out_dir.empty(), "trials: --out must name a folder");
  core::ThrowUnless(o.trials >= 0,
                    "trials: --trials must be >= 0, got " + std::to_string(o.trials));
  core::ThrowUnless(o.threads >= 1,
                    "trials: --threads must be >= 1, got " + std::to_string(o.threads));
  core::ThrowUnless(!o.criteria.empty(), "trials: --criteria must name at least one criterion");
  core::ThrowUnless(
      std::set<std::string>(o.criteria.begin(), o.criteria.end()).size() == o.criteria.size(),
      "trials: --criteria names a criterion twice");
  core::ThrowUnless(o.shard.count >= 1 && o.shard.index >= 0 && o.shard.index < o.shard.count,
                    "trials: --shard must be I/K with 0 <= I < K, got " +
                        std::to_string(o.shard.index) + "/" + std::to_string(o.shard.count));
}

std::vector<TrialRecord> ErrorRecords(const std::vector<std::string>& criteria,
                                      const std::string& message) {
  std::vector<TrialRecord> records(criteria.size());
  for (size_t c = 0; c < criteria.size(); ++c) {
    records[c].criterion = criteria[c];
    records[c].outcome = kErrorOutcome;
    records[c].error = message.empty() ? "unknown error" : message;
  }
  return records;
}

// Runs one trial and completes its records; never throws for the trial's own failures.
std::vector<TrialRecord> RunOneTrial(TrialWorker& worker, const TrialContext& context,
                                     const RunInfo& info) {
  const double start = NowSeconds();
  std::vector<TrialRecord> records;
  try {
    records = worker.Run(context);
    if (records.size() != info.criteria.size()) {
      records = ErrorRecords(info.criteria, "trial returned " + std::to_string(records.size()) +
                                                " records for " +
                                                std::to_string(info.criteria.size()) + " criteria");
    }
    for (size_t c = 0; c < records.size(); ++c) {
      if (records[c].criterion.empty()) records[c].criterion = info.criteria[c];
      if (records[c].criterion != info.criteria[c] || records[c].outcome.empty()) {
        records = ErrorRecords(info.criteria, "trial returned record " + std::to_string(c) +
                                                  " with criterion '" + records[c].criterion +
                                                  "' and outcome '" + records[c].outcome +
                                                  "' for criterion '" + info.criteria[c] + "'");
        break;
      }
    }
  } catch (const std::exception& e) {
    records = ErrorRecords(info.criteria, e.what());
  } catch (...) {
    records = ErrorRecords(info.criteria, "unknown exception");
  }
  const double share = (NowSeconds() - start) / static_cast<double>(records.size());
  for (TrialRecord& r : records) {
    r.seed = context.seed;
    r.index = context.index;
    r.trial_seed = context.trial_seed;
    r.binpick_version = info.binpick_version;
    r.mujoco_version = info.mujoco_version;
    r.scenario_hash = info.scenario_hash;
    if (r.wall_time_s < 0.0) r.wall_time_s = share;
  }
  return records;
}

RunInfo MakeRunInfo(const RunOptions& options) {
  RunInfo info;
  info.seed = options.seed;
  info.trials = options.trials;
  info.criteria = options.criteria;
  info.shard_index = options.shard.index;
  info.shard_count = options.shard.count;
  info.overrides = options.overrides;
  info.scenario_file = options.scenario_file;
  info.scenario = options.scenario;
  info.scenario_hash = ScenarioHash(options.scenario);
  info.binpick_version = BINPICK_VERSION;
  info.mujoco_version = options.mujoco_version;
  return info;
}

std::vector<std::unique_ptr<TrialWorker>> MakeWorkers(const TrialWorkerFactory& factory,
                                                      const RunInfo& info, int threads) {
  std::vector<std::unique_ptr<TrialWorker>> workers;
  for (int t = 0; t < threads; ++t) {
    workers.push_back(factory(info.scenario, t));
    if (!workers.back()) throw std::runtime_error("trials: the trial factory made no worker");
  }
  return workers;
}

// The shard's trial indices that `kept` does not hold, in increasing order.
std::vector<std::int64_t> PendingTrials(const RunInfo& info, const std::vector<TrialRecord>& kept) {
  std::set<std::int64_t> done;
  for (const TrialRecord& r : kept) done.insert(r.index);
  std::vector<std::int64_t> pending;
  for (std::int64_t i = info.shard_index; i < info.trials; i += info.shard_count) {
    if (done.count(i) == 0) pending.push_back(i);
  }
  return pending;
}

// Runs `pending` on workers.size() threads until done, `stop` or a write failure (then
// rethrown once the running trials end); each trial's lines are appended to `folder` and
// its records to `records` as it ends. Returns the number of trials run.
std::int64_t RunPending(const RunInfo& info, const std::vector<std::int64_t>& pending,
                        const std::vector<std::unique_ptr<TrialWorker>>& workers,
                        const std::atomic<bool>* stop, RunFolder* folder,
                        ProgressReporter* progress, std::vector<TrialRecord>* records) {
  std::mutex mutex;
  std::atomic<size_t> next{0};
  std::atomic<bool> failed{false};
  std::exception_ptr failure;
  std::int64_t run_count = 0;
  auto work = [&](int thread) {
    try {
      while (!failed.load() && !(stop != nullptr && stop->load())) {
        const size_t k = next.fetch_add(1);
        if (k >= pending.size()) break;
        TrialContext context;
        context.seed = info.seed;
        context.index = pending[k];
        context.trial_seed = TrialSeed(info.seed, pending[k]);
        context.criteria = &info.criteria;
        context.scenario = &info.scenario;
        context.thread = thread;
        std::vector<TrialRecord> trial =
            RunOneTrial(*workers[static_cast<size_t>(thread)], context, info);
        const std::lock_guard<std::mutex> lock(mutex);
        folder->Append(trial);
        ++run_count;
        progress->TrialDone(trial);
        for (TrialRecord& r : trial) records->push_back(std::move(r));
      }
    } catch (...) {
      const std::lock_guard<std::mutex> lock(mutex);
      if (!failure) failure = std::current_exception();
      failed.store(true);
    }
  };
  std::vector<std::thread> pool;
  for (int t = 1; t < static_cast<int>(workers.size()); ++t) pool.emplace_back(work, t);
  work(0);
  for (std::thread& t : pool) t.join();
  progress->Finish();
  if (failure) std::rethrow_exception(failure);
  return run_count;
}

std::atomic<bool> g_signal_stop{false};
std::atomic<int> g_signal_number{0};

extern "C" void HandleStopSignal(int signal_number) {
  g_signal_number.store(signal_number);
  g_signal_stop.store(true);
  std::signal(signal_number, SIG_DFL);  // a second signal kills
}

bool IsJsonText(const std::string& text, nlohmann::json& value) {
  value = nlohmann::json::parse(text, nullptr, false);
  return !value.is_discarded();
}

std::string FolderName(size_t number, const std::vector<std::string>& assignments) {
  char prefix[24];
  std::snprintf(prefix, sizeof prefix, "%03zu", number);
  std::string name = prefix;
  for (const std::string& a : assignments) name += "_" + a;
  for (char& c : name) {
    const bool keep = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                      c == '.' || c == '-' || c == '_' || c == '=';
    if (!keep) c = '_';
  }
  if (name.size() > 120) name.resize(120);
  return name;
}

}  // namespace

TrialWorkerFactory StatelessTrials(TrialFunction function) {
  return [function](const nlohmann::json&, int) -> std::unique_ptr<TrialWorker> {
    return std::make_unique<StatelessWorker>(function);
  };
}

Shard ParseShard(const std::string& text) {
  const size_t slash = text.find('/');
  Shard shard;
  bool ok = slash != std::string::npos && slash > 0 && slash + 1 < text.size();
  if (ok) {
    try {
      size_t used_i = 0, used_k = 0;
      shard.index = std::stoll(text.substr(0, slash), &used_i);
      shard.count = std::stoll(text.substr(slash + 1), &used_k);
      ok = used_i == slash && used_k == text.size() - slash - 1;
    } catch (const std::exception&) {
      ok = false;
    }
  }
  ok = ok && shard.count >= 1 && shard.index >= 0 && shard.index < shard.count;
  core::ThrowUnless(ok, "--shard: expected I/K with integers 0 <= I < K, got '" + text + "'");
  return shard;
}

std::vector<std::string> ParseCriteriaList(const std::string& text) {
  std::vector<std::string> names;
  size_t start = 0;
  while (true) {
    const size_t comma = text.find(',', start);
    const std::string name =
        text.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    core::ThrowUnless(!name.empty(), "--criteria: empty criterion name in '" + text + "'");
    core::ThrowUnless(std::find(names.begin(), names.end(), name) == names.end(),
                      "--criteria: '" + name + "' appears twice in '" + text + "'");
    names.push_back(name);
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return names;
}

RunResult RunTrials(const RunOptions& options, const TrialWorkerFactory& factory) {
  ValidateOptions(options);
  const RunInfo info = MakeRunInfo(options);

  // 1. Before any work: the folder, and what an earlier run left in it.
  RunFolder folder(options.out_dir);
  folder.CheckWritable();
  std::vector<TrialRecord> kept = folder.Resume(info, options.resume);

  // 2. One worker per thread (validates the scenario), still before any file is written.
  const int threads = static_cast<int>(
      std::max<std::int64_t>(1, std::min<std::int64_t>(options.threads, info.TrialsInShard())));
  std::vector<std::unique_ptr<TrialWorker>> workers = MakeWorkers(factory, info, threads);

  // 3. The files: run.json, the kept trials; then the pending trials, appended as each
  // one ends.
  folder.Start(info, &kept);
  RunResult result;
  result.trials_resumed = static_cast<std::int64_t>(kept.size() / info.criteria.size());
  const std::vector<std::int64_t> pending = PendingTrials(info, kept);
  ProgressReporter progress(options.progress, options.progress_is_terminal,
                            options.progress_line_interval_s, info.TrialsInShard(), info.criteria);
  progress.AddResumed(kept);
  std::vector<TrialRecord> records = std::move(kept);
  const double start = NowSeconds();
  result.trials_run =
      RunPending(info, pending, workers, options.stop, &folder, &progress, &records);

  // 4. The final files: trials.jsonl sorted, summary.json, summary.csv.
  const double wall = NowSeconds() - start;
  nlohmann::json timing;
  timing["threads"] = threads;
  timing["wall_time_s"] = wall;
  timing["trials_run"] = result.trials_run;
  timing["trials_per_hour"] =
      wall > 0.0 ? 3600.0 * static_cast<double>(result.trials_run) / wall : 0.0;
  result.summary = folder.Finish(info, std::move(records), timing);
  result.stopped = !result.summary.at("complete").get<bool>();
  return result;
}

StopOnSignals::StopOnSignals() {
  g_signal_stop.store(false);
  g_signal_number.store(0);
  previous_int_ = std::signal(SIGINT, HandleStopSignal);
  previous_term_ = std::signal(SIGTERM, HandleStopSignal);
}

StopOnSignals::~StopOnSignals() {
  std::signal(SIGINT, previous_int_ == SIG_ERR ? SIG_DFL : previous_int_);
  std::signal(SIGTERM, previous_term_ == SIG_ERR ? SIG_DFL : previous_term_);
}

const std::atomic<bool>* StopOnSignals::flag() const { return &g_signal_stop; }

int StopOnSignals::signal() const { return g_signal_number.load(); }

SetOption ParseSetOption(const std::string& text) {
  const size_t equals = text.find('=');
  core::ThrowUnless(equals != std::string::npos && equals > 0 && equals + 1 < text.size(),
                    "--set: expected PATH=V1,V2,..., got '" + text + "'");
  SetOption option;
  option.path = text.substr(0, equals);
  const std::string values = text.substr(equals + 1);
  // Split at commas outside brackets, braces and double quotes.
  int depth = 0;
  bool quoted = false;
  size_t start = 0;
  for (size_t i = 0; i <= values.size(); ++i) {
    const char c = i < values.size() ? values[i] : ',';
    if (quoted) {
      if (c == '\\')
        ++i;
      else if (c == '"')
        quoted = false;
      continue;
    }
    if (c == '"') quoted = true;
    if (c == '[' || c == '{') ++depth;
    if (c == ']' || c == '}') --depth;
    if (c == ',' && depth == 0) {
      const std::string item = values.substr(start, i - start);
      core::ThrowUnless(!item.empty(), "--set: empty value in '" + text + "'");
      nlohmann::json value;
      option.values.push_back(IsJsonText(item, value) ? value : nlohmann::json(item));
      start = i + 1;
    }
  }
  core::ThrowUnless(depth == 0 && !quoted,
                    "--set: unbalanced brackets or quotes in '" + text + "'");
  return option;
}

void ApplySetValue(nlohmann::json& scenario, const std::string& path, const nlohmann::json& value) {
  nlohmann::json* node = &scenario;
  size_t i = 0;
  std::string walked;
  auto fail = [&](const std::string& what) -> void {
    throw core::InputError("--set " + path + ": " + what +
                           (walked.empty() ? "" : " at '" + walked + "'"));
  };
  if (path.empty()) fail("empty path");
  while (i < path.size()) {
    if (path[i] == '[') {
      const size_t close = path.find(']', i);
      if (close == std::string::npos || close == i + 1) fail("bad index");
      const std::string digits = path.substr(i + 1, close - i - 1);
      if (digits.find_first_not_of("0123456789") != std::string::npos)
        fail("bad index '" + digits + "'");
      const size_t index = std::stoul(digits);
      if (!node->is_array()) fail("not an array");
      if (index >= node->size())
        fail("index " + digits + " out of range (size " + std::to_string(node->size()) + ")");
      node = &(*node)[index];
      walked += "[" + digits + "]";
      i = close + 1;
      if (i < path.size() && path[i] == '.') ++i;
      continue;
    }
    size_t end = path.find_first_of(".[", i);
    if (end == std::string::npos) end = path.size();
    const std::string key = path.substr(i, end - i);
    if (key.empty()) fail("empty key");
    if (node->is_null()) *node = nlohmann::json::object();
    if (!node->is_object()) fail("not an object");
    node = &(*node)[key];
    walked += (walked.empty() ? "" : ".") + key;
    i = end;
    if (i < path.size() && path[i] == '.') ++i;
  }
  *node = value;
}

std::vector<SweepPoint> SweepPoints(const nlohmann::json& scenario,
                                    const std::vector<SetOption>& options) {
  std::vector<SweepPoint> points(1);
  points[0].scenario = scenario;
  bool sweep = false;
  for (const SetOption& option : options) {
    core::ThrowUnless(!option.values.empty(), "--set " + option.path + ": no value");
    if (option.values.size() > 1) sweep = true;
    std::vector<SweepPoint> next;
    for (const SweepPoint& point : points) {
      for (const nlohmann::json& value : option.values) {
        SweepPoint p = point;
        ApplySetValue(p.scenario, option.path, value);
        p.assignments.push_back(option.path + "=" + value.dump());
        next.push_back(std::move(p));
      }
    }
    points = std::move(next);
  }
  if (sweep) {
    for (size_t k = 0; k < points.size(); ++k)
      points[k].folder = FolderName(k, points[k].assignments);
  }
  return points;
}

std::vector<RunResult> RunSweep(const RunOptions& base, const std::vector<SweepPoint>& points,
                                const TrialWorkerFactory& factory) {
  // Every point's scenario is checked (one worker each) before the first trial runs.
  if (points.size() > 1) {
    for (const SweepPoint& point : points) factory(point.scenario, 0);
  }
  std::vector<RunResult> results;
  nlohmann::ordered_json sweep;
  sweep["points"] = nlohmann::ordered_json::array();
  for (const SweepPoint& point : points) {
    if (base.stop != nullptr && base.stop->load()) break;
    RunOptions options = base;
    options.scenario = point.scenario;
    options.overrides.insert(options.overrides.end(), point.assignments.begin(),
                             point.assignments.end());
    if (!point.folder.empty()) options.out_dir = base.out_dir + "/" + point.folder;
    results.push_back(RunTrials(options, factory));
    nlohmann::ordered_json entry;
    entry["assignments"] = point.assignments;
    entry["folder"] = point.folder;
    entry["complete"] = results.back().summary.at("complete");
    nlohmann::ordered_json criteria = nlohmann::ordered_json::object();
    for (const auto& item : results.back().summary.at("criteria").items()) {
      nlohmann::ordered_json c;
      for (const char* key : {"trials", "successes", "success_rate", "wilson95"})
        c[key] = item.value().at(key);
      criteria[item.key()] = c;
    }
    entry["criteria"] = criteria;
    sweep["points"].push_back(entry);
  }
  if (points.size() > 1) WriteFileAtomically(base.out_dir + "/sweep.json", sweep.dump(2) + "\n");
  return results;
}

}  // namespace binpick::eval
