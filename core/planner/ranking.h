// Ranking of grasps by named, pluggable criteria (paper section III.2 and section IV).
//
// A criterion maps (grasp, context) to a score, higher is better. Built in:
// - "tolerance": the paper's lambda*T + mu*DeltaTheta + nu*DeltaDelta, with T the score of
//   the configuration type, DeltaTheta the width of theta_range (rad) and DeltaDelta the
//   width of delta_range in finger lengths;
// - "centroid": 1 - d / r_g clamped to [0, 1], d the distance of the grasp centre from the
//   silhouette's area centroid, r_g the radius of gyration of the area;
// - "inertia": alignment of the closing direction n(theta) with the principal axis of
//   greatest inertia (closing across the part's long axis), cos^2 of the angle between
//   them, weighted by the anisotropy (I_max - I_min) / (I_max + I_min): 1 - a (1 - cos^2);
// - "paper" (default): tolerance + centroid_weight * centroid + inertia_weight * inertia.
// Then the criteria from the grasping literature (core/planner/criteria/, docs/criteria.md):
// "epsilon", "volume", "robust_epsilon", "antipodal", "com_distance", and "learned:PATH",
// a model fitted to executed candidates (`binpick fit-criterion`), made by a factory.
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "core/planner/grasp.h"
#include "core/geometry/silhouette.h"

namespace binpick::core {

struct RankingWeights {
  double lambda = 1.0;  ///< weight of the type score T
  double mu = 1.0;      ///< per radian of theta tolerance
  double nu = 1.0;      ///< per finger length of delta tolerance
  double centroid_weight = 1.0;
  double inertia_weight = 0.5;
  /// T per GraspType (trapezoid, triangle, butterfly, tunnel order of the enum).
  std::array<double, 4> type_score{1.0, 0.6, 0.5, 0.8};
  /// robust_epsilon: samples per grasp and the perturbations' standard deviations.
  int robust_samples = 16;
  double robust_angle_sigma = 0.035;        ///< part rotation about the centroid, rad (2 deg)
  double robust_centroid_sigma = 0.002;     ///< centre-of-mass estimate, m per axis
  double robust_silhouette_sigma = 0.0005;  ///< each contact end, m per axis
};

/// Everything a criterion may look at besides the grasp.
struct RankingContext {
  RankingContext(const Silhouette& silhouette, const Grasper& grasper, RankingWeights weights = {});
  Grasper grasper;
  RankingWeights weights;
  AreaMoments moments;
  double radius_of_gyration = 0.0;     ///< sqrt((ixx + iyy) / area), m
  double greatest_inertia_axis = 0.0;  ///< direction (rad) of the axis of greatest inertia
  double anisotropy = 0.0;             ///< (I_max - I_min) / (I_max + I_min) in [0, 1]
  /// Seed of sampled criteria (robust_epsilon), mixed with each grasp's own numbers. Set
  /// it from the trial's stream (RankingSeed) to vary the samples per trial; the default
  /// 0 gives every trial the same perturbation stream.
  std::uint64_t seed = 0;
};

/// A seed for RankingContext::seed from (master seed, trial index) alone.
std::uint64_t RankingSeed(std::uint64_t master_seed, std::int64_t trial_index);

using CriterionFunction = std::function<double(const Grasp&, const RankingContext&)>;

struct Criterion {
  std::string name;
  std::string description;  ///< one line
  CriterionFunction score;
};

/// The registered criteria, built-ins first, in registration order.
const std::vector<Criterion>& Criteria();

/// Adds a criterion (names must be new). Throws InputError on a duplicate or empty name.
void RegisterCriterion(Criterion criterion);

/// Makes the criterion for `argument` (the text after "PREFIX:"); throws InputError.
using CriterionFactory = std::function<Criterion(const std::string& argument)>;

/// Lets FindCriterion accept "prefix:ARGUMENT" (e.g. "learned:model.json"). The criteria
/// it makes are named "prefix:ARGUMENT"; Criteria() lists the bare prefix with
/// `description` (FindCriterion of the bare prefix throws, asking for the argument).
/// Throws InputError on a duplicate, empty or ':'-holding prefix.
void RegisterCriterionFactory(const std::string& prefix, const std::string& description,
                              CriterionFactory factory);

/// The criterion called `name`, or made by the factory of its "prefix:" (once per name,
/// then reused; thread-safe). Throws InputError naming it and listing the known names,
/// or the factory's error.
const Criterion& FindCriterion(const std::string& name);

/// Fills Grasp::score with `criterion` and sorts best first (ties: the planner's order).
void RankGrasps(const Criterion& criterion, const RankingContext& context,
                std::vector<Grasp>* grasps);

}  // namespace binpick::core
