#include "eval/stats/summary.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <set>
#include <sstream>

#include "core/errors.h"
#include "eval/stats/clearing_summary.h"
#include "eval/io/output_file.h"
#include "eval/stats/statistics.h"

namespace binpick::eval {
namespace {

using OrderedJson = nlohmann::ordered_json;

OrderedJson IntervalJson(const Interval& interval) {
  return OrderedJson::array({interval.lo, interval.hi});
}

OrderedJson OrNull(const std::optional<double>& value) {
  return value ? OrderedJson(*value) : OrderedJson(nullptr);
}

// {median, p95, max} (or {median, p95}) of a sample, with its size; nulls when empty.
OrderedJson QuantileSummary(const std::vector<double>& values, bool with_max) {
  OrderedJson j;
  j["n"] = values.size();
  j["median"] = OrNull(Quantile(values, 0.5));
  j["p95"] = OrNull(Quantile(values, 0.95));
  if (with_max) j["max"] = OrNull(Quantile(values, 1.0));
  return j;
}

std::optional<double> Mean(const std::vector<double>& values) {
  if (values.empty()) return std::nullopt;
  double sum = 0.0;
  for (const double v : values) sum += v;
  return sum / static_cast<double>(values.size());
}

// {phase: {n, median, p95}} of details.points_by_phase, when every record has it (the
// silhouette pipeline's picks); null otherwise (grasp sources, or no records).
OrderedJson PhasesSummary(const std::vector<const TrialRecord*>& records) {
  static constexpr const char* kPhases[] = {"origin", "march", "following", "verification"};
  if (records.empty()) return nullptr;
  std::map<std::string, std::vector<double>> values;
  for (const TrialRecord* r : records) {
    const auto phases = r->details.find("points_by_phase");
    if (phases == r->details.end() || !phases->is_object()) return nullptr;
    for (const char* phase : kPhases) values[phase].push_back(phases->value(phase, 0.0));
  }
  OrderedJson j;
  for (const char* phase : kPhases) j[phase] = QuantileSummary(values[phase], false);
  return j;
}

OrderedJson CriterionSummary(const std::vector<const TrialRecord*>& records) {
  const auto n = static_cast<std::int64_t>(records.size());
  std::int64_t successes = 0;
  std::map<std::string, std::int64_t> counts;
  std::vector<double> slip_mm, slip_deg, points, sensing, wall, planning;
  double simulated_total = 0.0;
  for (const TrialRecord* r : records) {
    ++counts[r->outcome];
    if (r->IsSuccess()) {
      ++successes;
      if (r->slip_mm) slip_mm.push_back(*r->slip_mm);
      if (r->slip_deg) slip_deg.push_back(*r->slip_deg);
    }
    points.push_back(static_cast<double>(r->points));
    sensing.push_back(r->sensing_time_s);
    wall.push_back(r->wall_time_s);
    planning.push_back(r->planning_time_s);
    simulated_total += r->simulated_time_s;
  }

  OrderedJson j;
  j["trials"] = n;
  j["successes"] = successes;
  if (n > 0) {
    j["success_rate"] = static_cast<double>(successes) / static_cast<double>(n);
    j["wilson95"] = IntervalJson(WilsonInterval(successes, n));
    j["clopper_pearson95"] = IntervalJson(ClopperPearsonInterval(successes, n));
  } else {
    j["success_rate"] = nullptr;
    j["wilson95"] = nullptr;
    j["clopper_pearson95"] = nullptr;
  }
  // Every known outcome with its count (zeros included), then any other name seen.
  OrderedJson outcomes = OrderedJson::object();
  for (const std::string& name : KnownOutcomes()) {
    const auto it = counts.find(name);
    outcomes[name] = it == counts.end() ? 0 : it->second;
  }
  for (const auto& [name, count] : counts) {
    if (!outcomes.contains(name)) outcomes[name] = count;
  }
  j["outcomes"] = outcomes;
  j["slip_mm"] = QuantileSummary(slip_mm, true);
  j["slip_deg"] = QuantileSummary(slip_deg, true);
  j["measurements_per_pick"] = QuantileSummary(points, false);
  if (OrderedJson phases = PhasesSummary(records); !phases.is_null()) {
    j["measurements_by_phase"] = std::move(phases);
  }
  j["sensing_time_s"] = OrNull(Mean(sensing));
  j["simulated_time_per_trial_s"] =
      n > 0 ? OrderedJson(simulated_total / static_cast<double>(n)) : OrderedJson(nullptr);
  j["picks_per_hour"] = simulated_total > 0.0
                            ? OrderedJson(3600.0 * static_cast<double>(successes) / simulated_total)
                            : OrderedJson(nullptr);
  j["wall_time_per_trial_s"] = OrNull(Mean(wall));
  j["planning_time_s"] = QuantileSummary(planning, false);
  // --clear runs only (eval/clearing_summary.h).
  if (OrderedJson clearing = ClearingSummary(records); !clearing.is_null()) {
    j["clearing"] = std::move(clearing);
  }
  return j;
}

OrderedJson Comparison(const std::string& a, const std::string& b,
                       const std::map<std::int64_t, std::map<std::string, bool>>& by_index) {
  PairedCounts counts;
  for (const auto& [index, successes] : by_index) {
    const auto ia = successes.find(a);
    const auto ib = successes.find(b);
    if (ia == successes.end() || ib == successes.end()) continue;
    if (ia->second && ib->second) ++counts.both_success;
    if (ia->second && !ib->second) ++counts.only_a;
    if (!ia->second && ib->second) ++counts.only_b;
    if (!ia->second && !ib->second) ++counts.both_fail;
  }
  OrderedJson j;
  j["a"] = a;
  j["b"] = b;
  j["pairs"] = counts.Total();
  j["both_success"] = counts.both_success;
  j["only_a"] = counts.only_a;
  j["only_b"] = counts.only_b;
  j["both_fail"] = counts.both_fail;
  j["mcnemar_exact_p"] = McNemarExactP(counts);
  if (counts.Total() > 0) {
    const PairedDifference d = NewcombePairedDifference(counts);
    j["difference"] = d.estimate;
    j["difference95"] = IntervalJson(d.interval);
  } else {
    j["difference"] = nullptr;
    j["difference95"] = nullptr;
  }
  j["difference_method"] = "newcombe_paired_score";
  return j;
}

std::string CsvCell(const std::string& text) {
  if (text.find_first_of(",\"\n") == std::string::npos) return text;
  std::string quoted = "\"";
  for (const char c : text) {
    if (c == '"') quoted += '"';
    quoted += c;
  }
  return quoted + "\"";
}

std::string CsvValue(const OrderedJson& value) {
  if (value.is_null()) return "";
  if (value.is_string()) return CsvCell(value.get<std::string>());
  return value.dump();
}

// Appends one row per leaf of `j`; [lo, hi] pairs become `.lo` and `.hi`.
void FlattenRows(const std::string& section, const std::string& criterion, const std::string& other,
                 const std::string& prefix, const OrderedJson& j, std::ostringstream& out) {
  if (j.is_object()) {
    for (const auto& item : j.items()) {
      FlattenRows(section, criterion, other,
                  prefix.empty() ? item.key() : prefix + "." + item.key(), item.value(), out);
    }
  } else if (j.is_array() && j.size() == 2 && j[0].is_number()) {
    FlattenRows(section, criterion, other, prefix + ".lo", j[0], out);
    FlattenRows(section, criterion, other, prefix + ".hi", j[1], out);
  } else if (j.is_array()) {
    std::string joined;
    for (const auto& item : j)
      joined +=
          (joined.empty() ? "" : ";") + (item.is_string() ? item.get<std::string>() : item.dump());
    out << section << ',' << CsvCell(criterion) << ',' << CsvCell(other) << ',' << prefix << ','
        << CsvCell(joined) << '\n';
  } else {
    out << section << ',' << CsvCell(criterion) << ',' << CsvCell(other) << ',' << prefix << ','
        << CsvValue(j) << '\n';
  }
}

// A percentage with 1 decimal for the summary table: display text, not core::FormatNumber.
std::string Percent(const OrderedJson& value) {
  if (!value.is_number()) return "-";
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.1f", 100.0 * value.get<double>());
  return buffer;
}

std::string Fixed(const OrderedJson& value, int decimals) {
  if (!value.is_number()) return "-";
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.*f", decimals, value.get<double>());
  return buffer;
}

}  // namespace

std::int64_t RunInfo::TrialsInShard() const {
  if (shard_index >= trials) return 0;
  return (trials - shard_index + shard_count - 1) / shard_count;
}

nlohmann::ordered_json RunInfoToJson(const RunInfo& info) {
  OrderedJson j;
  j["seed"] = info.seed;
  j["trials"] = info.trials;
  j["criteria"] = info.criteria;
  j["shard"] = {{"index", info.shard_index}, {"count", info.shard_count}};
  j["overrides"] = info.overrides;
  j["scenario_file"] = info.scenario_file;
  j["scenario_hash"] = info.scenario_hash;
  j["binpick_version"] = info.binpick_version;
  j["mujoco_version"] = info.mujoco_version;
  j["scenario"] = OrderedJson::parse(info.scenario.dump());
  return j;
}

RunInfo ParseRunInfo(const std::string& text, const std::string& file) {
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    throw core::InputError(file + ": not valid JSON (" + e.what() + ")");
  }
  RunInfo info;
  try {
    info.seed = j.at("seed").get<std::uint64_t>();
    info.trials = j.at("trials").get<std::int64_t>();
    info.criteria = j.at("criteria").get<std::vector<std::string>>();
    info.shard_index = j.at("shard").at("index").get<std::int64_t>();
    info.shard_count = j.at("shard").at("count").get<std::int64_t>();
    info.overrides = j.at("overrides").get<std::vector<std::string>>();
    info.scenario_file = j.at("scenario_file").get<std::string>();
    info.scenario_hash = j.at("scenario_hash").get<std::string>();
    info.binpick_version = j.at("binpick_version").get<std::string>();
    info.mujoco_version = j.at("mujoco_version").get<std::string>();
    info.scenario = j.at("scenario");
  } catch (const nlohmann::json::exception& e) {
    throw core::InputError(file + ": not a binpick run.json (" + e.what() + ")");
  }
  core::ThrowUnless(info.shard_count >= 1 && info.shard_index >= 0 &&
                        info.shard_index < info.shard_count && info.trials >= 0,
                    file + ": shard or trials out of range");
  return info;
}

std::string DescribeRunMismatch(const RunInfo& a, const RunInfo& b) {
  auto join = [](const std::vector<std::string>& v) {
    std::string s;
    for (const auto& x : v) s += (s.empty() ? "" : ",") + x;
    return s;
  };
  if (a.seed != b.seed) return "seed " + std::to_string(a.seed) + " vs " + std::to_string(b.seed);
  if (a.trials != b.trials) {
    return "trials " + std::to_string(a.trials) + " vs " + std::to_string(b.trials);
  }
  if (a.criteria != b.criteria) return "criteria " + join(a.criteria) + " vs " + join(b.criteria);
  if (a.scenario_hash != b.scenario_hash) {
    return "scenario hash " + a.scenario_hash + " vs " + b.scenario_hash;
  }
  if (a.overrides != b.overrides) return "--set " + join(a.overrides) + " vs " + join(b.overrides);
  if (a.binpick_version != b.binpick_version) {
    return "binpick version " + a.binpick_version + " vs " + b.binpick_version;
  }
  if (a.mujoco_version != b.mujoco_version) {
    return "MuJoCo version " + a.mujoco_version + " vs " + b.mujoco_version;
  }
  return "";
}

nlohmann::ordered_json Summarize(const RunInfo& info, const std::vector<TrialRecord>& records,
                                 const nlohmann::json& timing) {
  std::map<std::string, std::vector<const TrialRecord*>> by_criterion;
  std::map<std::int64_t, std::map<std::string, bool>> by_index;
  for (const TrialRecord& r : records) {
    by_criterion[r.criterion].push_back(&r);
    by_index[r.index][r.criterion] = r.IsSuccess();
  }
  // Sums in index order, so that the same records in any order give the same bits.
  for (auto& [name, list] : by_criterion) {
    std::sort(list.begin(), list.end(),
              [](const TrialRecord* a, const TrialRecord* b) { return a->index < b->index; });
  }

  // The run block is run.json without the informative file name and the scenario body.
  OrderedJson run = RunInfoToJson(info);
  run.erase("scenario_file");
  run.erase("scenario");

  OrderedJson j;
  j["run"] = run;
  const auto completed = static_cast<std::int64_t>(by_index.size());
  j["trials_in_shard"] = info.TrialsInShard();
  j["trials_completed"] = completed;
  j["complete"] = completed == info.TrialsInShard();
  OrderedJson criteria = OrderedJson::object();
  for (const std::string& name : info.criteria) {
    criteria[name] = CriterionSummary(by_criterion[name]);
  }
  j["criteria"] = criteria;
  OrderedJson comparisons = OrderedJson::array();
  for (size_t a = 0; a < info.criteria.size(); ++a) {
    for (size_t b = a + 1; b < info.criteria.size(); ++b) {
      comparisons.push_back(Comparison(info.criteria[a], info.criteria[b], by_index));
    }
  }
  j["comparisons"] = comparisons;
  j["timing"] = OrderedJson::parse(timing.is_null() ? "{}" : timing.dump());
  return j;
}

std::string SummaryToCsv(const nlohmann::ordered_json& summary) {
  std::ostringstream out;
  out << "section,criterion,other,statistic,value\n";
  FlattenRows("run", "", "", "", summary.at("run"), out);
  for (const char* key : {"trials_in_shard", "trials_completed", "complete"}) {
    FlattenRows("run", "", "", key, summary.at(key), out);
  }
  for (const auto& item : summary.at("criteria").items()) {
    FlattenRows("criteria", item.key(), "", "", item.value(), out);
  }
  for (const auto& c : summary.at("comparisons")) {
    OrderedJson rest = c;
    rest.erase("a");
    rest.erase("b");
    FlattenRows("comparisons", c.at("a").get<std::string>(), c.at("b").get<std::string>(), "", rest,
                out);
  }
  FlattenRows("timing", "", "", "", summary.at("timing"), out);
  return out.str();
}

std::string FormatSummaryTable(const nlohmann::ordered_json& summary) {
  std::ostringstream out;
  char line[512];
  std::snprintf(line, sizeof line, "%-16s %7s %8s %17s %9s %9s %8s  %s\n", "criterion", "trials",
                "success%", "Wilson 95%", "slip p95", "points", "picks/h", "main failures");
  out << line;
  for (const auto& item : summary.at("criteria").items()) {
    const OrderedJson& c = item.value();
    const std::string interval =
        c.at("wilson95").is_array()
            ? "[" + Percent(c["wilson95"][0]) + ", " + Percent(c["wilson95"][1]) + "]"
            : "-";
    // The two most frequent failure outcomes.
    std::vector<std::pair<std::int64_t, std::string>> failures;
    for (const auto& o : c.at("outcomes").items()) {
      const auto count = o.value().get<std::int64_t>();
      if (o.key() != "success" && count > 0) failures.emplace_back(-count, o.key());
    }
    std::sort(failures.begin(), failures.end());
    std::string main_failures;
    for (size_t k = 0; k < failures.size() && k < 2; ++k) {
      main_failures +=
          (k ? ", " : "") + failures[k].second + " " + std::to_string(-failures[k].first);
    }
    std::snprintf(line, sizeof line, "%-16s %7lld %8s %17s %9s %9s %8s  %s\n", item.key().c_str(),
                  static_cast<long long>(c.at("trials").get<std::int64_t>()),
                  Percent(c.at("success_rate")).c_str(), interval.c_str(),
                  (Fixed(c.at("slip_mm").at("p95"), 2) + "mm").c_str(),
                  Fixed(c.at("measurements_per_pick").at("median"), 0).c_str(),
                  Fixed(c.at("picks_per_hour"), 0).c_str(),
                  main_failures.empty() ? "-" : main_failures.c_str());
    out << line;
  }
  for (const auto& c : summary.at("comparisons")) {
    const std::string difference = c.at("difference").is_number()
                                       ? Percent(c["difference"]) + " points [" +
                                             Percent(c["difference95"][0]) + ", " +
                                             Percent(c["difference95"][1]) + "]"
                                       : "-";
    std::snprintf(line, sizeof line,
                  "%s - %s: %s, McNemar exact p = %s (%lld vs %lld discordant)\n",
                  c.at("a").get<std::string>().c_str(), c.at("b").get<std::string>().c_str(),
                  difference.c_str(), Fixed(c.at("mcnemar_exact_p"), 4).c_str(),
                  static_cast<long long>(c.at("only_a").get<std::int64_t>()),
                  static_cast<long long>(c.at("only_b").get<std::int64_t>()));
    out << line;
  }
  return out.str();
}

void SortRecords(std::vector<TrialRecord>& records, const std::vector<std::string>& criteria) {
  auto position = [&criteria](const std::string& name) {
    return std::find(criteria.begin(), criteria.end(), name) - criteria.begin();
  };
  std::stable_sort(records.begin(), records.end(), [&](const TrialRecord& a, const TrialRecord& b) {
    if (a.index != b.index) return a.index < b.index;
    return position(a.criterion) < position(b.criterion);
  });
}

}  // namespace binpick::eval
