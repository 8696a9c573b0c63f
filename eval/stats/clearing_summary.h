// The `clearing` block of a --clear run's summary (criteria.NAME.clearing), computed from
// the records' details.clear (see pick_trial_worker.h: ClearingResultToRecord).
#pragma once

#include <nlohmann/json.hpp>
#include <vector>

#include "eval/io/trial_record.h"

namespace binpick::eval {

/// Over the clearing runs in `records` (one criterion's), in the order given:
///   runs, k, parts (in the settled piles, summed), picked (successful picks),
///   clearance_rate = picked / parts (pooled over runs; Dex-Net 4.0's "clearance"),
///   mean_clearance_rate (mean over runs of each run's picked / parts),
///   cleared_runs (runs that emptied the bin) and cleared_wilson95,
///   attempts, reliability = picked / attempts (Dex-Net's per-attempt success rate),
///   simulated_time_s (summed), picks_per_hour = 3600 picked / simulated_time_s (mean
///   picks per hour, MPPH, over simulated cell time, failed attempts included),
///   ends {cleared, failures, physics_failure}.
/// Rates are null when their denominator is 0. Returns null when no record has
/// details.clear (not a --clear run). Throws core::InputError for a malformed block.
nlohmann::ordered_json ClearingSummary(const std::vector<const TrialRecord*>& records);

}  // namespace binpick::eval
