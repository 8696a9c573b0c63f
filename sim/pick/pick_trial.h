// One complete pick trial of the paper's cell: settle a pile, extract the topmost part's
// silhouette with the simulated laser sensor (break-point following), plan and rank
// grasps, check the fingers' landing zones with a few more measurements, execute the best
// admissible grasp, and record how it ended.
//
// Paired design: the pile, the silhouette and the grasps are shared by every ranking
// criterion; each criterion then ranks, checks and executes on its own copy of the
// settled pile (its landing measurements use their own noise stream).
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <limits>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "core/planner/grasp.h"
#include "core/planner/ranking.h"
#include "core/silhouette/breakpoint_follower.h"
#include "sim/pick/execution.h"
#include "sim/pick/grasp_source.h"
#include "sim/pick/grasp_verification.h"
#include "sim/pick/gripper_model.h"
#include "sim/pick/hand_sensing.h"
#include "sim/pick/outcome.h"
#include "sim/scene/mujoco_handles.h"
#include "sim/scene/pile.h"
#include "sim/scene/scenario.h"
#include "sim/scene/scene.h"
#include "sim/sensor/laser_sensor.h"

namespace binpick::sim {

/// One part tried during a pick, in order: what happened to it.
struct PartAttempt {
  int target_part = -1;      ///< the scene part under the search's origin, -1 if none.
  std::string target_model;  ///< its model's name, "" if none.
  int grasps_found = 0;
  /// "no_workpiece", "no_grasp" (none stable, or none admissible), "released" (the grip
  /// check opened the fingers again), "put_back" (the hold or lift check lowered the part
  /// back), "backed_off" (the guarded descent stopped above the part and the hand left),
  /// or the outcome of the pick executed on it.
  std::string result;
  std::string detail;
  /// Finger opening after closing and the planned aperture (m), when a grasp was closed.
  std::optional<double> grip_opening;
  std::optional<double> aperture;
};

/// A pick's range measurements by what they were for (they sum to PickTrialResult::points).
struct PointsByPhase {
  std::int64_t origin = 0;        ///< step i): the random points, the highest the origin.
  std::int64_t march = 0;         ///< step iii): the marches from the origin to a break.
  std::int64_t following = 0;     ///< step iv): following breaks, bisections included.
  std::int64_t verification = 0;  ///< the landing and contact checks of the grasps tried.
};

/// The measured check that rejected a grasp (sim::PickTrial::CheckLanding).
enum class MeasuredCheck { kLanding, kPalm, kContacts };

/// What the checks before a grasp is executed did, over every part tried: the grasps
/// measured, and the grasps rejected by reason (known geometry first, for free).
struct GraspVerification {
  int checked = 0;   ///< grasps whose landing zones and contacts were measured.
  int wall = 0;      ///< the palm would hit the bin wall.
  int wide = 0;      ///< too close to the maximum opening to come down beside the part.
  int landing = 0;   ///< something high in a landing zone: too little of the part to grip.
  int palm = 0;      ///< something under the palm's footprint higher than its bottom.
  int contacts = 0;  ///< a gap between the search's origin and a contact: not the traced part.
  int slid = 0;      ///< positions along the jaws measured after no representative one passed.
  int slid_admitted = 0;  ///< of them, the one executed (0 or 1 per part).
  PointsByCheck points;   ///< the readings of these checks and of the lift check.

  /// One grasp measured and rejected by `check`.
  void CountRejection(MeasuredCheck check) {
    ++checked;
    ++(check == MeasuredCheck::kPalm       ? palm
       : check == MeasuredCheck::kContacts ? contacts
                                           : landing);
  }
  GraspVerification& operator+=(const GraspVerification& o) {
    checked += o.checked;
    wall += o.wall;
    wide += o.wide;
    landing += o.landing;
    palm += o.palm;
    contacts += o.contacts;
    slid += o.slid;
    slid_admitted += o.slid_admitted;
    points += o.points;
    return *this;
  }
};

/// How one criterion's pick ended.
struct PickTrialResult {
  std::string criterion;
  PickOutcome outcome = PickOutcome::kPhysicsFailure;
  std::string detail;  ///< one line: why this outcome.
  /// The pile's status ("settled", "not_settled", "exploded", "lost_parts").
  std::string pile_status;
  /// Drops made for this trial's pile (1 unless an earlier drop blew up, see
  /// kMaxPileDraws) and why each discarded one was discarded.
  int pile_draws = 1;
  std::vector<std::string> pile_discarded;
  /// The executed grasp (with this criterion's score), if one was executed.
  std::optional<core::Grasp> grasp;
  int grasps_found = 0;    ///< stable grasps on the silhouette.
  int grasps_skipped = 0;  ///< rejected (bin wall, landing zones) before the executed one.
  int parts_tried = 0;     ///< silhouettes extracted for this pick (the topmost part first).
  std::vector<PartAttempt> attempts;  ///< one per part tried, in order.
  /// The measured heights around the executed grasp: the part's top (highest reading at
  /// its centre and contacts) and the highest point of its landing zones (world z, m).
  double part_top_z = 0.0;
  double landing_max_z = 0.0;
  /// The lowest height measured just inside the two contacts: the fingertips descend
  /// insertion_depth below it (world z, m).
  double grip_z = 0.0;
  int target_part = -1;      ///< index into Scene::parts() of the intended part, -1 if none.
  std::string target_model;  ///< its workpiece model's name, "" if none.
  /// The silhouette search's origin (the highest random point), world frame; NaN if none.
  Eigen::Vector3d origin_W = Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());
  /// The executed grasp of a grasp source (dense-antipodal, exec:...), if one was executed;
  /// `grasp` stays empty then.
  std::optional<PlannedGrasp> planned_grasp;
  std::optional<PickResult> execution;  ///< the physical pick, if one ran.
  std::int64_t points = 0;              ///< range measurements: silhouette + checks.
  /// The same by phase, and the checks before the executed grasp: for the silhouette
  /// pipeline's picks (a grasp source's points are its own, counted in `points` only).
  std::optional<PointsByPhase> points_by_phase;
  std::optional<GraspVerification> verification;
  double sensing_time_s = 0.0;    ///< simulated sensor time of those points.
  double planning_time_s = 0.0;   ///< wall-clock planning + ranking time.
  double simulated_time_s = 0.0;  ///< sensor time + simulated pick time.
  double wall_time_s = 0.0;       ///< wall-clock time of the whole trial / criteria.
  /// An external planner's CPU time (user + system, wait4), s; nullopt for the others.
  std::optional<double> planning_cpu_time_s;
  nlohmann::json planner_info;  ///< a protocol-2 reply's "info" object, or null.
  /// "binpick-planner/1" when the planner refused the protocol-2 request and was asked
  /// again in protocol 1 (SourcePlan::request_protocol); "" otherwise.
  std::string planner_request_protocol;
  std::string planner_stderr;  ///< the tail of an external planner's standard error.
};

/// What the sensor and the planner found on one part: shared by every criterion of a
/// trial.
struct SensedPart {
  core::BreakpointResult silhouette;  ///< with every measurement in `silhouette.trace`.
  core::Silhouette normalized;        ///< what the planner worked on.
  std::vector<core::Grasp> grasps;    ///< every stable grasp, the planner's order.
  std::string plan_error;             ///< why there are no grasps, if the silhouette was unusable.
  double plan_time = 0.0;             ///< wall-clock seconds of planning.
  std::int64_t points = 0;
  double sensor_time = 0.0;
  /// The origin as the laser measured it, against the bin floor and the sensor's noise:
  /// what decides whether there is anything to pick (OriginAboveFloor).
  OriginReading origin;
  /// The scene part under the origin, -1 if none: ground truth, the records' label only.
  int target = -1;
};

/// Whether a search that found no workpiece is repeated elsewhere, the parts tried so far
/// excluded: its origin lies measurably above the floor (OriginAboveFloor: a part thinner
/// than dz lying on it, a wall's edge, chains that made no outline), so it says nothing of
/// the rest of the bin. An origin at floor height, or no return at all, means the bin is
/// empty as far as the laser can tell.
bool SearchElsewhere(const SensedPart& sensed);

/// Watches a trial as it happens (snapshots, debugging). Every call is optional; none may
/// change the state it is shown.
class PickTrialObserver {
 public:
  virtual ~PickTrialObserver() = default;
  /// The settled pile, as it is sensed.
  virtual void OnPile(const mjData& /*pile*/) {}
  /// Part k (0: the topmost) has been sensed and planned on.
  virtual void OnPart(int /*k*/, const SensedPart& /*part*/) {}
  /// `criterion` ranked part k's grasps: best first, scores filled.
  virtual void OnRanked(const std::string& /*criterion*/, int /*k*/,
                        const std::vector<core::Grasp>& /*ranked*/) {}
  /// `criterion`'s pick reached a checkpoint (sim/pick_execution.h).
  virtual void OnCheckpoint(const std::string& /*criterion*/, PickCheckpoint /*checkpoint*/,
                            const mjData& /*data*/) {}
  /// Who sees every simulation step of `criterion`'s picks ("": of the pile's settling),
  /// or nullptr (the default: nobody, at no cost).
  virtual StepObserver* StepsOf(const std::string& /*criterion*/) { return nullptr; }
};

/// --evaluate-all: every candidate grasp of one settled pile executed from the same saved
/// state, so each has its own physical outcome.
struct CandidateOutcome {
  int grasp = -1;           ///< index into CandidateEvaluation::grasps.
  bool admissible = false;  ///< passed the bin-wall and landing-zone checks.
  /// The check that rejected it, when it is not admissible.
  MeasuredCheck rejected_by = MeasuredCheck::kLanding;
  PickTrialResult result;  ///< its pick (criterion empty); no_grasp when inadmissible.
};

struct CandidateEvaluation {
  /// The pile's status, and the outcome when no candidate could be formed (pile blew up,
  /// no workpiece, no grasp on any part tried).
  PickTrialResult common;
  int part = -1;  ///< which part tried (0: the topmost) the candidates are on; -1: none.
  core::Silhouette silhouette;      ///< that part's normalised silhouette.
  std::vector<core::Grasp> grasps;  ///< all its stable grasps, the planner's order.
  /// Per grasp: not ruled out by known geometry (bin wall, maximum opening); only these
  /// are candidates.
  std::vector<bool> feasible;
  /// For each criterion (the run's order), every grasp's score (index as `grasps`).
  std::vector<std::vector<double>> scores;
  /// The candidates executed: the union of every criterion's `k` best grasps that are
  /// not ruled out by known geometry, in increasing grasp index.
  std::vector<CandidateOutcome> candidates;
};

/// Runs trials on one thread: owns the compiled scene (with the gripper and the table)
/// and a working mjData.
class PickTrial {
 public:
  /// Builds the scene of `scenario` with the gripper of scenario.gripper. Throws
  /// core::InputError for bad workpieces, MujocoError if MuJoCo rejects the model.
  explicit PickTrial(const Scenario& scenario);

  /// Trial `index` of a run with master `seed`: one result per criterion, in order. A
  /// criterion is a ranking criterion of the paper's pipeline (core/ranking.h) or a grasp
  /// source (sim/grasp_source.h: "dense-antipodal", "exec:COMMAND"), which senses the
  /// same settled pile with the depth camera and plans on its own.
  /// Throws core::InputError for an unknown criterion name.
  std::vector<PickTrialResult> Run(std::uint64_t seed, std::int64_t index,
                                   const std::vector<std::string>& criteria);

  /// Trial `index` with --evaluate-all `k`: the pile and the parts as Run senses them;
  /// on the first part with a stable grasp, each criterion's k best grasps (those the bin
  /// wall or the opening do not rule out), deduplicated, each checked and executed from
  /// the settled pile. Candidate checks use their own noise stream per grasp, so a
  /// candidate's outcome does not depend on which criteria asked for it.
  CandidateEvaluation EvaluateAll(std::uint64_t seed, std::int64_t index,
                                  const std::vector<std::string>& criteria, int k);

  /// One pick with `criterion` from the settled state `data` (a pile, or what an earlier
  /// pick left: the hand anywhere, parts already placed removed by the caller), in place:
  /// `data` ends in the state after the pick. As in Run, the state first runs briefly
  /// under the pick physics; sensing, checks and execution are as in Run; every random
  /// stream derives from `stream_seed`. Throws core::InputError for an
  /// unknown criterion name. `data` must belong to scene().model().
  PickTrialResult PickFrom(mjData* data, std::uint64_t stream_seed, const std::string& criterion);

  /// The pile of trial `index` as a pick senses it: GeneratePile, then kResettleTime under
  /// the pick physics (physics.pick), ground truth from that state. A blow-up in either
  /// phase is status kExploded with the reason in detail.
  PileResult SettledPile(std::uint64_t seed, std::int64_t index);

  /// The longest an external planner (exec:COMMAND) may take to reply, s (default 30).
  void set_planner_timeout(double seconds);

  /// Executed grasps per pick of a grasp source (default 1): after a failed attempt
  /// (missed, approach_collision, dropped_lift) the next executable grasps of the same
  /// reply are tried on the state it left, each attempt recorded in `attempts`.
  void set_planner_attempts(int attempts);

  /// Adds an in-process grasp source (a planner of a language binding, say): a criterion
  /// named source->name() picks with it, as with the built-in sources. Not cleared by
  /// set_planner_timeout.
  void AddGraspSource(std::unique_ptr<GraspSource> source);

  /// Watches the following trials (nullptr: none). Not owned.
  void set_observer(PickTrialObserver* observer) { observer_ = observer; }

  const Scene& scene() const { return scene_; }

 private:
  /// How a grasp passed its checks: the heights the descent is set from.
  struct Admission {
    double part_top_z = 0.0;
    double grip_z = 0.0;
    double landing_max_z = 0.0;
  };
  /// The readings cache for the checks of `sensed`'s grasps, measuring with `checks`,
  /// holding its trace; readings next to its outline are not reused.
  ReadingCache CheckReadings(const SensedPart& sensed, LaserSensor* checks) const;
  /// Why a grasp is not tried: "" if it may be; else the free geometric reason.
  std::string RuledOutByGeometry(const core::Grasp& grasp) const;
  /// Measures the part's heights at the grasp and its landing zones with `checks` (and,
  /// under planner.verify "full", the palm's footprint and the walks to the contacts);
  /// nullopt if the pads would not get far enough down the part's side (kLanding in
  /// `rejected`), the palm would meet something (kPalm) or a contact is not on the traced
  /// part (kContacts).
  std::optional<Admission> CheckLanding(const SensedPart& sensed, const core::Grasp& grasp,
                                        ReadingCache* cache, MeasuredCheck* rejected) const;
  /// planner.slide_step: the `rejected` grasps (ruled out by the wall or a measured check
  /// at their representative position), in turn, moved along their jaws; the first
  /// position admitted (with its admission), counted in `checks`.
  std::optional<std::pair<core::Grasp, Admission>> SlideAlongJaws(
      const SensedPart& sensed, const std::vector<const core::Grasp*>& rejected,
      ReadingCache* cache, GraspVerification* checks) const;
  /// Executes `grasp` on `data` and records it in `result`.
  /// With `grip_check`, the pick releases a grasp whose fingers close far inside the
  /// planned aperture (PickRequest::grip_check_tolerance), the hold check runs, and with
  /// `lift_sensor` (the checks' sensor, on `data`) the lift check too; its points are
  /// the sensor's.
  void Execute(const SensedPart& sensed, const core::Grasp& grasp, const Admission& admission,
               mjData* data, PickTrialResult* result, bool grip_check = false,
               LaserSensor* lift_sensor = nullptr);

  /// The lift check of `grasp` on `sensed` (sim/pick/lift_check.h), measuring with `sensor`.
  std::function<LiftAnswer(const mjData&, double, bool)> LiftCheck(const SensedPart& sensed,
                                                              const core::Grasp& grasp,
                                                              LaserSensor* sensor) const;

  /// Runs the settled pile kResettleTime under the pick physics (in place); the reason
  /// if it blew up, else "".
  std::string Resettle(mjData* pile);
  SensedPart Sense(const mjData& state, std::uint64_t sensor_seed, std::uint64_t search_seed,
                   const std::vector<core::SearchRegion::Disc>& excluded) const;
  static std::vector<core::SearchRegion::Disc> Exclusions(const std::vector<SensedPart>& parts);
  /// Part k of a pick, sensed on demand after parts 0..k-1 (which its search excludes);
  /// `stream` maps a stream number to its seed.
  const SensedPart& SensePart(const mjData& state,
                              const std::function<std::uint64_t(std::uint64_t)>& stream, int k,
                              std::vector<SensedPart>* parts) const;
  /// Adds one part's points and times; sets origin, target and the no_workpiece /
  /// no_grasp outcomes.
  void Record(const SensedPart& sensed, PickTrialResult* result) const;
  /// Tries the parts sensed_at(0), sensed_at(1), ... (at most planner.max_parts_tried) until a
  /// grasp is executed on `data` (after prepare()); true if one was. Every part but the
  /// last gets the grip check; after a grasp it released, the next parts are sensed
  /// again from `data` (the state the attempt left), excluding the parts tried, and if
  /// no later grasp is executed the released attempt's outcome (missed) stands.
  bool PickOnParts(const std::function<const SensedPart&(int)>& sensed_at,
                   const core::Criterion& criterion,
                   const std::function<std::uint64_t(int)>& check_seed,
                   const std::function<void()>& prepare, mjData* data, PickTrialResult* result);
  void RankCheckExecute(const SensedPart& sensed, int k, const core::Criterion& criterion,
                        std::uint64_t check_seed, mjData* data, PickTrialResult* result,
                        bool grip_check = false);
  /// EvaluateAll's ranking: every criterion's scores of out->grasps (into out->scores,
  /// with out->feasible); which grasps are among some criterion's k best feasible ones.
  std::vector<bool> ScoreCandidates(const std::vector<const core::Criterion*>& ranked, int k,
                                    CandidateEvaluation* out);
  /// EvaluateAll's execution: each wanted grasp of `chosen`, from the same settled `pile`,
  /// its landing checks on the stream of trial (seed, index).
  void ExecuteCandidates(const SensedPart& chosen, const mjData& pile,
                         const std::vector<bool>& wanted, std::uint64_t seed, std::int64_t index,
                         CandidateEvaluation* out);

  /// The source `name` (made once per trial object), or nullptr for a ranking criterion.
  GraspSource* Source(const std::string& name);
  /// One pick by a grasp source: senses `state`, plans, and executes its first executable
  /// grasp on `data` (after prepare()). `seed` is the depth frame's noise seed.
  // The request's cell fields: every part's body (for the outcome label), the bin's rim
  // and floor, the sleep manager and the observer's hooks for `criterion`.
  void FillCellRequest(const std::string& criterion, PickRequest* request) const;
  void PickWithSource(GraspSource& source, const mjData& state, std::uint64_t seed,
                      const std::function<void()>& prepare, mjData* data, PickTrialResult* result);
  /// Executes one grasp of a source on `data` (its request built by ToPickRequest).
  void ExecutePlanned(const PlannedGrasp& grasp, PickRequest request, int part, mjData* data,
                      PickTrialResult* r);

  Scene scene_;
  /// The scene's model with the solver settings of physics.pick (same sizes, so the
  /// settled pile's mjData runs on it unchanged).
  ModelPtr pick_model_;
  GripperIds ids_;
  DataPtr work_;
  /// The last trial's pile mjData, reused by the next SettledPile (GeneratePile's recycled).
  DataPtr spare_pile_;
  /// Sleeping parts during picks, on pick_model_ (null when physics.pick.sleep_time is 0).
  std::unique_ptr<PartSleep> sleep_;
  PickTrialObserver* observer_ = nullptr;
  /// RankingContext::seed of the current trial: core::RankingSeed(seed, index), as
  /// `binpick rank` derives it offline.
  std::uint64_t ranking_seed_ = 0;
  double planner_timeout_s_ = 30.0;
  int planner_attempts_ = 1;
  std::vector<std::pair<std::string, std::unique_ptr<GraspSource>>> sources_;
  std::vector<std::unique_ptr<GraspSource>> added_sources_;
};

/// The record `binpick pick` prints: outcome, slip, points, times, the grasp, details.
nlohmann::ordered_json PickTrialResultToJson(const PickTrialResult& result);

/// The parts tried, in order, as a JSON array (`binpick pick` and the trial records).
nlohmann::ordered_json PartAttemptsToJson(const std::vector<PartAttempt>& attempts);

}  // namespace binpick::sim
