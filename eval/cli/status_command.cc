// `binpick status DIR... [--json]`: how far the shard folders of one `binpick trials
// --shard I/K` run have got, so that a cluster user knows which array indices to
// resubmit (each with --resume) before `binpick merge`.
//
// Works on folders of a running shard too: its trials.jsonl is in completion order and
// may end in a cut-off line, which is not counted (the shard's --resume redoes it).
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <map>
#include <memory>
#include <set>
#include <string>
#include <vector>

#include "core/errors.h"
#include "eval/cli/command_registry.h"
#include "eval/io/output_file.h"
#include "eval/io/trial_record.h"
#include "eval/stats/summary.h"

namespace binpick::eval::cli {
namespace {

namespace fs = std::filesystem;

struct ShardState {
  std::string dir;
  RunInfo info;
  std::int64_t done = 0;  // trials of the shard with a line for every criterion
  std::int64_t missing() const { return info.TrialsInShard() - done; }
  bool finished() const { return missing() == 0; }
};

// Records of DIR/trials.jsonl, without a cut-off last line; none if there is no file yet.
std::vector<TrialRecord> ReadCompleteLines(const std::string& dir) {
  const std::string path = dir + "/trials.jsonl";
  std::error_code ec;
  if (!fs::exists(path, ec)) return {};
  std::string text = ReadFileOrThrow(path);
  text.erase(text.find_last_of('\n') == std::string::npos ? 0 : text.find_last_of('\n') + 1);
  return ParseTrialRecords(text, path);
}

ShardState ReadShard(const std::string& dir) {
  ShardState shard;
  shard.dir = dir;
  const std::string run_path = dir + "/run.json";
  std::error_code ec;
  core::ThrowUnless(fs::exists(run_path, ec), "status: '" + dir + "' holds no run.json");
  shard.info = ParseRunInfo(ReadFileOrThrow(run_path), run_path);
  std::map<std::int64_t, std::set<std::string>> criteria_of;  // index -> criteria seen
  for (const TrialRecord& r : ReadCompleteLines(dir)) {
    core::ThrowUnless(r.index >= 0 && r.index < shard.info.trials && shard.info.InShard(r.index),
                      "status: '" + dir + "' holds trial " + std::to_string(r.index) +
                          ", outside its shard");
    criteria_of[r.index].insert(r.criterion);
  }
  for (const auto& entry : criteria_of) {
    if (entry.second.size() == shard.info.criteria.size()) ++shard.done;
  }
  return shard;
}

// The run's state: every folder, and the shards of K that no folder holds (when all
// folders share K; otherwise the trials no folder covers are only counted).
nlohmann::ordered_json Status(const std::vector<ShardState>& shards) {
  const RunInfo& first = shards.front().info;
  nlohmann::ordered_json j;
  j["seed"] = first.seed;
  j["trials"] = first.trials;
  j["criteria"] = first.criteria;
  j["shards"] = nlohmann::ordered_json::array();
  std::set<std::int64_t> resubmit;
  bool same_k = true;
  for (const ShardState& s : shards) {
    j["shards"].push_back({{"dir", s.dir},
                           {"shard", {{"index", s.info.shard_index}, {"count", s.info.shard_count}}},
                           {"trials", s.info.TrialsInShard()},
                           {"done", s.done},
                           {"missing", s.missing()},
                           {"finished", s.finished()}});
    if (!s.finished()) resubmit.insert(s.info.shard_index);
    same_k = same_k && s.info.shard_count == first.shard_count;
  }
  std::int64_t uncovered = 0;
  std::set<std::int64_t> absent;  // shard indices of K that no folder holds
  for (std::int64_t i = 0; i < first.trials; ++i) {
    bool covered = false;
    for (const ShardState& s : shards) covered = covered || s.info.InShard(i);
    if (covered) continue;
    ++uncovered;
    if (same_k) absent.insert(i % first.shard_count);
  }
  j["absent_shards"] = absent;
  j["uncovered_trials"] = uncovered;
  resubmit.insert(absent.begin(), absent.end());
  j["resubmit"] = same_k ? nlohmann::ordered_json(resubmit) : nlohmann::ordered_json(nullptr);
  bool finished = uncovered == 0;
  for (const ShardState& s : shards) finished = finished && s.finished();
  j["finished"] = finished;
  return j;
}

std::string JoinIndices(const nlohmann::ordered_json& indices) {
  std::string s;
  for (const auto& i : indices) s += (s.empty() ? "" : ",") + std::to_string(i.get<std::int64_t>());
  return s;
}

void PrintStatus(const nlohmann::ordered_json& j) {
  std::printf("%-7s %9s %8s  %-10s %s\n", "shard", "done", "missing", "state", "folder");
  for (const auto& s : j.at("shards")) {
    const std::string shard = std::to_string(s["shard"]["index"].get<std::int64_t>()) + "/" +
                              std::to_string(s["shard"]["count"].get<std::int64_t>());
    const std::string done = std::to_string(s["done"].get<std::int64_t>()) + "/" +
                             std::to_string(s["trials"].get<std::int64_t>());
    std::printf("%-7s %9s %8lld  %-10s %s\n", shard.c_str(), done.c_str(),
                static_cast<long long>(s["missing"].get<std::int64_t>()),
                s["finished"].get<bool>() ? "finished" : "unfinished",
                s["dir"].get<std::string>().c_str());
  }
  if (!j["absent_shards"].empty()) {
    std::printf("no folder holds shards %s (%lld trials)\n",
                JoinIndices(j["absent_shards"]).c_str(),
                static_cast<long long>(j["uncovered_trials"].get<std::int64_t>()));
  } else if (j["uncovered_trials"].get<std::int64_t>() > 0) {
    std::printf("no folder covers %lld trials\n",
                static_cast<long long>(j["uncovered_trials"].get<std::int64_t>()));
  }
  if (j["finished"].get<bool>()) {
    std::printf("finished: all %lld trials done; merge the folders\n",
                static_cast<long long>(j["trials"].get<std::int64_t>()));
  } else if (j["resubmit"].is_array()) {
    std::printf("resubmit array indices %s (they resume)\n", JoinIndices(j["resubmit"]).c_str());
  }
}

struct StatusArgs {
  std::vector<std::string> dirs;
  bool json = false;
};

void RunStatus(const StatusArgs& args) {
  std::vector<ShardState> shards;
  for (const std::string& dir : args.dirs) shards.push_back(ReadShard(dir));
  for (const ShardState& s : shards) {
    const std::string mismatch = DescribeRunMismatch(shards.front().info, s.info);
    core::ThrowUnless(mismatch.empty(), "status: '" + s.dir + "' is a different run from '" +
                                            shards.front().dir + "' (" + mismatch + ")");
  }
  const nlohmann::ordered_json status = Status(shards);
  if (args.json) {
    std::printf("%s\n", status.dump(2).c_str());
  } else {
    PrintStatus(status);
  }
}

void SetupStatus(CLI::App& app) {
  auto args = std::make_shared<StatusArgs>();
  app.add_option("dirs", args->dirs, "Run folders of the shards (each with run.json)")
      ->required();
  app.add_flag("--json", args->json, "Print the status as JSON");
  app.callback([args] { RunStatus(*args); });
}

}  // namespace
BINPICK_REGISTER_COMMAND(status, "status",
                         "Trials done and missing per shard folder, and the array indices to "
                         "resubmit",
                         SetupStatus);
}  // namespace binpick::eval::cli
