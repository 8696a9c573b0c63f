#include "eval/stats/clearing_summary.h"

#include <cstdint>
#include <string>

#include "core/errors.h"
#include "eval/stats/statistics.h"

namespace binpick::eval {
namespace {

using OrderedJson = nlohmann::ordered_json;

OrderedJson Ratio(double num, double den) {
  return den > 0.0 ? OrderedJson(num / den) : OrderedJson(nullptr);
}

}  // namespace

nlohmann::ordered_json ClearingSummary(const std::vector<const TrialRecord*>& records) {
  std::int64_t runs = 0, parts = 0, picked = 0, attempts = 0, cleared = 0, runs_with_parts = 0;
  std::int64_t k = 0;
  double simulated = 0.0, clearance_sum = 0.0;
  OrderedJson ends = {{"cleared", 0}, {"failures", 0}, {"physics_failure", 0}};
  for (const TrialRecord* r : records) {
    if (!r->details.is_object() || !r->details.contains("clear")) continue;
    const nlohmann::json& c = r->details.at("clear");
    std::string end;
    std::int64_t run_parts = 0, run_picked = 0;
    try {
      run_parts = c.at("parts").get<std::int64_t>();
      run_picked = c.at("picked").get<std::int64_t>();
      attempts += c.at("attempts").get<std::int64_t>();
      simulated += c.at("simulated_time_s").get<double>();
      end = c.at("end").get<std::string>();
      k = c.at("k").get<std::int64_t>();
    } catch (const nlohmann::json::exception& e) {
      throw core::InputError("trial " + std::to_string(r->index) + " criterion '" + r->criterion +
                             "': details.clear: " + e.what());
    }
    ++runs;
    parts += run_parts;
    picked += run_picked;
    if (run_parts > 0) {
      ++runs_with_parts;
      clearance_sum += static_cast<double>(run_picked) / static_cast<double>(run_parts);
    }
    if (end == "cleared") ++cleared;
    ends[end] = ends.value(end, 0) + 1;
  }
  if (runs == 0) return nullptr;
  OrderedJson j;
  j["runs"] = runs;
  j["k"] = k;
  j["parts"] = parts;
  j["picked"] = picked;
  j["clearance_rate"] = Ratio(static_cast<double>(picked), static_cast<double>(parts));
  j["mean_clearance_rate"] = Ratio(clearance_sum, static_cast<double>(runs_with_parts));
  j["cleared_runs"] = cleared;
  const Interval cleared_interval = WilsonInterval(cleared, runs);
  j["cleared_wilson95"] = OrderedJson::array({cleared_interval.lo, cleared_interval.hi});
  j["attempts"] = attempts;
  j["reliability"] = Ratio(static_cast<double>(picked), static_cast<double>(attempts));
  j["simulated_time_s"] = simulated;
  j["picks_per_hour"] = Ratio(3600.0 * static_cast<double>(picked), simulated);
  j["ends"] = ends;
  return j;
}

}  // namespace binpick::eval
