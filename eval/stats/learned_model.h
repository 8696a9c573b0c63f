// The `learned` criterion's model: training on executed candidates of --evaluate-all runs
// (logistic regression by Newton's method with an L2 penalty, against Eigen), cross-
// validation by pile, and the model file. `--criteria learned:model.json` loads it.
//
// Model file (JSON): {"model": "logistic", "features": [names], "mean": [..], "scale":
// [..], "weights": [..], "bias": b, "training": {...}, "cross_validation": {...}}.
#pragma once

#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "core/planner/criteria/learned.h"

namespace binpick::eval {

/// One executed, admissible candidate: its features, outcome and pile ("DIR#trial").
struct CandidateSample {
  std::vector<double> features;
  int success = 0;
  std::string pile;
};

/// The candidates of the runs in `dirs` (each DIR/trials.jsonl of an --evaluate-all run).
/// Throws core::InputError naming the file when a run has no evaluation.
std::vector<CandidateSample> CollectCandidateSamples(const std::vector<std::string>& dirs);

/// Fits the model on `samples` (at least one of each outcome; InputError otherwise).
/// `l2` >= 0 penalises the standardised weights (not the bias).
core::LogisticModel FitLogisticModel(const std::vector<CandidateSample>& samples, double l2);

/// `folds`-fold cross-validation by pile: the piles, sorted, go to fold (position % folds),
/// so no pile is in both training and test. Per held-out pile the candidate with the
/// highest predicted score is its first choice. Returns {folds, piles, samples, log_loss,
/// accuracy, first_choice: {piles, successes, success_rate, wilson95}, base_rate}.
nlohmann::ordered_json CrossValidateByPile(const std::vector<CandidateSample>& samples,
                                           int folds, double l2);

nlohmann::ordered_json LogisticModelToJson(const core::LogisticModel& model);

/// Reads a model file; InputError naming the file, field and value when malformed.
core::LogisticModel ReadLogisticModel(const std::string& path);

/// Registers the "learned" factory (learned:PATH) once; later calls do nothing.
void RegisterLearnedCriterion();

}  // namespace binpick::eval
