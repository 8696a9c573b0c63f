// Ferrari & Canny (1992), "Planning optimal grasps": the L1 quality epsilon, the radius
// of the largest wrench-space ball around the origin inside the convex hull of the
// primitive contact wrenches (the grasp resists every disturbance of that magnitude with
// unit total normal force).
#include "core/planner/criteria/criteria.h"
#include "core/planner/criteria/wrench_space.h"

namespace binpick::core {

double EpsilonScore(const Grasp& grasp, const RankingContext& context) {
  return EpsilonOf(ContactWrenches(grasp.contacts, grasp.theta, context.moments.centroid,
                                   WrenchFriction(context.grasper), TorqueScale(context)));
}

}  // namespace binpick::core
