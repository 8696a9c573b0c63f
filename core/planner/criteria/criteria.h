// The criteria from the grasping literature, one per file in this folder, registered in
// core/planner/ranking.cc after the paper's own. Formulas and references: docs/criteria.md.
#pragma once

#include "core/planner/ranking.h"

namespace binpick::core {

/// Ferrari-Canny epsilon of the planar wrench space (wrench_space.h); >= 0, 0 = no
/// force closure.
double EpsilonScore(const Grasp& grasp, const RankingContext& context);

/// Volume of the grasp wrench space's hull (same wrenches as epsilon); >= 0.
double VolumeScore(const Grasp& grasp, const RankingContext& context);

/// Mean epsilon over RankingWeights::robust_samples perturbations of the part's pose and
/// silhouette (robust_epsilon.cc); == EpsilonScore when every sigma is 0.
double RobustEpsilonScore(const Grasp& grasp, const RankingContext& context);

/// cos of the largest angle between the closing direction and either the line joining
/// the two contact patches or a contact edge's normal; in [0, 1], 1 = antipodal.
double AntipodalScore(const Grasp& grasp, const RankingContext& context);

/// 1 - d / r_g, d the distance of the grasp axis (through Grasp::center along the
/// closing direction) from the area centroid; 1 = through the centroid, unbounded below.
double ComDistanceScore(const Grasp& grasp, const RankingContext& context);

}  // namespace binpick::core
