// A pick result (sim::PickTrialResult) as one trials.jsonl record.
//
// There is one serialiser of a pick result, sim::PickTrialResultToJson (the document
// `binpick pick` prints). A record is a projection of that document: the record's own
// fields and a fixed list of its keys under `details`, so a field is written the same
// way by `pick`, `trials`, `--clear`, `--evaluate-all` and the report that reads them.
#pragma once

#include "eval/io/trial_record.h"
#include "sim/pick/pick_trial.h"

namespace binpick::eval {

/// The record of one criterion's pick. Fills criterion, outcome, slip_mm / slip_deg (the
/// part in the hand after transport relative to after closing; null unless the part
/// was carried to the end of the transport), points, sensing_time_s, planning_time_s,
/// simulated_time_s, wall_time_s, grasp_type and grasp_score (empty / null when no grasp
/// was executed), and `details` (deterministic extras, never wall-clock): detail,
/// pile_status, pile_draws, pile_discarded, grasps_found, grasps_skipped, target_part,
/// target_model, parts_tried, attempts and, when a pick was executed, slip per
/// checkpoint (`slip_after_lift_mm`, ...), target_gripped, steps, asleep_fraction and
/// (where the pick document has them) hold_check_failed, hold_torque and hold_limit.
/// The runner fills seed, index, trial_seed, the versions and the scenario hash.
TrialRecord PickTrialResultToRecord(const sim::PickTrialResult& result);

/// The same projection from a document of sim::PickTrialResultToJson.
TrialRecord PickJsonToRecord(const nlohmann::ordered_json& pick);

}  // namespace binpick::eval
