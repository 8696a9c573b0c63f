#include "eval/run/merge.h"

#include <filesystem>
#include <map>

#include "core/errors.h"
#include "eval/io/output_file.h"
#include "eval/stats/summary.h"
#include "eval/io/trial_record.h"

namespace binpick::eval {
namespace {

namespace fs = std::filesystem;

struct Input {
  std::string dir;
  RunInfo info;
  std::vector<TrialRecord> records;
  nlohmann::json timing;
};

Input ReadInput(const std::string& dir) {
  Input input;
  input.dir = dir;
  const std::string run_path = dir + "/run.json";
  const std::string trials_path = dir + "/trials.jsonl";
  std::error_code ec;
  core::ThrowUnless(fs::exists(run_path, ec), "merge: '" + dir + "' holds no run.json");
  input.info = ParseRunInfo(ReadFileOrThrow(run_path), run_path);
  input.records = ParseTrialRecords(ReadFileOrThrow(trials_path), trials_path);
  const std::string summary_path = dir + "/summary.json";
  if (fs::exists(summary_path, ec)) {
    const nlohmann::json summary =
        nlohmann::json::parse(ReadFileOrThrow(summary_path), nullptr, false);
    if (summary.is_object() && summary.contains("timing")) input.timing = summary["timing"];
  }
  return input;
}

}  // namespace

nlohmann::ordered_json MergeRuns(const std::vector<std::string>& inputs,
                                 const std::string& out_dir) {
  core::ThrowUnless(!inputs.empty(), "merge: name at least one run folder");
  std::vector<Input> runs;
  for (const std::string& dir : inputs) runs.push_back(ReadInput(dir));

  // One experiment: the first input's configuration, unsharded.
  RunInfo merged = runs.front().info;
  merged.shard_index = 0;
  merged.shard_count = 1;
  for (const Input& run : runs) {
    const std::string mismatch = DescribeRunMismatch(merged, run.info);
    core::ThrowUnless(mismatch.empty(), "merge: '" + run.dir + "' is a different run from '" +
                                            runs.front().dir + "' (" + mismatch + ")");
  }

  // Every trial exactly once, with every criterion.
  std::map<std::int64_t, std::map<std::string, std::string>> seen;  // index -> criterion -> dir
  std::vector<TrialRecord> records;
  for (Input& run : runs) {
    for (TrialRecord& r : run.records) {
      core::ThrowUnless(r.index < merged.trials && run.info.InShard(r.index),
                        "merge: '" + run.dir + "' holds trial " + std::to_string(r.index) +
                            ", outside its shard");
      auto& by_criterion = seen[r.index];
      const auto it = by_criterion.find(r.criterion);
      core::ThrowUnless(it == by_criterion.end(),
                        "merge: trial " + std::to_string(r.index) + " criterion '" + r.criterion +
                            "' is in both '" + (it == by_criterion.end() ? "" : it->second) +
                            "' and '" + run.dir + "'");
      by_criterion[r.criterion] = run.dir;
      records.push_back(std::move(r));
    }
  }
  for (std::int64_t i = 0; i < merged.trials; ++i) {
    const auto it = seen.find(i);
    if (it != seen.end() && it->second.size() == merged.criteria.size()) continue;
    std::string owner;
    for (const Input& run : runs) {
      if (run.info.InShard(i)) owner = run.dir;
    }
    throw core::InputError(
        "merge: trial " + std::to_string(i) + " is missing" +
        (owner.empty() ? std::string(" (no input folder covers it: a shard is missing)")
                       : " from '" + owner + "' (finish it with binpick trials --resume)"));
  }

  // The output folder: new, or empty of runs.
  std::error_code ec;
  core::ThrowUnless(
      !fs::exists(out_dir + "/run.json", ec) && !fs::exists(out_dir + "/trials.jsonl", ec),
      "merge: '" + out_dir + "' already holds a run");
  fs::create_directories(out_dir, ec);
  core::ThrowUnless(!ec, "merge: cannot create '" + out_dir + "': " + ec.message());

  nlohmann::json timing;
  timing["inputs"] = nlohmann::json::array();
  for (const Input& run : runs)
    timing["inputs"].push_back({{"dir", run.dir}, {"timing", run.timing}});
  WriteFileAtomically(out_dir + "/run.json", RunInfoToJson(merged).dump(2) + "\n");
  return WriteRunOutputs(out_dir, merged, std::move(records), timing);
}

}  // namespace binpick::eval
