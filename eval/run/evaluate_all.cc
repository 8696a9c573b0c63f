#include "eval/run/evaluate_all.h"

#include <algorithm>
#include <numeric>
#include <optional>

#include "core/errors.h"
#include "core/planner/ranking.h"
#include "eval/run/pick_trial_worker.h"
#include "io/silhouette_io.h"
#include "sim/pick/gripper_def.h"

namespace binpick::eval {
namespace {

using Json = nlohmann::json;

Json Point(const core::Vec2& p) { return Json::array({p.x(), p.y()}); }
Json Range(const core::Interval& i) { return Json::array({i.lo, i.hi}); }

core::Vec2 ReadPoint(const Json& j, const std::string& where) {
  core::ThrowUnless(j.is_array() && j.size() == 2 && j[0].is_number() && j[1].is_number(),
                    where + ": expected [x, y], got " + j.dump());
  return {j[0].get<double>(), j[1].get<double>()};
}
core::Interval ReadRange(const Json& j, const std::string& where) {
  const core::Vec2 p = ReadPoint(j, where);
  return {p.x(), p.y()};
}
double ReadNumber(const Json& j, const char* key, const std::string& where) {
  const auto it = j.find(key);
  core::ThrowUnless(it != j.end() && it->is_number(),
                    where + "." + key + ": expected a number, got " +
                        (it == j.end() ? std::string("nothing") : it->dump()));
  return it->get<double>();
}

// The order in which `scores` ranks the grasps: best first, ties in the planner's order
// (as core::RankGrasps sorts).
std::vector<size_t> RankOrder(const std::vector<double>& scores) {
  std::vector<size_t> order(scores.size());
  std::iota(order.begin(), order.end(), size_t{0});
  std::stable_sort(order.begin(), order.end(),
                   [&scores](size_t a, size_t b) { return scores[a] > scores[b]; });
  return order;
}

}  // namespace

Json EvaluatedGraspToJson(const core::Grasp& g, bool feasible) {
  return Json{{"type", core::GraspTypeName(g.type)},
              {"primitives", {g.primitives[0], g.primitives[1]}},
              {"theta", g.theta},
              {"theta_range", Range(g.theta_range)},
              {"delta", g.delta},
              {"delta_range", Range(g.delta_range)},
              {"center", Point(g.center)},
              {"aperture", g.aperture},
              {"contacts",
               {{Point(g.contacts[0].a), Point(g.contacts[0].b)},
                {Point(g.contacts[1].a), Point(g.contacts[1].b)}}},
              {"feasible", feasible}};
}

core::Grasp EvaluatedGraspFromJson(const Json& j, const std::string& where, bool* feasible) {
  core::ThrowUnless(j.is_object(), where + ": expected a grasp object, got " + j.dump());
  core::Grasp g;
  const auto type = j.find("type");
  bool known = false;
  for (const core::GraspType t : {core::GraspType::kTrapezoid, core::GraspType::kTriangle,
                                  core::GraspType::kButterfly, core::GraspType::kTunnel}) {
    if (type != j.end() && type->is_string() && *type == core::GraspTypeName(t)) {
      g.type = t;
      known = true;
    }
  }
  core::ThrowUnless(known, where + ".type: not a grasp type: " +
                               (type == j.end() ? std::string("nothing") : type->dump()));
  const auto prim = j.find("primitives");
  core::ThrowUnless(prim != j.end() && prim->is_array() && prim->size() == 2 &&
                        (*prim)[0].is_number_integer() && (*prim)[1].is_number_integer(),
                    where + ".primitives: expected [i, j]");
  g.primitives = {(*prim)[0].get<int>(), (*prim)[1].get<int>()};
  g.theta = ReadNumber(j, "theta", where);
  g.delta = ReadNumber(j, "delta", where);
  g.aperture = ReadNumber(j, "aperture", where);
  const auto field = [&](const char* key) -> const Json& {
    const auto it = j.find(key);
    core::ThrowUnless(it != j.end(), where + "." + key + ": missing");
    return *it;
  };
  g.theta_range = ReadRange(field("theta_range"), where + ".theta_range");
  g.delta_range = ReadRange(field("delta_range"), where + ".delta_range");
  g.center = ReadPoint(field("center"), where + ".center");
  const Json& contacts = field("contacts");
  core::ThrowUnless(contacts.is_array() && contacts.size() == 2,
                    where + ".contacts: expected two segments");
  for (size_t f = 0; f < 2; ++f) {
    core::ThrowUnless(contacts[f].is_array() && contacts[f].size() == 2,
                      where + ".contacts: expected [[x, y], [x, y]]");
    g.contacts[f].a = ReadPoint(contacts[f][0], where + ".contacts");
    g.contacts[f].b = ReadPoint(contacts[f][1], where + ".contacts");
  }
  const auto f = j.find("feasible");
  core::ThrowUnless(f != j.end() && f->is_boolean(), where + ".feasible: expected true/false");
  *feasible = f->get<bool>();
  return g;
}

namespace {

// Criterion c's pick of an --evaluate-all trial: its first choice, the best feasible grasp
// with free landing zones among its k best feasible ones (all of them candidates), with
// the measurements of the grasps it passed over; no_grasp if none. Counts those in
// choice["passed_over"] and sets choice["first_choice"].
TrialRecord CriterionChoice(const sim::CandidateEvaluation& e, size_t c,
                            const std::vector<int>& candidate_of, int k, Json* choice) {
  const sim::CandidateOutcome* first = nullptr;
  std::int64_t passed_points = 0;
  double passed_sensing = 0.0;
  sim::GraspVerification passed_checks;  // what the passed-over candidates' checks found
  int walked = 0;
  for (size_t g : RankOrder(e.scores[c])) {
    if (!e.feasible[g]) continue;
    if (walked == k) break;
    ++walked;
    // Every criterion's k best feasible grasps are candidates (EvaluateAll); a gap
    // would be an evaluation of other criteria: no choice is known past it.
    if (candidate_of[g] < 0) break;
    const sim::CandidateOutcome& candidate = e.candidates[static_cast<size_t>(candidate_of[g])];
    if (candidate.admissible) {
      first = &candidate;
      break;
    }
    passed_points += candidate.result.points - e.common.points;
    passed_checks.CountRejection(candidate.rejected_by);
    if (candidate.result.verification && e.common.verification) {
      passed_checks.points += candidate.result.verification->points;
      passed_checks.points -= e.common.verification->points;
    }
    passed_sensing += candidate.result.sensing_time_s - e.common.sensing_time_s;
    (*choice)["passed_over"] = (*choice)["passed_over"].get<int>() + 1;
  }
  sim::PickTrialResult result = first != nullptr ? first->result : e.common;
  if (first != nullptr) {
    result.grasp->score = e.scores[c][static_cast<size_t>(first->grasp)];
    (*choice)["first_choice"] = first->grasp;
  } else {
    result.outcome = sim::PickOutcome::kNoGrasp;
    result.detail = "no admissible grasp among its " + std::to_string(k) + " best";
  }
  result.points += passed_points;
  // The grasps passed over were measured and rejected by a check.
  if (result.points_by_phase) result.points_by_phase->verification += passed_points;
  if (result.verification) *result.verification += passed_checks;
  result.sensing_time_s += passed_sensing;
  result.simulated_time_s += passed_sensing;
  return PickTrialResultToRecord(result);
}

// What the first criterion's record also holds, once per trial: k, the part, the
// grasper, the silhouette, every grasp and every candidate's outcome.
void AddEvaluation(const sim::CandidateEvaluation& e, const core::Grasper& grasper, int k,
                   Json* choice) {
  (*choice)["k"] = k;
  (*choice)["part"] = e.part;
  (*choice)["grasper"] = {{"finger_length", grasper.finger_length},
                          {"finger_thickness", grasper.finger_thickness},
                          {"max_opening", grasper.max_opening},
                          {"friction", grasper.friction}};
  (*choice)["silhouette"] = io::SilhouetteToJson(e.silhouette);
  Json grasps = Json::array();
  for (size_t g = 0; g < e.grasps.size(); ++g) {
    grasps.push_back(EvaluatedGraspToJson(e.grasps[g], e.feasible.empty() || e.feasible[g]));
  }
  (*choice)["grasps"] = std::move(grasps);
  Json candidates = Json::array();
  for (const sim::CandidateOutcome& candidate : e.candidates) {
    const TrialRecord cr = PickTrialResultToRecord(candidate.result);
    candidates.push_back({{"grasp", candidate.grasp},
                          {"admissible", candidate.admissible},
                          {"outcome", cr.outcome},
                          {"detail", candidate.result.detail},
                          {"slip_mm", cr.slip_mm ? Json(*cr.slip_mm) : Json(nullptr)},
                          {"slip_deg", cr.slip_deg ? Json(*cr.slip_deg) : Json(nullptr)},
                          {"points", candidate.result.points}});
  }
  (*choice)["candidates"] = std::move(candidates);
}

}  // namespace

std::vector<TrialRecord> EvaluationToRecords(const sim::CandidateEvaluation& e,
                                             const std::vector<std::string>& criteria,
                                             const core::Grasper& grasper, int k) {
  std::vector<int> candidate_of(e.grasps.size(), -1);
  for (size_t c = 0; c < e.candidates.size(); ++c) {
    candidate_of[static_cast<size_t>(e.candidates[c].grasp)] = static_cast<int>(c);
  }
  std::vector<TrialRecord> records;
  for (size_t c = 0; c < criteria.size(); ++c) {
    Json choice = {{"first_choice", nullptr}, {"passed_over", 0}};
    TrialRecord r = e.part < 0 ? PickTrialResultToRecord(e.common)
                               : CriterionChoice(e, c, candidate_of, k, &choice);
    r.criterion = criteria[c];
    // The shared part of the trial's wall time, split evenly, plus this choice's own.
    r.wall_time_s = -1.0;
    if (c == 0) AddEvaluation(e, grasper, k, &choice);
    r.details["evaluate_all"] = std::move(choice);
    records.push_back(std::move(r));
  }
  return records;
}

EvaluateAllWorker::EvaluateAllWorker(const sim::Scenario& scenario, int k)
    : trial_(scenario), grasper_(sim::ToGrasper(scenario.gripper)), k_(k) {}

std::vector<TrialRecord> EvaluateAllWorker::Run(const TrialContext& context) {
  const sim::CandidateEvaluation evaluation =
      trial_.EvaluateAll(context.seed, context.index, *context.criteria, k_);
  return EvaluationToRecords(evaluation, *context.criteria, grasper_, k_);
}

TrialWorkerFactory EvaluateAllWorkers(const std::string& scenario_file, int k) {
  core::ThrowUnless(k >= 1, "--evaluate-all: K must be >= 1, got " + std::to_string(k));
  return [scenario_file, k](const Json& scenario, int) -> std::unique_ptr<TrialWorker> {
    return std::make_unique<EvaluateAllWorker>(ScenarioFromJson(scenario, scenario_file), k);
  };
}

}  // namespace binpick::eval
