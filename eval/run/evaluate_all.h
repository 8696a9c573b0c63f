// --evaluate-all K: from each settled pile, every criterion's K best candidate grasps
// (deduplicated) are each executed from the same saved state, so every candidate has its
// own physical outcome, and any criterion can be scored offline (`binpick rank`).
//
// Records (trials.jsonl): one per trial and criterion, as in a plain run, holding the
// criterion's FIRST CHOICE: its best-ranked candidate whose landing zones were free (the
// grasp a cell running that criterion executes), with that candidate's outcome, slip and
// grasp; its points and sensing time add the landing checks of the candidates it passed
// over. So summary.json keeps its meaning. Every record's details.evaluate_all holds
// {"first_choice": grasp index or null, "passed_over": n}; the FIRST criterion's also
// holds the trial's whole evaluation (what `binpick rank` re-scores):
//   "k", "part" (which part tried carries the candidates, 0: the topmost), "grasper"
//   {finger_length, finger_thickness, max_opening, friction}, "silhouette" {contours},
//   "grasps": every stable grasp of that part ({type, primitives, theta, theta_range,
//   delta, delta_range, center, aperture, contacts, feasible}), "candidates":
//   [{grasp, admissible, outcome, detail, slip_mm, slip_deg, points}].
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "core/planner/grasp.h"
#include "core/geometry/silhouette.h"
#include "eval/io/trial_record.h"
#include "eval/run/trial_runner.h"
#include "sim/pick/pick_trial.h"

namespace binpick::eval {

/// The JSON of one stable grasp in details.evaluate_all.grasps (every field a criterion
/// may read, numbers round-tripping exactly), and back. GraspFromJson throws
/// core::InputError naming `where` for a malformed entry.
nlohmann::json EvaluatedGraspToJson(const core::Grasp& grasp, bool feasible);
core::Grasp EvaluatedGraspFromJson(const nlohmann::json& j, const std::string& where,
                                   bool* feasible);

/// The records of one trial's evaluation, one per criterion in order (see above).
std::vector<TrialRecord> EvaluationToRecords(const sim::CandidateEvaluation& evaluation,
                                             const std::vector<std::string>& criteria,
                                             const core::Grasper& grasper, int k);

/// Runs --evaluate-all K trials on one thread with its own sim::PickTrial.
class EvaluateAllWorker : public TrialWorker {
 public:
  EvaluateAllWorker(const sim::Scenario& scenario, int k);
  std::vector<TrialRecord> Run(const TrialContext& context) override;

 private:
  sim::PickTrial trial_;
  core::Grasper grasper_;
  int k_;
};

/// The factory of --evaluate-all K runs (K >= 1; core::InputError otherwise).
TrialWorkerFactory EvaluateAllWorkers(const std::string& scenario_file, int k);

}  // namespace binpick::eval
