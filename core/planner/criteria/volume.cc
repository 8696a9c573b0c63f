// Miller & Allen (1999), "Examples of 3D grasp quality computations": the volume of the
// grasp wrench space, here the convex hull of the planar primitive wrenches (force x,
// force y, torque / rho), so a grasp resisting more disturbances in every direction
// scores more even when its weakest direction is shared.
#include "core/planner/criteria/convex_hull3.h"
#include "core/planner/criteria/criteria.h"
#include "core/planner/criteria/wrench_space.h"

namespace binpick::core {

double VolumeScore(const Grasp& grasp, const RankingContext& context) {
  return HullVolume(ContactWrenches(grasp.contacts, grasp.theta, context.moments.centroid,
                                    WrenchFriction(context.grasper), TorqueScale(context)));
}

}  // namespace binpick::core
