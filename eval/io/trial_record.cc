#include "eval/io/trial_record.h"

#include <algorithm>
#include <cstdio>

#include "core/errors.h"
#include "sim/pick/outcome.h"

namespace binpick::eval {
namespace {

using OrderedJson = nlohmann::ordered_json;

OrderedJson OptionalNumber(const std::optional<double>& value) {
  return value ? OrderedJson(*value) : OrderedJson(nullptr);
}

class LineReader {
 public:
  LineReader(const nlohmann::json& j, const std::string& file, std::int64_t line)
      : j_(j), where_(file + ":" + std::to_string(line)) {}

  const nlohmann::json& Field(const char* key) const {
    const auto it = j_.find(key);
    if (it == j_.end()) Fail(key, "missing");
    return *it;
  }
  [[noreturn]] void Fail(const char* key, const std::string& what) const {
    throw core::InputError(where_ + ": " + key + ": " + what);
  }
  std::uint64_t Unsigned(const char* key) const {
    const auto& v = Field(key);
    if (!v.is_number_unsigned()) Fail(key, "expected a non-negative integer, got " + v.dump());
    return v.get<std::uint64_t>();
  }
  std::int64_t Integer(const char* key) const {
    const auto& v = Field(key);
    if (!v.is_number_integer()) Fail(key, "expected an integer, got " + v.dump());
    return v.get<std::int64_t>();
  }
  double Number(const char* key) const {
    const auto& v = Field(key);
    if (!v.is_number()) Fail(key, "expected a number, got " + v.dump());
    return v.get<double>();
  }
  std::optional<double> NumberOrNull(const char* key) const {
    const auto& v = Field(key);
    if (v.is_null()) return std::nullopt;
    return Number(key);
  }
  std::string String(const char* key) const {
    const auto& v = Field(key);
    if (!v.is_string()) Fail(key, "expected a string, got " + v.dump());
    return v.get<std::string>();
  }
  std::string StringOrNull(const char* key) const {
    const auto& v = Field(key);
    if (v.is_null()) return "";
    return String(key);
  }

 private:
  const nlohmann::json& j_;
  std::string where_;
};

void StripInPlace(nlohmann::json& j) {
  if (j.is_object()) {
    for (const std::string& key : WallClockKeys()) j.erase(key);
    for (auto& item : j.items()) StripInPlace(item.value());
  } else if (j.is_array()) {
    for (auto& item : j) StripInPlace(item);
  }
}

}  // namespace

const std::vector<std::string>& KnownOutcomes() {
  static const std::vector<std::string> outcomes = [] {
    std::vector<std::string> names;
    for (sim::PickOutcome o : sim::kAllPickOutcomes) names.emplace_back(sim::PickOutcomeName(o));
    names.emplace_back(kErrorOutcome);
    return names;
  }();
  return outcomes;
}

std::string TrialRecordToJsonLine(const TrialRecord& r) {
  OrderedJson j;
  j["seed"] = r.seed;
  j["index"] = r.index;
  j["trial_seed"] = r.trial_seed;
  j["criterion"] = r.criterion;
  j["outcome"] = r.outcome;
  j["slip_mm"] = OptionalNumber(r.slip_mm);
  j["slip_deg"] = OptionalNumber(r.slip_deg);
  j["points"] = r.points;
  j["sensing_time_s"] = r.sensing_time_s;
  j["planning_time_s"] = r.planning_time_s;
  if (r.planning_cpu_time_s) j["planning_cpu_time_s"] = *r.planning_cpu_time_s;
  j["simulated_time_s"] = r.simulated_time_s;
  j["wall_time_s"] = r.wall_time_s;
  j["grasp_type"] = r.grasp_type.empty() ? OrderedJson(nullptr) : OrderedJson(r.grasp_type);
  j["grasp_score"] = OptionalNumber(r.grasp_score);
  j["binpick_version"] = r.binpick_version;
  j["mujoco_version"] = r.mujoco_version;
  j["scenario_hash"] = r.scenario_hash;
  j["error"] = r.error.empty() ? OrderedJson(nullptr) : OrderedJson(r.error);
  if (!r.details.is_null()) j["details"] = OrderedJson(r.details);  // keys stay sorted
  return j.dump();
}

std::vector<TrialRecord> ParseTrialRecords(const std::string& text, const std::string& file) {
  core::ThrowUnless(text.empty() || text.back() == '\n',
                    "'" + file + "' ends with a cut-off line; finish that run with --resume first");
  std::vector<TrialRecord> records;
  size_t start = 0;
  std::int64_t line_number = 0;
  while (start < text.size()) {
    const size_t end = text.find('\n', start);
    ++line_number;
    const std::string line = text.substr(start, end - start);
    start = end + 1;
    if (!line.empty()) records.push_back(ParseTrialRecordLine(line, file, line_number));
  }
  return records;
}

TrialRecord ParseTrialRecordLine(const std::string& line, const std::string& file,
                                 std::int64_t line_number) {
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(line);
  } catch (const nlohmann::json::parse_error& e) {
    throw core::InputError(file + ":" + std::to_string(line_number) + ": not a JSON line (" +
                           e.what() + ")");
  }
  if (!j.is_object()) {
    throw core::InputError(file + ":" + std::to_string(line_number) +
                           ": expected a JSON object, got " + j.dump());
  }
  const LineReader in(j, file, line_number);
  TrialRecord r;
  r.seed = in.Unsigned("seed");
  r.index = in.Integer("index");
  if (r.index < 0) in.Fail("index", "expected a non-negative integer, got " + j["index"].dump());
  r.trial_seed = in.Unsigned("trial_seed");
  r.criterion = in.String("criterion");
  r.outcome = in.String("outcome");
  if (r.outcome.empty()) in.Fail("outcome", "empty");
  r.slip_mm = in.NumberOrNull("slip_mm");
  r.slip_deg = in.NumberOrNull("slip_deg");
  r.points = in.Integer("points");
  r.sensing_time_s = in.Number("sensing_time_s");
  r.planning_time_s = in.Number("planning_time_s");
  if (j.contains("planning_cpu_time_s")) r.planning_cpu_time_s = in.Number("planning_cpu_time_s");
  r.simulated_time_s = in.Number("simulated_time_s");
  r.wall_time_s = in.Number("wall_time_s");
  r.grasp_type = in.StringOrNull("grasp_type");
  r.grasp_score = in.NumberOrNull("grasp_score");
  r.binpick_version = in.String("binpick_version");
  r.mujoco_version = in.String("mujoco_version");
  r.scenario_hash = in.String("scenario_hash");
  r.error = in.StringOrNull("error");
  if (const auto it = j.find("details"); it != j.end()) r.details = *it;
  return r;
}

const std::vector<std::string>& WallClockKeys() {
  static const std::vector<std::string> keys = {"wall_time_s", "planning_time_s",
                                                "wall_time_per_trial_s",
                                                "planning_time_per_trial_s", "timing",
                                                "planning_cpu_time_s"};
  return keys;
}

nlohmann::json StripWallClock(const nlohmann::json& j) {
  nlohmann::json copy = j;
  StripInPlace(copy);
  return copy;
}

std::string Fnv1a64Hex(const std::string& text) {
  std::uint64_t hash = 0xcbf29ce484222325ULL;
  for (const char c : text) {
    hash ^= static_cast<unsigned char>(c);
    hash *= 0x100000001b3ULL;
  }
  char buffer[17];
  std::snprintf(buffer, sizeof buffer, "%016llx", static_cast<unsigned long long>(hash));
  return buffer;
}

std::string ScenarioHash(const nlohmann::json& scenario) { return Fnv1a64Hex(scenario.dump()); }

std::uint64_t SplitMix64Mix(std::uint64_t z) {
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

std::uint64_t TrialSeed(std::uint64_t seed, std::int64_t index) {
  const auto steps = static_cast<std::uint64_t>(index) + 1;
  return SplitMix64Mix(seed + steps * 0x9E3779B97F4A7C15ULL);
}

}  // namespace binpick::eval
