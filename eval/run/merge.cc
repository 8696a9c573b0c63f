#include "eval/run/merge.h"

#include <filesystem>
#include <map>

#include "core/errors.h"
#include "eval/io/output_file.h"
#include "eval/io/trial_record.h"
#include "eval/run/run_folder.h"
#include "eval/stats/summary.h"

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
  const RunFolder folder(dir);
  core::ThrowUnless(folder.HasRunInfo(), "merge: '" + dir + "' holds no run.json");
  Input input;
  input.dir = dir;
  input.info = folder.ReadInfo();
  input.records = folder.ReadRecords(RunFolder::CutOff::kError);
  // The inputs' timing is informative: a summary that is not JSON just has none.
  const std::string summary_path = folder.SummaryFile();
  std::error_code ec;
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
  RunFolder out(out_dir);
  std::error_code ec;
  core::ThrowUnless(!out.HasRunInfo() && !fs::exists(out.TrialsFile(), ec),
                    "merge: '" + out_dir + "' already holds a run");
  fs::create_directories(out_dir, ec);
  core::ThrowUnless(!ec, "merge: cannot create '" + out_dir + "': " + ec.message());

  nlohmann::json timing;
  timing["inputs"] = nlohmann::json::array();
  for (const Input& run : runs)
    timing["inputs"].push_back({{"dir", run.dir}, {"timing", run.timing}});
  out.WriteInfo(merged);
  return out.Finish(merged, std::move(records), timing);
}

}  // namespace binpick::eval
