// sim::PickTrial: the settled pile, the run of every criterion on it (Run), every
// candidate's own outcome (EvaluateAll) and one pick of a clearing run (PickFrom). The
// sensing is in pick_trial_sensing.cc, the parts tried and the grasp admission in
// pick_trial_attempts.cc, the JSON records in pick_trial_json.cc.
#include "sim/pick/pick_trial.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <stdexcept>

#include "core/errors.h"
#include "core/planner/ranking.h"
#include "sim/pick/pick_trial_common.h"
#include "sim/pick/silhouette_trial.h"
#include "sim/scene/pile.h"
#include "sim/sensor/depth_camera.h"
#include "sim/sensor/laser_sensor.h"

namespace binpick::sim {

using pick_trial_internal::Clock;
using pick_trial_internal::GripperBodies;
using pick_trial_internal::kPartStride;
using pick_trial_internal::Mix;
using pick_trial_internal::Seconds;

namespace {

// --evaluate-all: candidate g's landing checks read this stream + g (one per grasp, so a
// candidate's outcome does not depend on which criteria chose it).
constexpr std::uint64_t kCandidateCheckStream = std::uint64_t{1} << 32;
// Simulated time the settled pile runs under the pick physics before it is sensed.
constexpr double kResettleTime = 0.2;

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

// Hands a trial's pile mjData to the next trial when it goes out of scope.
class SparePile {
 public:
  SparePile(PileResult* pile, DataPtr* spare) : pile_(pile), spare_(spare) {}
  ~SparePile() {
    if (pile_->data) *spare_ = std::move(pile_->data);
  }
  SparePile(const SparePile&) = delete;
  SparePile& operator=(const SparePile&) = delete;

 private:
  PileResult* pile_;
  DataPtr* spare_;
};

// A copy of the scene's model with the pick-phase solver settings.
ModelPtr MakePickModel(const mjModel& scene_model, const PickPhysicsDef& pick) {
  ModelPtr m(mj_copyModel(nullptr, &scene_model));
  if (!m) throw std::runtime_error("mj_copyModel failed");
  m->opt.timestep = pick.timestep;
  m->opt.solver = pick.solver == "PGS" ? mjSOL_PGS : pick.solver == "CG" ? mjSOL_CG : mjSOL_NEWTON;
  m->opt.iterations = pick.iterations;
  m->opt.tolerance = pick.tolerance;
  m->opt.cone = pick.cone == "elliptic" ? mjCONE_ELLIPTIC : mjCONE_PYRAMIDAL;
  m->opt.impratio = pick.impratio;
  m->opt.noslip_iterations = pick.noslip_iterations;
  return m;
}

}  // namespace

PickTrial::PickTrial(const Scenario& scenario)
    : scene_(BuildPickScene(scenario)),
      pick_model_(MakePickModel(scene_.model(), scenario.physics.pick)),
      ids_(FindGripperIds(scene_.model())),
      work_(scene_.MakeData()) {
  if (scenario.physics.pick.sleep_time > 0.0) {
    std::vector<int> bodies;
    for (const ScenePart& p : scene_.parts()) bodies.push_back(p.body_id);
    PartSleepDef def;
    def.time_to_sleep = scenario.physics.pick.sleep_time;
    sleep_ = std::make_unique<PartSleep>(pick_model_.get(), std::move(bodies), def);
  }
}

std::string PickTrial::Resettle(mjData* pile) {
  mjData* d = work_.get();
  CopyDataInUse(*pick_model_, *pile, d);
  const int steps = static_cast<int>(std::ceil(kResettleTime / pick_model_->opt.timestep));
  StepObserver* const watch = observer_ != nullptr ? observer_->StepsOf("") : nullptr;
  for (int i = 0; i < steps; ++i) {
    mj_step(pick_model_.get(), d);
    if (watch != nullptr) watch->OnStep(*pick_model_, *d);
    for (int k = 0; k < pick_model_->nv; ++k) {
      if (!std::isfinite(d->qvel[k]) || std::abs(d->qvel[k]) > kMaxPhysicalSpeed) {
        return "velocity " + std::to_string(d->qvel[k]) + " at dof " + std::to_string(k) +
               " at t = " + std::to_string(d->time) + " s";
      }
    }
  }
  CopyDataInUse(*pick_model_, *d, pile);
  return "";
}

PileResult PickTrial::SettledPile(std::uint64_t seed, std::int64_t index) {
  std::vector<std::string> discarded;
  DataPtr recycled = std::move(spare_pile_);
  for (int draw = 0;;) {
    PileResult pile = GeneratePile(scene_, seed, static_cast<int>(index), draw, std::move(recycled),
                                   observer_ != nullptr ? observer_->StepsOf("") : nullptr);
    discarded.insert(discarded.end(), pile.discarded.begin(), pile.discarded.end());
    pile.discarded = discarded;
    if (pile.status == PileStatus::kExploded) return pile;
    // The pile settled under the settling physics; it takes the pick physics' contact
    // forces (another friction cone and impratio jolt it a little) before it is sensed.
    // A blow-up there is the simulator's too: the next draw replaces it.
    if (const std::string why = Resettle(pile.data.get()); !why.empty()) {
      pile.status = PileStatus::kExploded;
      pile.detail = "under the pick physics: " + why;
      if (pile.draw + 1 >= kMaxPileDraws) return pile;
      discarded.push_back("draw " + std::to_string(pile.draw) + ": " + pile.detail);
      draw = pile.draw + 1;
      recycled = std::move(pile.data);
      continue;
    }
    mj_forward(pick_model_.get(), pile.data.get());
    pile.truth = ComputeGroundTruth(scene_, *pile.data);
    return pile;
  }
}

std::vector<PickTrialResult> PickTrial::Run(std::uint64_t seed, std::int64_t index,
                                            const std::vector<std::string>& criteria) {
  const auto trial_start = Clock::now();
  ranking_seed_ = core::RankingSeed(seed, index);
  // Each criterion: a grasp source, or a ranking criterion of the paper's pipeline.
  std::vector<GraspSource*> sources;
  std::vector<const core::Criterion*> ranked;
  for (const std::string& name : criteria) {
    sources.push_back(Source(name));
    ranked.push_back(sources.back() != nullptr ? nullptr : &core::FindCriterion(name));
  }

  std::vector<PickTrialResult> results(criteria.size());
  for (size_t c = 0; c < criteria.size(); ++c) results[c].criterion = criteria[c];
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

  // 1. The pile (its mjData goes back to spare_pile_ however the trial ends).
  PileResult pile = SettledPile(seed, index);
  const SparePile keep_pile(&pile, &spare_pile_);
  for (PickTrialResult& r : results) {
    r.pile_status = PileStatusName(pile.status);
    r.pile_draws = pile.draw + 1;
    r.pile_discarded = pile.discarded;
  }
  if (pile.status == PileStatus::kExploded) {
    for (PickTrialResult& r : results) {
      r.outcome = PickOutcome::kPhysicsFailure;
      r.detail = "pile: " + pile.detail;
    }
    return set_wall_times();
  }

  if (observer_ != nullptr) observer_->OnPile(*pile.data);

  // 2.-3. The silhouette of the topmost part and its stable grasps, shared by every
  // criterion; the next part's (excluding those before) only when a criterion needs it.
  std::vector<SensedPart> parts;
  const auto stream = [&](std::uint64_t s) { return TrialStreamSeed(seed, index, s); };
  const auto sensed_at = [&](int k) -> const SensedPart& {
    return SensePart(*pile.data, stream, k, &parts);
  };

  // 4. Per criterion: rank, check landing zones, execute on a copy of the settled pile.
  for (size_t c = 0; c < criteria.size(); ++c) {
    const auto check_seed = [&](int k) {
      return TrialStreamSeed(seed, index,
                             kCheckSensorStream + c + kPartStride * static_cast<std::uint64_t>(k));
    };
    const auto prepare = [&]() { CopyDataInUse(*pick_model_, *pile.data, work_.get()); };
    if (sources[c] != nullptr) {
      // The same frame for every source: paired on the sensing as on the pile.
      PickWithSource(*sources[c], *pile.data, stream(kDepthCameraStream), prepare, work_.get(),
                     &results[c]);
      continue;
    }
    PickOnParts(sensed_at, *ranked[c], check_seed, prepare, work_.get(), &results[c]);
  }
  return set_wall_times();
}

CandidateEvaluation PickTrial::EvaluateAll(std::uint64_t seed, std::int64_t index,
                                           const std::vector<std::string>& criteria, int k) {
  if (k < 1)
    throw core::InputError("--evaluate-all: K must be at least 1, got " + std::to_string(k));
  const auto trial_start = Clock::now();
  ranking_seed_ = core::RankingSeed(seed, index);
  std::vector<const core::Criterion*> ranked;
  for (const std::string& name : criteria) {
    core::ThrowUnless(!IsGraspSourceName(name),
                      "--evaluate-all: '" + name +
                          "' is a grasp source, not a ranking criterion of the paper's grasps");
    ranked.push_back(&core::FindCriterion(name));
  }
  CandidateEvaluation out;
  PickTrialResult& common = out.common;
  const auto finish = [&]() {
    common.wall_time_s = Seconds(trial_start);
    return out;
  };

  PileResult pile = SettledPile(seed, index);
  const SparePile keep_pile(&pile, &spare_pile_);
  common.pile_status = PileStatusName(pile.status);
  common.pile_draws = pile.draw + 1;
  common.pile_discarded = pile.discarded;
  if (pile.status == PileStatus::kExploded) {
    common.outcome = PickOutcome::kPhysicsFailure;
    common.detail = "pile: " + pile.detail;
    return finish();
  }
  if (observer_ != nullptr) observer_->OnPile(*pile.data);

  // The parts as Run tries them: the first with a stable grasp and a target carries the
  // candidates.
  std::vector<SensedPart> parts;
  const auto stream = [&](std::uint64_t s) { return TrialStreamSeed(seed, index, s); };
  const SensedPart* chosen = nullptr;
  const int max_parts = scene_.scenario().planner.max_parts_tried;
  for (int p = 0; p < max_parts && chosen == nullptr; ++p) {
    const SensedPart& sensed = SensePart(*pile.data, stream, p, &parts);
    Record(sensed, &common);
    if (sensed.silhouette.status == core::BreakpointStatus::kNoWorkpiece) {
      if (SearchElsewhere(sensed)) continue;
      return finish();
    }
    if (sensed.grasps.empty()) continue;
    if (!OriginAboveFloor(sensed.origin)) {
      common.outcome = PickOutcome::kNoWorkpiece;
      common.detail = OriginOnFloorReason(sensed.origin);
      continue;
    }
    chosen = &sensed;
    out.part = p;
  }
  if (chosen == nullptr) return finish();
  out.silhouette = chosen->normalized;
  out.grasps = chosen->grasps;

  const auto rank_start = Clock::now();
  const std::vector<bool> wanted = ScoreCandidates(ranked, k, &out);
  common.planning_time_s += Seconds(rank_start);
  ExecuteCandidates(*chosen, *pile.data, wanted, seed, index, &out);
  return finish();
}

std::vector<bool> PickTrial::ScoreCandidates(const std::vector<const core::Criterion*>& ranked,
                                             int k, CandidateEvaluation* out) {
  // Every criterion's scores, and its k best grasps not ruled out by known geometry.
  core::RankingContext context(out->silhouette, PlannerGrasper(scene_.scenario()));
  context.seed = ranking_seed_;
  std::vector<bool> wanted(out->grasps.size(), false);
  for (const core::Grasp& g : out->grasps) out->feasible.push_back(RuledOutByGeometry(g).empty());
  for (size_t c = 0; c < ranked.size(); ++c) {
    std::vector<double> scores;
    for (const core::Grasp& g : out->grasps) scores.push_back(ranked[c]->score(g, context));
    std::vector<size_t> order(out->grasps.size());
    for (size_t g = 0; g < order.size(); ++g) order[g] = g;
    std::stable_sort(order.begin(), order.end(),
                     [&](size_t a, size_t b) { return scores[a] > scores[b]; });
    int taken = 0;
    for (size_t g : order) {
      if (taken == k) break;
      if (!out->feasible[g]) continue;
      wanted[g] = true;
      ++taken;
    }
    out->scores.push_back(std::move(scores));
  }
  return wanted;
}

void PickTrial::ExecuteCandidates(const SensedPart& chosen, const mjData& pile,
                                  const std::vector<bool>& wanted, std::uint64_t seed,
                                  std::int64_t index, CandidateEvaluation* out) {
  for (size_t g = 0; g < out->grasps.size(); ++g) {
    if (!wanted[g]) continue;
    CandidateOutcome candidate;
    candidate.grasp = static_cast<int>(g);
    PickTrialResult& r = candidate.result;
    r = out->common;
    r.grasp = out->grasps[g];
    CopyDataInUse(*pick_model_, pile, work_.get());
    LaserSensor checks(scene_.model(), *work_, scene_.scenario().sensor,
                       TrialStreamSeed(seed, index, kCandidateCheckStream + g),
                       GripperBodies(ids_));
    MeasuredCheck& rejected = candidate.rejected_by;
    ReadingCache readings = CheckReadings(chosen, &checks);
    const std::optional<Admission> admission =
        CheckLanding(chosen, out->grasps[g], &readings, &rejected);
    r.points += checks.stats().points;
    r.points_by_phase->verification += checks.stats().points;
    r.verification->points += ReadingsByCheck(readings, checks.stats().points);
    if (admission) {
      ++r.verification->checked;
    } else {
      r.verification->CountRejection(rejected);
    }
    r.sensing_time_s += checks.stats().sensor_time;
    r.simulated_time_s += checks.stats().sensor_time;
    const auto start = Clock::now();
    if (admission) {
      candidate.admissible = true;
      Execute(chosen, out->grasps[g], *admission, work_.get(), &r);
    } else {
      r.outcome = PickOutcome::kNoGrasp;
      r.detail = rejected == MeasuredCheck::kPalm       ? "the palm's footprint is occupied"
                 : rejected == MeasuredCheck::kContacts ? "a contact is off the traced part"
                                                        : "the landing zones are occupied";
    }
    r.wall_time_s = Seconds(start);
    out->candidates.push_back(std::move(candidate));
  }
}

PickTrialResult PickTrial::PickFrom(mjData* data, std::uint64_t stream_seed,
                                    const std::string& criterion) {
  const auto start = Clock::now();
  GraspSource* source = Source(criterion);
  const core::Criterion* ranked = source != nullptr ? nullptr : &core::FindCriterion(criterion);
  PickTrialResult r;
  r.criterion = criterion;
  r.pile_status = "settled";
  ranking_seed_ = Mix(stream_seed);  // a pick of a clearing run has no trial index
  if (const std::string why = Resettle(data); !why.empty()) {
    r.outcome = PickOutcome::kPhysicsFailure;
    r.detail = "pile under the pick physics: " + why;
    r.wall_time_s = Seconds(start);
    return r;
  }
  if (observer_ != nullptr) observer_->OnPile(*data);
  const auto stream = [&](std::uint64_t s) { return Mix(stream_seed + s); };
  if (source != nullptr) {
    PickWithSource(
        *source, *data, stream(kDepthCameraStream), [] {}, data, &r);
    r.wall_time_s = Seconds(start);
    return r;
  }
  std::vector<SensedPart> parts;
  const auto sensed_at = [&](int k) -> const SensedPart& {
    return SensePart(*data, stream, k, &parts);
  };
  const auto check_seed = [&](int k) {
    return Mix(stream_seed + kCheckSensorStream + kPartStride * static_cast<std::uint64_t>(k));
  };
  PickOnParts(
      sensed_at, *ranked, check_seed, [] {}, data, &r);
  r.wall_time_s = Seconds(start);
  return r;
}

}  // namespace binpick::sim
