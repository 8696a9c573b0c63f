#include "core/planner/ranking.h"

#include <algorithm>
#include <cmath>

#include "core/errors.h"

namespace binpick::core {
namespace {

double ToleranceScore(const Grasp& g, const RankingContext& c) {
  const RankingWeights& w = c.weights;
  return w.lambda * w.type_score[static_cast<size_t>(g.type)] + w.mu * g.theta_range.Width() +
         w.nu * g.delta_range.Width() / c.grasper.finger_length;
}

double CentroidScore(const Grasp& g, const RankingContext& c) {
  if (!(c.radius_of_gyration > 0.0)) return 1.0;
  const double d = (g.center - c.moments.centroid).norm();
  return std::clamp(1.0 - d / c.radius_of_gyration, 0.0, 1.0);
}

double InertiaScore(const Grasp& g, const RankingContext& c) {
  const double angle = g.theta + 0.5 * M_PI - c.greatest_inertia_axis;  // n(theta) vs axis
  const double cos2 = std::cos(angle) * std::cos(angle);
  return 1.0 - c.anisotropy * (1.0 - cos2);
}

double PaperScore(const Grasp& g, const RankingContext& c) {
  return ToleranceScore(g, c) + c.weights.centroid_weight * CentroidScore(g, c) +
         c.weights.inertia_weight * InertiaScore(g, c);
}

std::vector<Criterion>& Registry() {
  static std::vector<Criterion> registry{
      {"paper",
       "tolerance + centroid + inertia: the paper's criterion with the section IV heuristics "
       "(default)",
       PaperScore},
      {"tolerance", "lambda*T + mu*DeltaTheta + nu*DeltaDelta/L: type score and tolerances",
       ToleranceScore},
      {"centroid", "closeness of the grasp centre to the area centroid, 1 - d/r_gyration",
       CentroidScore},
      {"inertia",
       "closing direction along the principal axis of greatest inertia (across the long "
       "axis), weighted by anisotropy",
       InertiaScore},
  };
  return registry;
}

}  // namespace

RankingContext::RankingContext(const Silhouette& silhouette, const Grasper& g, RankingWeights w)
    : grasper(g), weights(w), moments(ComputeAreaMoments(silhouette)) {
  if (moments.area > 0.0) {
    radius_of_gyration = std::sqrt(std::max(0.0, moments.ixx + moments.iyy) / moments.area);
  }
  // Principal values of the central second-moment tensor about axes through the centroid:
  // inertia about an axis of direction a is integral of (distance to the axis)^2; the
  // axis of least inertia is moments.principal_axis, the greatest is perpendicular to it.
  const double mean = 0.5 * (moments.ixx + moments.iyy);
  const double radius = std::hypot(0.5 * (moments.ixx - moments.iyy), moments.ixy);
  anisotropy = mean > 0.0 ? std::clamp(radius / mean, 0.0, 1.0) : 0.0;
  greatest_inertia_axis = moments.principal_axis + 0.5 * M_PI;
}

const std::vector<Criterion>& Criteria() { return Registry(); }

void RegisterCriterion(Criterion criterion) {
  ThrowUnless(!criterion.name.empty(), "criterion: empty name");
  for (const auto& c : Registry()) {
    ThrowUnless(c.name != criterion.name, "criterion '" + criterion.name + "' already exists");
  }
  Registry().push_back(std::move(criterion));
}

const Criterion& FindCriterion(const std::string& name) {
  std::string known;
  for (const auto& c : Registry()) {
    if (c.name == name) return c;
    known += (known.empty() ? "" : ", ") + c.name;
  }
  throw InputError("unknown criterion '" + name + "' (known: " + known + ")");
}

void RankGrasps(const Criterion& criterion, const RankingContext& context,
                std::vector<Grasp>* grasps) {
  for (auto& g : *grasps) g.score = criterion.score(g, context);
  std::stable_sort(grasps->begin(), grasps->end(),
                   [](const Grasp& a, const Grasp& b) { return a.score > b.score; });
}

}  // namespace binpick::core
