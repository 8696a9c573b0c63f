// The grasp axis's distance from the estimated centre of mass (the area centroid of the
// silhouette): a common baseline, since an off-centre axis lets gravity turn the part in
// the jaws. Distinct from "centroid", which measures the grasp centre, not the axis.
#include <cmath>

#include "core/planner/criteria/criteria.h"

namespace binpick::core {

double ComDistanceScore(const Grasp& grasp, const RankingContext& context) {
  // The axis runs through `center` along n(theta): the distance is the offset along u.
  const double d = std::abs((context.moments.centroid - grasp.center).dot(Direction(grasp.theta)));
  const double r = context.radius_of_gyration > 0.0 ? context.radius_of_gyration : 1.0;
  return 1.0 - d / r;
}

}  // namespace binpick::core
