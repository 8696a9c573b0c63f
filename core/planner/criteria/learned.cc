#include "core/planner/criteria/learned.h"

#include <cmath>

#include "core/errors.h"
#include "core/planner/criteria/criteria.h"

namespace binpick::core {

const std::vector<std::string>& GraspFeatureNames() {
  static const std::vector<std::string> names{
      "theta_tolerance", "delta_tolerance", "trapezoid", "triangle", "butterfly",
      "tunnel",          "centroid",        "inertia",   "epsilon",  "volume",
      "antipodal",       "com_distance",    "aperture",  "size",     "anisotropy"};
  return names;
}

std::vector<double> GraspFeatures(const Grasp& g, const RankingContext& c) {
  std::vector<double> x{g.theta_range.Width(), g.delta_range.Width() / c.grasper.finger_length};
  for (const GraspType t : {GraspType::kTrapezoid, GraspType::kTriangle, GraspType::kButterfly,
                            GraspType::kTunnel}) {
    x.push_back(g.type == t ? 1.0 : 0.0);
  }
  for (const char* name : {"centroid", "inertia"}) x.push_back(FindCriterion(name).score(g, c));
  x.push_back(EpsilonScore(g, c));
  x.push_back(VolumeScore(g, c));
  x.push_back(AntipodalScore(g, c));
  x.push_back(ComDistanceScore(g, c));
  x.push_back(g.aperture / c.grasper.max_opening);
  x.push_back(c.radius_of_gyration / c.grasper.finger_length);
  x.push_back(c.anisotropy);
  return x;
}

void ValidateLogisticModel(const LogisticModel& m, const std::string& where) {
  const std::vector<std::string>& names = GraspFeatureNames();
  const size_t n = names.size();
  ThrowUnless(m.features == names, where + ": features: expected the " + std::to_string(n) +
                                       " features of this binpick version, in order");
  const auto check = [&](const std::vector<double>& v, const char* field, bool positive) {
    ThrowUnless(v.size() == n, where + ": " + field + ": expected " + std::to_string(n) +
                                   " numbers, got " + std::to_string(v.size()));
    for (size_t i = 0; i < n; ++i) {
      ThrowUnless(std::isfinite(v[i]) && (!positive || v[i] > 0.0),
                  where + ": " + field + "[" + std::to_string(i) + "]: bad value " +
                      std::to_string(v[i]));
    }
  };
  check(m.mean, "mean", false);
  check(m.scale, "scale", true);
  check(m.weights, "weights", false);
  ThrowUnless(std::isfinite(m.bias), where + ": bias: not finite");
}

double LogisticLogit(const LogisticModel& m, const std::vector<double>& x) {
  double z = m.bias;
  for (size_t i = 0; i < x.size() && i < m.weights.size(); ++i) {
    z += m.weights[i] * (x[i] - m.mean[i]) / m.scale[i];
  }
  return z;
}

Criterion LearnedCriterion(LogisticModel model, const std::string& description) {
  return {"learned", description, [model = std::move(model)](const Grasp& g, const RankingContext& c) {
            return LogisticLogit(model, GraspFeatures(g, c));
          }};
}

}  // namespace binpick::core
