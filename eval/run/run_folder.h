// One run folder DIR and its files; the only code that knows their names and how they
// are read, checked and written:
//   run.json       the configuration (RunInfo), written before the first trial.
//   trials.jsonl   one line per trial and criterion (trial_record.h), appended and
//                  flushed as each trial ends, rewritten sorted when the run finishes.
//   summary.json, summary.csv   written when the run finishes (summary.h).
//   rank.json      --evaluate-all runs: the offline ranking (offline_ranking.h).
//
// Lifecycle of a run: CheckWritable, then Resume (the complete trials an earlier run
// left) or nothing, Start (run.json, the kept trials), Append per trial, Finish. Readers
// (merge, rank, report, snapshots) use ReadInfo, ReadRecords and ReadSummary.
#pragma once

#include <cstdio>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "eval/io/trial_record.h"
#include "eval/stats/summary.h"

namespace binpick::eval {

class RunFolder {
 public:
  /// A cut-off last line of trials.jsonl (no final newline: a process killed while writing
  /// it, or a run still going).
  enum class CutOff {
    kError,  ///< core::InputError; a missing trials.jsonl is one too.
    kDrop,   ///< the line is left out; a missing trials.jsonl holds no records.
  };

  explicit RunFolder(std::string dir);
  ~RunFolder();
  RunFolder(const RunFolder&) = delete;
  RunFolder& operator=(const RunFolder&) = delete;

  const std::string& dir() const { return dir_; }
  std::string RunFile() const { return dir_ + "/run.json"; }
  std::string TrialsFile() const { return dir_ + "/trials.jsonl"; }
  std::string SummaryFile() const { return dir_ + "/summary.json"; }
  std::string SummaryCsvFile() const { return dir_ + "/summary.csv"; }
  std::string RankFile() const { return dir_ + "/rank.json"; }

  /// Whether run.json exists.
  bool HasRunInfo() const;
  /// Whether summary.json exists.
  bool HasSummary() const;
  /// Whether DIR holds a run: run.json, or a non-empty trials.jsonl.
  bool HoldsRun() const;

  /// DIR is a folder that can be written now, or can be created: tried for real
  /// (permission bits say nothing to root, nor about read-only mounts), leaving nothing
  /// behind. Throws core::InputError naming DIR ("trials: ..." messages).
  void CheckWritable() const;

  /// run.json. Throws core::InputError naming the file and the field.
  RunInfo ReadInfo() const;
  /// Every record of trials.jsonl in file order (empty lines skipped). Throws
  /// core::InputError naming the file, the line number and the field of a malformed line.
  std::vector<TrialRecord> ReadRecords(CutOff cut_off) const;
  /// summary.json, or nullopt if there is none. Throws core::InputError naming the file
  /// when it is not JSON.
  std::optional<nlohmann::json> ReadSummary() const;

  /// --resume: the trials of `info`'s shard that an earlier run in DIR completed (a line
  /// for every criterion), in file order; trials cut off mid-way are left out (to be
  /// redone). Empty when DIR holds no run. Throws core::InputError when DIR holds a run
  /// and `resume` is false, when run.json is missing or describes another run or shard,
  /// and naming the file and line for a malformed line, a record of another run or a
  /// criterion twice in one trial.
  std::vector<TrialRecord> Resume(const RunInfo& info, bool resume) const;

  /// Writes run.json atomically (DIR must exist). Throws std::runtime_error naming it.
  void WriteInfo(const RunInfo& info) const;
  /// Creates DIR, writes run.json and trials.jsonl holding `kept` (sorted by
  /// SortRecords), and opens trials.jsonl for Append. Throws std::runtime_error naming
  /// the folder or file it cannot write.
  void Start(const RunInfo& info, std::vector<TrialRecord>* kept);
  /// Appends one trial's lines and flushes them. Not thread-safe: callers serialise.
  /// Throws std::runtime_error naming trials.jsonl when the write fails.
  void Append(const std::vector<TrialRecord>& trial);
  /// Closes appends; rewrites trials.jsonl sorted and writes summary.json and
  /// summary.csv, each atomically. `timing` goes verbatim under the summary's "timing".
  /// Returns the summary.
  nlohmann::ordered_json Finish(const RunInfo& info, std::vector<TrialRecord> records,
                                const nlohmann::json& timing);

 private:
  struct FileCloser {
    void operator()(std::FILE* file) const;
  };
  std::string dir_;
  std::unique_ptr<std::FILE, FileCloser> append_;
};

}  // namespace binpick::eval
