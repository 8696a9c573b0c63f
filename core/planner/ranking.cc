#include "core/planner/ranking.h"

#include <algorithm>
#include <cmath>
#include <deque>
#include <map>
#include <mutex>

#include "core/errors.h"
#include "core/planner/criteria/criteria.h"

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
      {"epsilon",
       "Ferrari-Canny epsilon: largest wrench ball in the planar grasp wrench space (pad "
       "friction cones at the contact ends, torque / r_gyration)",
       EpsilonScore},
      {"volume", "volume of the planar grasp wrench space (Miller & Allen)", VolumeScore},
      {"robust_epsilon",
       "mean epsilon over sampled perturbations of part pose, centroid and silhouette "
       "(Dex-Net 2.0)",
       RobustEpsilonScore},
      {"antipodal",
       "cos of the angle between the closing direction and the contact line / contact "
       "normals (Nguyen), 1 = antipodal",
       AntipodalScore},
      {"com_distance", "1 - d/r_gyration, d the distance of the grasp axis from the centroid",
       ComDistanceScore},
  };
  return registry;
}

// Factories by prefix, and the criteria they made (a deque: references stay valid).
struct Made {
  std::mutex mutex;
  std::map<std::string, CriterionFactory> factories;
  std::deque<Criterion> criteria;
};
Made& Factories() {
  static Made made;
  return made;
}

std::string KnownNames() {
  const std::lock_guard<std::mutex> lock(Factories().mutex);
  std::string known;
  for (const auto& c : Registry()) known += (known.empty() ? "" : ", ") + c.name;
  for (const auto& [prefix, unused] : Factories().factories) known += ", " + prefix + ":...";
  return known;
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

std::uint64_t RankingSeed(std::uint64_t master_seed, std::int64_t trial_index) {
  // SplitMix64 of the pair, a stream apart from the pile's and the sensor's.
  std::uint64_t x = master_seed * 0x9e3779b97f4a7c15ull ^
                    (static_cast<std::uint64_t>(trial_index) + 0x5249u);
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ull;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebull;
  return x ^ (x >> 31);
}

void RegisterCriterionFactory(const std::string& prefix, const std::string& description,
                              CriterionFactory factory) {
  ThrowUnless(!prefix.empty() && prefix.find(':') == std::string::npos,
              "criterion factory: bad prefix '" + prefix + "'");
  {
    Made& made = Factories();
    const std::lock_guard<std::mutex> lock(made.mutex);
    ThrowUnless(made.factories.count(prefix) == 0,
                "criterion factory '" + prefix + "' already exists");
    made.factories[prefix] = std::move(factory);
  }
  // Listed by Criteria() under the bare prefix; FindCriterion asks for the argument.
  RegisterCriterion({prefix, description, [prefix](const Grasp&, const RankingContext&) -> double {
                       throw InputError("criterion '" + prefix + "' needs an argument: " +
                                        prefix + ":ARGUMENT");
                     }});
}

const Criterion& FindCriterion(const std::string& name) {
  {
    const std::lock_guard<std::mutex> lock(Factories().mutex);
    ThrowUnless(Factories().factories.count(name) == 0,
                "criterion '" + name + "' needs an argument: " + name + ":ARGUMENT");
  }
  for (const auto& c : Registry()) {
    if (c.name == name) return c;
  }
  const size_t colon = name.find(':');
  if (colon != std::string::npos) {
    Made& made = Factories();
    const std::lock_guard<std::mutex> lock(made.mutex);
    const auto factory = made.factories.find(name.substr(0, colon));
    if (factory != made.factories.end()) {
      for (const auto& c : made.criteria) {
        if (c.name == name) return c;
      }
      Criterion c = factory->second(name.substr(colon + 1));
      c.name = name;
      made.criteria.push_back(std::move(c));
      return made.criteria.back();
    }
  }
  throw InputError("unknown criterion '" + name + "' (known: " + KnownNames() + ")");
}

void RankGrasps(const Criterion& criterion, const RankingContext& context,
                std::vector<Grasp>* grasps) {
  for (auto& g : *grasps) g.score = criterion.score(g, context);
  std::stable_sort(grasps->begin(), grasps->end(),
                   [](const Grasp& a, const Grasp& b) { return a.score > b.score; });
}

}  // namespace binpick::core
