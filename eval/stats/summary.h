// What a run was (run.json) and what it found (summary.json, summary.csv, the terminal
// table). Every number here is a function of the trial records alone, except the
// wall-clock keys (see trial_record.h: WallClockKeys), so summaries of the same trials
// are byte-identical whatever the thread count, sharding or resuming.
#pragma once

#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "eval/io/trial_record.h"

namespace binpick::eval {

/// The configuration that determines a run's results (written to DIR/run.json).
struct RunInfo {
  std::uint64_t seed = 1;
  std::int64_t trials = 0;             ///< N: trial indices 0 .. N-1 over all shards.
  std::vector<std::string> criteria;   ///< in the order given; comparisons follow it.
  std::int64_t shard_index = 0;        ///< I of --shard I/K.
  std::int64_t shard_count = 1;        ///< K; this run does the i with i % K == I.
  std::vector<std::string> overrides;  ///< the --set PATH=VALUE applied, in order.
  std::string scenario_file;           ///< as given (informative; not compared).
  nlohmann::json scenario;             ///< the scenario JSON after overrides.
  std::string scenario_hash;           ///< ScenarioHash(scenario).
  std::string binpick_version;
  std::string mujoco_version;

  /// Whether trial `index` belongs to this shard.
  bool InShard(std::int64_t index) const { return index % shard_count == shard_index; }
  /// How many of 0 .. trials-1 belong to this shard.
  std::int64_t TrialsInShard() const;
};

/// run.json: every field above; `scenario` in full.
nlohmann::ordered_json RunInfoToJson(const RunInfo& info);

/// Parses run.json text. Throws core::InputError naming `file` and the field.
RunInfo ParseRunInfo(const std::string& text, const std::string& file);

/// Describes the first difference that makes `b` a different experiment from `a`
/// (seed, trials, criteria, scenario hash, versions), ignoring the shard and the
/// scenario file name; empty if there is none.
std::string DescribeRunMismatch(const RunInfo& a, const RunInfo& b);

/// summary.json. `records` are complete trials only (every criterion of each index),
/// in any order. `timing` (wall-clock facts: threads, wall time, ...) is written
/// verbatim under "timing". Criteria with no trial have null rates and intervals.
nlohmann::ordered_json Summarize(const RunInfo& info, const std::vector<TrialRecord>& records,
                                 const nlohmann::json& timing);

/// summary.csv: the summary in long ("tidy") form, one row per number, columns
/// section,criterion,other,statistic,value; e.g. `criteria,paper,,wilson95.lo,0.93` and
/// `comparisons,paper,max_width,mcnemar_exact_p,0.21`. Nulls are empty cells.
std::string SummaryToCsv(const nlohmann::ordered_json& summary);

/// The short table printed on the terminal at the end of a run.
std::string FormatSummaryTable(const nlohmann::ordered_json& summary);

/// Sorts records by (index, position of the criterion in `criteria`): the order of the
/// final trials.jsonl.
void SortRecords(std::vector<TrialRecord>& records, const std::vector<std::string>& criteria);

// The run folder's files are written by RunFolder (eval/run/run_folder.h).

}  // namespace binpick::eval
