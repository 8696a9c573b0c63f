// Clearing a bin: from one settled pile, pick again and again from whatever the
// previous picks left, until the bin is empty or K picks in a row fail
// (Dex-Net 4.0's bin-clearing protocol: Mahler et al., Science Robotics 2019).
// Each criterion clears its own copy of the same settled pile (the paired
// design).
//
// One pick is sim::PickTrial::PickFrom on the CURRENT state of the cell (the
// same sensing, planning, ranking, landing checks and execution as a trial's
// pick).
//
// Between picks the cell is tidied as a real one would be: every part that is
// no longer in the bin (on the table after a pick, or fallen outside) is moved
// to a parking area on the ground far from the cell, at rest, where nothing can
// touch it again.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "sim/scene/mujoco_handles.h"
#include "sim/pick/pick_trial.h"
#include "sim/scene/scenario.h"
#include "sim/scene/scene.h"

namespace binpick::sim {

/// Default K of --clear: the run ends after this many failed picks in a row.
/// Five: with fresh sensor noise at every attempt a pile the planner fails on
/// five times in a row is, in our runs, one it keeps failing on; larger K
/// mostly adds simulated time.
inline constexpr int kDefaultClearFailures = 5;

/// How a clearing run ended.
enum class ClearingEnd {
  kCleared,        ///< no part left in the bin.
  kFailures,       ///< K picks in a row failed.
  kPhysicsFailure, ///< the pile or a pick became unstable; the state cannot be
                   ///< trusted.
};

/// "cleared", "failures", "physics_failure".
const char *ClearingEndName(ClearingEnd end);

/// One criterion's clearing run.
struct ClearingResult {
  std::string criterion;
  ClearingEnd end = ClearingEnd::kPhysicsFailure;
  std::string pile_status; ///< of the initial pile (PileStatusName).
  int parts_in_bin = 0;    ///< parts in the bin in the settled pile.
  int parts_left = 0;      ///< parts in the bin when the run ended.
  int picked = 0;          ///< successful picks.
  std::vector<PickTrialResult>
      picks; ///< every attempt, in order (picks[0]: the first).
  double simulated_time_s =
      0.0;                 ///< sum over the attempts (sensing and motion).
  std::int64_t points = 0; ///< sum over the attempts.
  double wall_time_s =
      0.0; ///< the whole run, its share of the pile's settling included.
};

/// Runs clearing runs on one thread: owns a sim::PickTrial (compiled scene with
/// the gripper and the table) and the working mjData of the cell.
class ClearingRun {
public:
  /// Throws as PickTrial's constructor does.
  explicit ClearingRun(const Scenario &scenario);

  /// Clearing run `index` of a run with master `seed`: one result per
  /// criterion, in order. `max_failures` = K >= 1. Depends on (scenario, seed,
  /// index, criteria, K) alone. Throws core::InputError for an unknown
  /// criterion or K < 1.
  std::vector<ClearingResult> Run(std::uint64_t seed, std::int64_t index,
                                  const std::vector<std::string> &criteria,
                                  int max_failures);

  const Scene &scene() const { return trial_.scene(); }

private:
  PickTrial trial_;
  DataPtr work_;
};

} // namespace binpick::sim
