#include "eval/run/run_folder.h"

#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <map>
#include <stdexcept>

#include "core/errors.h"
#include "eval/io/output_file.h"

namespace binpick::eval {
namespace {

namespace fs = std::filesystem;

bool Exists(const std::string& path) {
  std::error_code ec;
  return fs::exists(path, ec);
}

// The numbered complete lines of `text`; a cut-off last line (no newline) is not one.
template <typename Visit>
void ForEachCompleteLine(const std::string& text, Visit visit) {
  std::int64_t line_number = 0;
  for (size_t start = 0; start < text.size();) {
    const size_t end = text.find('\n', start);
    if (end == std::string::npos) break;
    ++line_number;
    if (end > start) visit(text.substr(start, end - start), line_number);
    start = end + 1;
  }
}

std::string Lines(const std::vector<TrialRecord>& records) {
  std::string lines;
  for (const TrialRecord& r : records) lines += TrialRecordToJsonLine(r) + "\n";
  return lines;
}

// Resume: run.json must describe the same run and shard as `info`.
void CheckSameRun(const RunInfo& earlier, const RunInfo& info, const std::string& dir) {
  const std::string mismatch = DescribeRunMismatch(earlier, info);
  core::ThrowUnless(mismatch.empty(), "trials: cannot resume '" + dir +
                                          "': it is a different run (" + mismatch + ")");
  core::ThrowUnless(
      earlier.shard_index == info.shard_index && earlier.shard_count == info.shard_count,
      "trials: cannot resume '" + dir + "': it holds shard " + std::to_string(earlier.shard_index) +
          "/" + std::to_string(earlier.shard_count));
}

}  // namespace

void RunFolder::FileCloser::operator()(std::FILE* file) const { std::fclose(file); }

RunFolder::RunFolder(std::string dir) : dir_(std::move(dir)) {}

RunFolder::~RunFolder() = default;

bool RunFolder::HasRunInfo() const { return Exists(RunFile()); }

bool RunFolder::HasSummary() const { return Exists(SummaryFile()); }

bool RunFolder::HoldsRun() const {
  std::error_code ec;
  return HasRunInfo() || (fs::exists(TrialsFile(), ec) && fs::file_size(TrialsFile(), ec) > 0);
}

void RunFolder::CheckWritable() const {
  std::error_code ec;
  const fs::path path = fs::absolute(fs::path(dir_), ec);
  if (fs::exists(path, ec)) {
    core::ThrowUnless(fs::is_directory(path, ec),
                      "trials: --out '" + dir_ + "' exists and is not a folder");
    const fs::path probe = path / (".binpick-write-probe-" + std::to_string(::getpid()));
    std::FILE* file = std::fopen(probe.c_str(), "wb");
    core::ThrowUnless(file != nullptr, "trials: output folder '" + dir_ +
                                           "' is not writable: " + std::strerror(errno));
    std::fclose(file);
    fs::remove(probe, ec);
    return;
  }
  // Create and remove the first missing folder of the path.
  fs::path missing = path;
  while (missing.has_parent_path() && missing.parent_path() != missing &&
         !fs::exists(missing.parent_path(), ec)) {
    missing = missing.parent_path();
  }
  core::ThrowUnless(fs::is_directory(missing.parent_path(), ec),
                    "trials: cannot create output folder '" + dir_ + "': '" +
                        missing.parent_path().string() + "' is not a folder");
  core::ThrowUnless(::mkdir(missing.c_str(), 0755) == 0,
                    "trials: cannot create output folder '" + dir_ + "': " + std::strerror(errno));
  ::rmdir(missing.c_str());
}

RunInfo RunFolder::ReadInfo() const { return ParseRunInfo(ReadFileOrThrow(RunFile()), RunFile()); }

std::vector<TrialRecord> RunFolder::ReadRecords(CutOff cut_off) const {
  const std::string path = TrialsFile();
  if (cut_off == CutOff::kError) return ParseTrialRecords(ReadFileOrThrow(path), path);
  std::vector<TrialRecord> records;
  if (!Exists(path)) return records;
  ForEachCompleteLine(ReadFileOrThrow(path), [&](const std::string& line, std::int64_t number) {
    records.push_back(ParseTrialRecordLine(line, path, number));
  });
  return records;
}

std::optional<nlohmann::json> RunFolder::ReadSummary() const {
  const std::string path = SummaryFile();
  if (!HasSummary()) return std::nullopt;
  nlohmann::json summary = nlohmann::json::parse(ReadFileOrThrow(path), nullptr, false);
  core::ThrowUnless(!summary.is_discarded(), path + ": not valid JSON");
  return summary;
}

std::vector<TrialRecord> RunFolder::Resume(const RunInfo& info, bool resume) const {
  if (!HoldsRun()) return {};
  core::ThrowUnless(resume, "trials: '" + dir_ +
                                "' already holds a run; pass --resume to continue it, or "
                                "choose another --out");
  core::ThrowUnless(HasRunInfo(), "trials: cannot resume '" + dir_ + "': run.json is missing");
  CheckSameRun(ReadInfo(), info, dir_);

  // The records of this shard's criteria, by trial; a trial without a line for every
  // criterion was cut off mid-way and is redone.
  const std::string path = TrialsFile();
  std::map<std::int64_t, std::vector<TrialRecord>> by_index;
  const auto keep = [&](const std::string& line, std::int64_t number) {
    TrialRecord r = ParseTrialRecordLine(line, path, number);
    const std::string where = path + ":" + std::to_string(number) + ": ";
    core::ThrowUnless(r.seed == info.seed && r.scenario_hash == info.scenario_hash,
                      where + "record of another run (seed " + std::to_string(r.seed) +
                          ", scenario hash " + r.scenario_hash + ")");
    if (r.index >= info.trials || !info.InShard(r.index)) return;
    if (std::find(info.criteria.begin(), info.criteria.end(), r.criterion) == info.criteria.end()) {
      return;
    }
    auto& group = by_index[r.index];
    for (const TrialRecord& other : group) {
      core::ThrowUnless(other.criterion != r.criterion, where + "trial " +
                                                            std::to_string(r.index) +
                                                            " criterion '" + r.criterion +
                                                            "' appears twice");
    }
    group.push_back(std::move(r));
  };
  if (Exists(path)) ForEachCompleteLine(ReadFileOrThrow(path), keep);
  std::vector<TrialRecord> kept;
  for (auto& [index, group] : by_index) {
    if (group.size() != info.criteria.size()) continue;
    for (TrialRecord& r : group) kept.push_back(std::move(r));
  }
  return kept;
}

void RunFolder::WriteInfo(const RunInfo& info) const {
  WriteFileAtomically(RunFile(), RunInfoToJson(info).dump(2) + "\n");
}

void RunFolder::Start(const RunInfo& info, std::vector<TrialRecord>* kept) {
  std::error_code ec;
  fs::create_directories(dir_, ec);
  if (ec) throw std::runtime_error("trials: cannot create '" + dir_ + "': " + ec.message());
  WriteInfo(info);
  SortRecords(*kept, info.criteria);
  WriteFileAtomically(TrialsFile(), Lines(*kept));
  append_.reset(std::fopen(TrialsFile().c_str(), "ab"));
  if (!append_) throw std::runtime_error("trials: cannot append to '" + TrialsFile() + "'");
}

void RunFolder::Append(const std::vector<TrialRecord>& trial) {
  const std::string block = Lines(trial);
  if (!append_) throw std::logic_error("RunFolder::Append before Start ('" + dir_ + "')");
  if (std::fwrite(block.data(), 1, block.size(), append_.get()) != block.size() ||
      std::fflush(append_.get()) != 0) {
    throw std::runtime_error("trials: writing '" + TrialsFile() + "' failed (disk full?)");
  }
}

nlohmann::ordered_json RunFolder::Finish(const RunInfo& info, std::vector<TrialRecord> records,
                                         const nlohmann::json& timing) {
  append_.reset();
  SortRecords(records, info.criteria);
  WriteFileAtomically(TrialsFile(), Lines(records));
  const nlohmann::ordered_json summary = Summarize(info, records, timing);
  WriteFileAtomically(SummaryFile(), summary.dump(2) + "\n");
  WriteFileAtomically(SummaryCsvFile(), SummaryToCsv(summary));
  return summary;
}

}  // namespace binpick::eval
