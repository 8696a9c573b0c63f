// `binpick merge DIR... --out DIR`: the shards of one run (--shard I/K) merged into the
// files an unsharded run would have written. trials.jsonl, summary.json and
// summary.csv are then byte-identical to the unsharded run's apart from wall-clock keys
// (WallClockKeys); run.json is identical apart from scenario_file when the shards were
// given the scenario under different paths.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace binpick::eval {

/// Merges the run folders `inputs` into `out_dir` (created if missing).
///
/// Requirements, each checked before anything is written (core::InputError naming the
/// folder): every input has run.json and trials.jsonl; all are the same experiment
/// (seed, trials, criteria, scenario hash, --set overrides, versions: see
/// DescribeRunMismatch); together they hold every trial 0 .. N-1 exactly once with
/// every criterion (a missing trial names its index and the shard to --resume);
/// trials.jsonl has no cut-off line; out_dir holds no run yet. The inputs' shards need
/// not share K (0/2 merges with 1/4 and 3/4). Returns the merged summary; its "timing"
/// lists the inputs' timings.
nlohmann::ordered_json MergeRuns(const std::vector<std::string>& inputs,
                                 const std::string& out_dir);

}  // namespace binpick::eval
