// Settled piles: parts dropped into the bin at seeded random poses and simulated until
// every one is still (or the time runs out), with the ground truth later stages score
// against.
#pragma once

#include <Eigen/Geometry>
#include <cstdint>
#include <string>
#include <vector>

#include "core/geometry/silhouette.h"
#include "sim/scene/scene.h"
#include "sim/scene/step_observer.h"

namespace binpick::sim {

/// How pile generation ended. Only kSettled piles should be picked from; the others are
/// reported, never thrown.
enum class PileStatus {
  kSettled,     ///< every part still for drop.settle.still_time.
  kNotSettled,  ///< drop.settle.timeout reached with parts still moving.
  kExploded,    ///< NaN or huge velocities, or a MuJoCo warning (e.g. buffer overflow).
  kLostParts,   ///< a part came to rest (or fell) outside the bin.
};

/// "settled", "not_settled", "exploded", "lost_parts".
const char* PileStatusName(PileStatus status);

/// The truth about one part of a settled pile.
struct PartTruth {
  int part = 0;                                              ///< index into Scene::parts().
  int workpiece = 0;                                         ///< index into Scene::workpieces().
  std::string model;                                         ///< Workpiece::name.
  core::Vec3 p_WP = core::Vec3::Zero();                      ///< part frame origin.
  Eigen::Quaterniond q_WP = Eigen::Quaterniond::Identity();  ///< part frame orientation.
  double top_z = 0.0;                                        ///< highest point of the part, m.
  bool in_bin = true;  ///< inside the bin's inner walls and above the ground.
};

/// Ground truth of a pile.
struct GroundTruth {
  std::vector<PartTruth> parts;  ///< one per Scene::parts(), same order.
  int topmost = -1;              ///< part with the highest point among in-bin parts; -1 none.
  /// Top-view outline of the topmost part (TopViewOutline); empty when topmost < 0.
  core::Silhouette topmost_outline;
};

struct PileResult {
  PileStatus status = PileStatus::kNotSettled;
  std::string detail;      ///< why, for any status but kSettled; "" otherwise.
  std::uint64_t seed = 0;  ///< the master seed given.
  int trial_index = 0;
  std::uint64_t pile_seed = 0;  ///< PileSeed(seed, trial_index): the drop's own stream.
  DataPtr data;                 ///< the final state (valid for every status); belongs to the
                                ///< Scene's model, which must outlive it.
  GroundTruth truth;            ///< from `data`; empty when status is kExploded.
  double sim_time = 0.0;        ///< simulated seconds until settled or stopped.
  int steps = 0;                ///< mj_step calls.
  int max_contacts = 0;         ///< most contacts in one step (buffer: model().nconmax).
  int max_constraints = 0;      ///< most constraint rows in one step (model().njmax).
  /// Which drop this is: 0 is the trial's own; a drop that blew up is replaced by the
  /// next one (see kMaxPileDraws).
  int draw = 0;
  /// Why the earlier drops of this trial were discarded, one line each, in order.
  std::vector<std::string> discarded;
};

/// Drops per trial: a drop whose simulation blows up while settling (a thin pin driven
/// through a hull by a coarse step, say) is a failure of the simulator, not a pile a
/// cell could meet, so it is dropped again from the next seeded draw; the pile is
/// `exploded` only when every draw blew up.
inline constexpr int kMaxPileDraws = 6;

/// The drop's random stream seed for trial `trial_index` of a run with master `seed`
/// (splitmix64 of both).
std::uint64_t PileSeed(std::uint64_t seed, int trial_index);

/// The seed of draw `draw` of a trial: PileSeed itself for draw 0.
std::uint64_t PileDrawSeed(std::uint64_t seed, int trial_index, int draw);

/// Drops every part of the scene's scenario and settles them, from draw `first_draw`
/// on: a drop that explodes is replaced by the next draw, up to kMaxPileDraws in all.
/// Deterministic: the same (scene, seed, trial_index) gives a bitwise-identical
/// data->qpos. Thread-safe for one Scene shared by several threads. `recycled`, if given,
/// is an mjData of the scene (an earlier PileResult::data) reset and reused instead of
/// a new one: the same results, without the allocation. `observer`, if set, sees every
/// settling step of every draw (each draw starts with the phase "settle").
PileResult GeneratePile(const Scene& scene, std::uint64_t seed, int trial_index,
                        int first_draw = 0, DataPtr recycled = nullptr,
                        StepObserver* observer = nullptr);

/// Ground truth of the state in `data` (mj_kinematics is run on a copy of nothing: it
/// reads xpos/xquat, so call mj_forward or mj_kinematics first).
GroundTruth ComputeGroundTruth(const Scene& scene, const mjData& data);

}  // namespace binpick::sim
