#include "eval/io/pick_record.h"

#include <optional>
#include <string>

namespace binpick::eval {
namespace {

using OrderedJson = nlohmann::ordered_json;

// The pick document's keys copied unchanged into a record's details.
constexpr const char* kDetailKeys[] = {"detail",         "pile_status",    "pile_draws",
                                       "pile_discarded", "grasps_found",   "grasps_skipped",
                                       "target_part",    "target_model",   "parts_tried",
                                       "attempts"};
// The executed pick's keys ("execution") copied likewise.
constexpr const char* kExecutionKeys[] = {"target_gripped", "steps", "asleep_fraction"};
constexpr const char* kHoldKeys[] = {"hold_check_failed", "lift_check_failed",
                                     "lift_check_looks", "hold_torque", "hold_limit"};

std::optional<double> OptionalNumber(const OrderedJson& value) {
  return value.is_null() ? std::nullopt : std::optional<double>(value.get<double>());
}

// slip.<stage>.<key>, or null when the stage was not reached.
nlohmann::json Slip(const OrderedJson& pick, const char* stage, const char* key) {
  const OrderedJson& pose = pick.at("slip").at(stage);
  return pose.is_null() ? nlohmann::json(nullptr) : nlohmann::json(pose.at(key));
}

}  // namespace

TrialRecord PickJsonToRecord(const OrderedJson& pick) {
  TrialRecord r;
  r.criterion = pick.at("criterion").get<std::string>();
  r.outcome = pick.at("outcome").get<std::string>();
  r.slip_mm = OptionalNumber(pick.at("slip_mm"));
  r.slip_deg = OptionalNumber(pick.at("slip_deg"));
  r.points = pick.at("points").get<std::int64_t>();
  r.sensing_time_s = pick.at("sensor_time_s").get<double>();
  r.planning_time_s = pick.at("planning_time_s").get<double>();
  if (pick.contains("planning_cpu_time_s"))
    r.planning_cpu_time_s = pick.at("planning_cpu_time_s").get<double>();
  r.simulated_time_s = pick.at("simulated_time_s").get<double>();
  r.wall_time_s = pick.at("wall_time_s").get<double>();
  if (const OrderedJson& grasp = pick.at("grasp"); !grasp.is_null()) {
    r.grasp_type = grasp.at("type").get<std::string>();  // "planned": a grasp source's
    r.grasp_score = grasp.at("score").get<double>();
  }

  // Deterministic extras only (no wall-clock value: see trial_record.h).
  nlohmann::json d = nlohmann::json::object();
  for (const char* key : kDetailKeys) d[key] = nlohmann::json(pick.at(key));
  for (const char* key : {"points_by_phase", "verification"}) {
    if (pick.contains(key)) d[key] = nlohmann::json(pick.at(key));
  }
  // A protocol-2 planner's own diagnostics (bounded, see sim/pick/external_planner.h).
  if (pick.contains("planner_info")) d["planner_info"] = nlohmann::json(pick.at("planner_info"));
  if (pick.contains("planner_request_protocol")) {
    d["planner_request_protocol"] = nlohmann::json(pick.at("planner_request_protocol"));
  }
  if (pick.contains("execution")) {
    d["slip_after_close_mm"] = Slip(pick, "after_close", "mm");
    d["slip_after_lift_mm"] = Slip(pick, "after_lift", "mm");
    d["slip_after_lift_deg"] = Slip(pick, "after_lift", "deg");
    const OrderedJson& e = pick.at("execution");
    for (const char* key : kExecutionKeys) d[key] = nlohmann::json(e.at(key));
    // The hold check's reading, where the pick recorded one (older records lack it).
    for (const char* key : kHoldKeys) {
      if (e.contains(key)) d[key] = nlohmann::json(e.at(key));
    }
  }
  r.details = std::move(d);
  return r;
}

TrialRecord PickTrialResultToRecord(const sim::PickTrialResult& result) {
  return PickJsonToRecord(sim::PickTrialResultToJson(result));
}

}  // namespace binpick::eval
