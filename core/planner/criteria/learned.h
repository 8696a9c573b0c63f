// A criterion fitted to executed candidates: logistic regression on grasp features.
// Training and the model file live in eval/stats/learned_model.h (`binpick
// fit-criterion`); this is the part every ranking needs, against Eigen only.
#pragma once

#include <string>
#include <vector>

#include "core/planner/ranking.h"

namespace binpick::core {

/// Names of the features, in GraspFeatures order.
const std::vector<std::string>& GraspFeatureNames();

/// The features of `grasp`: the paper's tolerances and type, the other criteria's scores
/// (centroid, inertia, epsilon, volume, antipodal, com_distance; not robust_epsilon,
/// which is sampled), the aperture over max_opening and the part's size and shape.
std::vector<double> GraspFeatures(const Grasp& grasp, const RankingContext& context);

/// P(success) = 1 / (1 + exp(-(bias + sum_i weights_i (x_i - mean_i) / scale_i))).
struct LogisticModel {
  std::vector<std::string> features;  ///< names, must equal GraspFeatureNames()
  std::vector<double> mean, scale, weights;
  double bias = 0.0;
};

/// Throws InputError naming `where` unless the sizes and names match GraspFeatureNames()
/// and every number is finite with scale > 0.
void ValidateLogisticModel(const LogisticModel& model, const std::string& where);

/// The model's logit of `features` (monotone in P(success), so it ranks the same).
double LogisticLogit(const LogisticModel& model, const std::vector<double>& features);

/// A criterion scoring grasps by the model's logit (name filled by FindCriterion).
Criterion LearnedCriterion(LogisticModel model, const std::string& description);

}  // namespace binpick::core
