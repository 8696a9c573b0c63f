// `binpick rank DIR --criteria A,B,...`: scores ranking criteria offline on the candidates
// of an --evaluate-all run (eval/evaluate_all.h), any criterion, including ones the run
// did not use. Per trial, a criterion ranks every stable grasp of the candidates' part
// with the stored silhouette and gripper, exactly as the planner did.
//
// Per criterion (JSON under criteria.NAME):
//   first_choice: among its K best feasible grasps, the best-ranked with free landing
//     zones, executed (for the run's own criteria, exactly its record in trials.jsonl). A
//     trial without candidates (pile failure, no workpiece, no grasp) or whose K best all
//     had occupied landing zones is a known failure; a trial where the criterion reaches
//     a grasp no candidate covers before an admissible one is `unknown` (not evaluated:
//     rerun with a larger K or with that criterion among the run's).
//     {evaluated, unknown, successes, success_rate, wilson95}
//   precision_at_k: for k = 1..K, over the trials whose criterion's k best feasible grasps
//     were all executed, the fraction of them that succeeded (a grasp with occupied
//     landing zones counts as not succeeding): [{k, trials, precision}].
//   rank_correlation: Spearman's rho of the criterion's score against success (1/0) over a
//     trial's executed candidates, averaged over the trials where it is defined (two or
//     more executed candidates, not all of one outcome): {spearman_mean, trials}.
// And `oracle`: trials with at least one successful candidate (what a perfect ranking
// among the candidates would reach), with its Wilson interval.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "eval/io/trial_record.h"

namespace binpick::eval {

/// Scores `criteria` on the records of an --evaluate-all run (all of its trials.jsonl).
/// Throws core::InputError naming `file` when a trial carries no evaluation (the run was
/// not made with --evaluate-all) or the evaluation is malformed, or a criterion is unknown.
nlohmann::ordered_json RankCandidates(const std::vector<TrialRecord>& records,
                                      const std::vector<std::string>& criteria,
                                      const std::string& file);

/// Reads DIR/trials.jsonl and ranks (RankCandidates); "dir" is added to the result.
nlohmann::ordered_json RankRunFolder(const std::string& dir,
                                     const std::vector<std::string>& criteria);

/// The short terminal table of a RankCandidates result.
std::string FormatRankTable(const nlohmann::ordered_json& ranking);

}  // namespace binpick::eval
