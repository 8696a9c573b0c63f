// One trial's candidate evaluation (details.evaluate_all of an --evaluate-all run), as
// read back by `binpick rank` and `binpick fit-criterion`.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "core/geometry/silhouette.h"
#include "core/planner/grasp.h"
#include "eval/io/trial_record.h"

namespace binpick::eval {

// One trial's evaluation, as read back.
struct Evaluation {
  std::int64_t index = 0;
  std::uint64_t seed = 0;  ///< the run's master seed (for core::RankingSeed).
  core::Silhouette silhouette;
  core::Grasper grasper;
  std::vector<core::Grasp> grasps;
  std::vector<bool> feasible;
  /// Per grasp: -1 not executed, else 0 (failed or inadmissible) / 1 (success); and
  /// whether it was admissible.
  std::vector<int> success;
  std::vector<bool> admissible;
};

/// Reads the evaluation carried by `record` (details.evaluate_all with its grasps).
/// Throws core::InputError naming `file`, the trial and the field when it is malformed.
Evaluation ReadEvaluation(const TrialRecord& record, const std::string& file);

}  // namespace binpick::eval
