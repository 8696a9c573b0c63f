#include "sim/pick_trial.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include "core/breakpoint_follower.h"
#include "core/errors.h"
#include "core/ranking.h"
#include "core/silhouette.h"
#include "sim/laser_sensor.h"
#include "sim/pile.h"

namespace binpick::sim {
namespace {

using Clock = std::chrono::steady_clock;

double Seconds(Clock::time_point since) {
  return std::chrono::duration<double>(Clock::now() - since).count();
}

// SplitMix64 finaliser: independent streams from (seed, index, stream).
std::uint64_t Mix(std::uint64_t z) {
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}
std::uint64_t StreamSeed(std::uint64_t seed, std::int64_t index, std::uint64_t stream) {
  return Mix(Mix(seed + 0x9E3779B97F4A7C15ULL * static_cast<std::uint64_t>(index + 1)) +
             0x9E3779B97F4A7C15ULL * (stream + 1));
}
constexpr std::uint64_t kSilhouetteSensorStream = 1;
constexpr std::uint64_t kBreakpointStream = 2;
constexpr std::uint64_t kCheckSensorStream = 100;  // + criterion index.

// A grasp whose fingertips could not go deeper than this fraction of the insertion depth
// below the part's top (something higher lies in a landing zone) is skipped.
constexpr double kMinInsertionFraction = 0.5;
// The part's top is measured this far inside the contacts, towards the grasp centre.
constexpr double kTopInset = 0.003;

std::vector<int> GripperBodies(const GripperIds& ids) {
  return {ids.hand_body, ids.finger_body[0], ids.finger_body[1]};
}

// Index of the scene part whose geom a vertical ray down through xy hits first, or -1.
int PartUnder(const Scene& scene, const mjData& data, const core::Vec2& xy) {
  const mjModel& m = scene.model();
  const mjtNum origin[3] = {xy.x(), xy.y(), 10.0};
  const mjtNum down[3] = {0.0, 0.0, -1.0};
  mjtByte groups[mjNGROUP] = {};
  groups[kPartGeomGroup] = 1;
  int geom = -1;
  if (mj_ray(&m, &data, origin, down, groups, 0, -1, &geom) < 0.0 || geom < 0) return -1;
  const int body = m.geom_bodyid[geom];
  for (size_t i = 0; i < scene.parts().size(); ++i) {
    if (scene.parts()[i].body_id == body) return static_cast<int>(i);
  }
  return -1;
}

// The scenario's scene with the gripper and the table added.
Scene BuildPickScene(const Scenario& scenario) {
  const GripperMjcf gripper = BuildGripperMjcf(scenario.gripper);
  SceneExtras extras;
  extras.worldbody = gripper.worldbody;
  extras.actuator = gripper.actuator;
  extras.equality = gripper.equality;
  extras.contact = gripper.contact;
  extras.extra_bodies = 3;
  return Scene::Build(scenario, extras);
}

}  // namespace

PickTrial::PickTrial(const Scenario& scenario)
    : scene_(BuildPickScene(scenario)),
      ids_(FindGripperIds(scene_.model())),
      work_(scene_.MakeData()) {}

std::vector<PickTrialResult> PickTrial::Run(std::uint64_t seed, std::int64_t index,
                                            const std::vector<std::string>& criteria) {
  const auto trial_start = Clock::now();
  const Scenario& scenario = scene_.scenario();
  const GripperDef& gripper = scenario.gripper;
  const mjModel& model = scene_.model();
  std::vector<const core::Criterion*> ranked;
  for (const std::string& name : criteria) ranked.push_back(&core::FindCriterion(name));

  std::vector<PickTrialResult> results(criteria.size());
  for (size_t c = 0; c < criteria.size(); ++c) results[c].criterion = criteria[c];
  const auto finish_all = [&](PickOutcome outcome, const std::string& detail) {
    for (PickTrialResult& r : results) {
      r.outcome = outcome;
      r.detail = detail;
    }
  };
  const auto set_wall_times = [&]() {
    const double shared = Seconds(trial_start);
    double own = 0.0;
    for (const PickTrialResult& r : results) own += r.execution ? r.execution->wall_time : 0.0;
    for (PickTrialResult& r : results) {
      r.wall_time_s = (shared - own) / static_cast<double>(results.size()) +
                      (r.execution ? r.execution->wall_time : 0.0);
    }
    return results;
  };

  // 1. The pile.
  PileResult pile = GeneratePile(scene_, seed, static_cast<int>(index));
  for (PickTrialResult& r : results) r.pile_status = PileStatusName(pile.status);
  if (pile.status == PileStatus::kExploded) {
    finish_all(PickOutcome::kPhysicsFailure, "pile: " + pile.detail);
    return set_wall_times();
  }

  // 2. The silhouette of the topmost part, by break-point following on the laser sensor.
  const std::vector<int> hidden = GripperBodies(ids_);
  LaserSensor sensor(model, *pile.data, scenario.sensor,
                     StreamSeed(seed, index, kSilhouetteSensorStream), hidden);
  core::SearchRegion region;
  const double hx = 0.5 * scenario.bin.inner_size[0];
  const double hy = 0.5 * scenario.bin.inner_size[1];
  region.min_W = core::Vec2(-hx, -hy);
  region.max_W = core::Vec2(hx, hy);
  region.floor_z = 0.0;
  region.interior_min_W = region.min_W;
  region.interior_max_W = region.max_W;
  const core::BreakpointResult silhouette = core::FollowBreakpoints(
      sensor, region, scenario.planner.silhouette, StreamSeed(seed, index, kBreakpointStream));
  const std::int64_t silhouette_points = sensor.stats().points;
  const double silhouette_time = sensor.stats().sensor_time;
  for (PickTrialResult& r : results) {
    r.points = silhouette_points;
    r.sensing_time_s = r.simulated_time_s = silhouette_time;
  }
  if (silhouette.status == core::BreakpointStatus::kNoWorkpiece) {
    finish_all(PickOutcome::kNoWorkpiece, silhouette.reason);
    return set_wall_times();
  }

  // 3. Stable grasps on it (shared by every criterion).
  const auto plan_start = Clock::now();
  const core::Grasper grasper = ToGrasper(gripper);
  std::vector<core::Grasp> grasps;
  core::Silhouette normalized;
  std::string plan_error;
  try {
    normalized = core::NormalizeSilhouette(silhouette.silhouette);
    grasps = core::FindGrasps(normalized, grasper);
  } catch (const core::InputError& e) {
    // A measured outline can cross itself (noise at a tight corner): nothing to plan on.
    plan_error = e.what();
  }
  const double plan_time = Seconds(plan_start);
  if (grasps.empty()) {
    finish_all(PickOutcome::kNoGrasp, plan_error.empty() ? "no stable grasp on the silhouette"
                                                         : "silhouette: " + plan_error);
    for (PickTrialResult& r : results) r.planning_time_s = plan_time;
    return set_wall_times();
  }
  // The intended part: the one under the search origin (the highest point found).
  const int target = PartUnder(scene_, *pile.data, silhouette.origin_W.head<2>());
  std::vector<int> part_bodies;
  for (const ScenePart& p : scene_.parts()) part_bodies.push_back(p.body_id);

  // 4. Per criterion: rank, check landing zones, execute.
  for (size_t c = 0; c < criteria.size(); ++c) {
    PickTrialResult& r = results[c];
    r.grasps_found = static_cast<int>(grasps.size());
    r.target_part = target;
    const auto rank_start = Clock::now();
    std::vector<core::Grasp> order = grasps;
    core::RankGrasps(*ranked[c], core::RankingContext(normalized, grasper), &order);
    r.planning_time_s = plan_time + Seconds(rank_start);

    LaserSensor checks(model, *pile.data, scenario.sensor,
                       StreamSeed(seed, index, kCheckSensorStream + c), hidden);
    const auto height = [&checks](const core::Vec2& xy, double* max_z) {
      if (const auto p = checks.Measure(xy)) *max_z = std::max(*max_z, p->z());
    };
    const core::Grasp* chosen = nullptr;
    const int tries = std::min<int>(kMaxGraspsTried, static_cast<int>(order.size()));
    for (int g = 0; g < tries && chosen == nullptr; ++g) {
      const core::Grasp& grasp = order[static_cast<size_t>(g)];
      // The part's top: at the centre and just inside both contacts.
      double top = -std::numeric_limits<double>::infinity();
      height(grasp.center, &top);
      for (const core::Segment2& contact : grasp.contacts) {
        const core::Vec2 mid = 0.5 * (contact.a + contact.b);
        const core::Vec2 to_center = grasp.center - mid;
        const double length = to_center.norm();
        height(length > kTopInset ? core::Vec2(mid + to_center * (kTopInset / length)) : mid, &top);
      }
      if (!std::isfinite(top)) top = silhouette.origin_W.z();
      // The landing zones.
      double landing = -std::numeric_limits<double>::infinity();
      for (const LandingZone& zone :
           FingerLandingZones(gripper, grasp.center, grasp.theta, grasp.aperture)) {
        for (const Eigen::Vector2d& xy : zone.SamplePoints()) height(xy, &landing);
      }
      if (!std::isfinite(landing)) landing = 0.0;  // no return at all: assume the floor.
      const double tip = DescentTipHeight(gripper, top, landing);
      if (tip > top - kMinInsertionFraction * gripper.insertion_depth) {
        ++r.grasps_skipped;
        continue;
      }
      chosen = &grasp;
      r.part_top_z = top;
      r.landing_max_z = landing;
    }
    r.points += checks.stats().points;
    r.sensing_time_s += checks.stats().sensor_time;
    r.simulated_time_s += checks.stats().sensor_time;
    if (chosen == nullptr) {
      r.outcome = PickOutcome::kNoGrasp;
      r.detail = "every tried grasp's landing zones were occupied";
      continue;
    }
    r.grasp = *chosen;
    if (target < 0) {
      // The origin is on no part (a wall or the table seen through a gap): nothing to aim at.
      r.outcome = PickOutcome::kNoWorkpiece;
      r.detail = "the silhouette's origin lies on no part";
      continue;
    }

    // 5. Execute on a copy of the settled pile.
    mj_copyData(work_.get(), &model, pile.data.get());
    PickRequest request;
    request.center_W = chosen->center;
    request.theta = chosen->theta;
    request.aperture = chosen->aperture;
    request.part_top_z = r.part_top_z;
    request.tip_z = DescentTipHeight(gripper, r.part_top_z, r.landing_max_z);
    request.target_body = scene_.parts()[static_cast<size_t>(target)].body_id;
    request.part_bodies = part_bodies;
    request.rim_z = scenario.bin.height;
    request.floor_z = 0.0;
    r.execution = ExecutePick(model, work_.get(), ids_, gripper, request);
    r.outcome = r.execution->outcome;
    r.detail = r.execution->detail;
    r.simulated_time_s += r.execution->sim_time;
  }
  return set_wall_times();
}

nlohmann::ordered_json PickTrialResultToJson(const PickTrialResult& r) {
  using nlohmann::ordered_json;
  const auto slip = [](const std::optional<PartInHand>& pose) {
    if (!pose) return ordered_json(nullptr);
    return ordered_json{{"mm", pose->slip_mm},
                        {"deg", pose->slip_deg},
                        {"p_HP", {pose->p_HP.x(), pose->p_HP.y(), pose->p_HP.z()}}};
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
  j["sensor_time_s"] = r.sensing_time_s;
  j["planning_time_s"] = r.planning_time_s;
  j["simulated_time_s"] = r.simulated_time_s;
  j["wall_time_s"] = r.wall_time_s;
  if (r.grasp) {
    const core::Grasp& g = *r.grasp;
    j["grasp"] = {{"type", core::GraspTypeName(g.type)},
                  {"center", {g.center.x(), g.center.y()}},
                  {"theta", g.theta},
                  {"aperture", g.aperture},
                  {"score", g.score}};
  } else {
    j["grasp"] = nullptr;
  }
  j["pile_status"] = r.pile_status;
  j["grasps_found"] = r.grasps_found;
  j["grasps_skipped"] = r.grasps_skipped;
  j["target_part"] = r.target_part;
  j["part_top_z"] = r.part_top_z;
  j["landing_max_z"] = r.landing_max_z;
  if (e) {
    j["execution"] = {{"descent_stopped", e->descent_stopped},
                      {"tip_z_reached", e->tip_z_reached},
                      {"target_gripped", e->target_gripped},
                      {"grip_opening", e->grip_opening},
                      {"closing_push_mm", e->closing_push_mm},
                      {"closing_push_deg", e->closing_push_deg},
                      {"lifted_bodies", e->lifted_bodies},
                      {"table_bodies", e->table_bodies},
                      {"sim_time_s", e->sim_time},
                      {"steps", e->steps}};
  }
  return j;
}

}  // namespace binpick::sim
