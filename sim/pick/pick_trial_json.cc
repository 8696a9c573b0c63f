// The JSON records of a pick trial (PickTrialResultToJson, PartAttemptsToJson).
#include <cmath>

#include "core/planner/grasp.h"
#include "sim/pick/pick_trial.h"

namespace binpick::sim {

nlohmann::ordered_json PartAttemptsToJson(const std::vector<PartAttempt>& attempts) {
  using nlohmann::ordered_json;
  ordered_json list = ordered_json::array();
  const auto or_null = [](const std::optional<double>& v) {
    return v ? ordered_json(*v) : ordered_json(nullptr);
  };
  for (const PartAttempt& a : attempts) {
    list.push_back({{"target_part", a.target_part},
                    {"target_model", a.target_model},
                    {"grasps_found", a.grasps_found},
                    {"result", a.result},
                    {"detail", a.detail},
                    {"grip_opening", or_null(a.grip_opening)},
                    {"aperture", or_null(a.aperture)}});
  }
  return list;
}

namespace {

// The silhouette pipeline's points by phase and what its checks rejected (absent for a
// grasp source's pick).
void AddSensingCounts(const PickTrialResult& r, nlohmann::ordered_json* j) {
  if (const PointsByPhase* p = r.points_by_phase ? &*r.points_by_phase : nullptr) {
    (*j)["points_by_phase"] = {{"origin", p->origin},
                               {"march", p->march},
                               {"following", p->following},
                               {"verification", p->verification}};
  }
  if (const GraspVerification* v = r.verification ? &*r.verification : nullptr) {
    (*j)["verification"] = {{"checked", v->checked},
                            {"rejected",
                             {{"wall", v->wall},
                              {"wide", v->wide},
                              {"landing", v->landing},
                              {"palm", v->palm},
                              {"contacts", v->contacts}}},
                            {"slid", {{"checked", v->slid}, {"admitted", v->slid_admitted}}},
                            {"points",
                             {{"heights", v->points.heights},
                              {"landing", v->points.landing},
                              {"contacts", v->points.contacts},
                              {"palm", v->points.palm},
                              {"lift", v->points.lift}}}};
  }
}

}  // namespace

nlohmann::ordered_json PickTrialResultToJson(const PickTrialResult& r) {
  using nlohmann::ordered_json;
  const auto slip = [](const std::optional<PartInHand>& pose) {
    if (!pose) return ordered_json(nullptr);
    return ordered_json{{"mm", pose->slip_mm},
                        {"deg", pose->slip_deg},
                        {"p_HP", {pose->p_HP.x(), pose->p_HP.y(), pose->p_HP.z()}}};
  };
  const auto or_null = [](double v) {
    return std::isnan(v) ? ordered_json(nullptr) : ordered_json(v);
  };
  ordered_json j;
  j["criterion"] = r.criterion;
  j["outcome"] = PickOutcomeName(r.outcome);
  j["detail"] = r.detail;
  const PickResult* e = r.execution ? &*r.execution : nullptr;
  j["slip_mm"] =
      e && e->after_transport ? ordered_json(e->after_transport->slip_mm) : ordered_json(nullptr);
  j["slip_deg"] =
      e && e->after_transport ? ordered_json(e->after_transport->slip_deg) : ordered_json(nullptr);
  j["slip"] = {{"after_close", e ? slip(e->after_close) : nullptr},
               {"after_lift", e ? slip(e->after_lift) : nullptr},
               {"after_transport", e ? slip(e->after_transport) : nullptr}};
  j["points"] = r.points;
  AddSensingCounts(r, &j);
  j["sensor_time_s"] = r.sensing_time_s;
  j["planning_time_s"] = r.planning_time_s;
  j["simulated_time_s"] = r.simulated_time_s;
  j["wall_time_s"] = r.wall_time_s;
  if (r.planning_cpu_time_s) j["planning_cpu_time_s"] = *r.planning_cpu_time_s;
  if (r.grasp) {
    const core::Grasp& g = *r.grasp;
    j["grasp"] = {{"type", core::GraspTypeName(g.type)},
                  {"center", {g.center.x(), g.center.y()}},
                  {"theta", g.theta},
                  {"aperture", g.aperture},
                  {"score", g.score}};
  } else if (r.planned_grasp) {
    const PlannedGrasp& g = *r.planned_grasp;
    const auto vec = [](const Eigen::Vector3d& v) { return ordered_json{v.x(), v.y(), v.z()}; };
    j["grasp"] = {{"type", "planned"},
                  {"position", vec(g.position_W)},
                  {"approach", vec(g.approach_W)},
                  {"closing", vec(g.closing_W)},
                  {"opening", g.opening},
                  {"score", g.score}};
    if (!std::isnan(g.pre_grasp_opening)) j["grasp"]["pre_grasp_opening"] = g.pre_grasp_opening;
  } else {
    j["grasp"] = nullptr;
  }
  j["pile_status"] = r.pile_status;
  j["pile_draws"] = r.pile_draws;
  j["pile_discarded"] = r.pile_discarded;
  j["grasps_found"] = r.grasps_found;
  j["grasps_skipped"] = r.grasps_skipped;
  j["parts_tried"] = r.parts_tried;
  j["target_part"] = r.target_part;
  j["target_model"] = r.target_model;
  j["origin"] = r.origin_W.allFinite()
                    ? ordered_json{r.origin_W.x(), r.origin_W.y(), r.origin_W.z()}
                    : ordered_json(nullptr);
  j["part_top_z"] = r.part_top_z;
  j["grip_z"] = r.grip_z;
  j["landing_max_z"] = r.landing_max_z;
  j["attempts"] = PartAttemptsToJson(r.attempts);
  if (!r.planner_info.is_null()) j["planner_info"] = r.planner_info;
  if (!r.planner_request_protocol.empty()) {
    j["planner_request_protocol"] = r.planner_request_protocol;
  }
  if (e) {
    j["execution"] = {{"descent_stopped", e->descent_stopped},
                      {"descent_contact_z", or_null(e->descent_contact_z)},
                      {"tip_z_reached", e->tip_z_reached},
                      {"target_gripped", e->target_gripped},
                      {"grip_opening", e->grip_opening},
                      {"grip_check_failed", e->grip_check_failed},
                      {"hold_check_failed", e->hold_check_failed},
                      {"lift_check_failed", e->lift_check_failed},
                      {"backed_off", e->backed_off},
                      {"lift_check_looks", e->lift_check_looks},
                      {"hold_torque", or_null(e->hold_torque)},
                      {"hold_limit", or_null(e->hold_limit)},
                      {"closing_push_mm", e->closing_push_mm},
                      {"closing_push_deg", e->closing_push_deg},
                      {"lifted_bodies", e->lifted_bodies},
                      {"table_bodies", e->table_bodies},
                      {"sim_time_s", e->sim_time},
                      {"steps", e->steps},
                      {"asleep_fraction", e->asleep_fraction}};
  }
  return j;
}

}  // namespace binpick::sim
