// Plans the stable two-finger grasps of an L-shaped plate with binpick's planner
// (binpick::core, Eigen only) and prints the best three under the paper's criterion.
#include <cstdio>
#include <vector>

#include "core/geometry/silhouette.h"
#include "core/planner/grasp.h"
#include "core/planner/ranking.h"

int main() {
  using namespace binpick::core;
  // An L of 12 x 8 cm with 4 cm legs, counter-clockwise (the part on the left), metres.
  Silhouette l_plate{{Contour{{{0.0, 0.0}, {0.12, 0.0}, {0.12, 0.04}, {0.04, 0.04},
                               {0.04, 0.08}, {0.0, 0.08}},
                              true}}};
  const Silhouette silhouette = NormalizeSilhouette(l_plate);
  const Grasper grasper;  // 3 cm fingers opening to 12 cm, frictionless: the paper's
  std::vector<Grasp> grasps = FindGrasps(silhouette, grasper);
  RankGrasps(FindCriterion("paper"), RankingContext(silhouette, grasper), &grasps);
  std::printf("%zu stable grasps\n", grasps.size());
  for (size_t i = 0; i < grasps.size() && i < 3; ++i) {
    const Grasp& g = grasps[i];
    std::printf("%s at (%.4f, %.4f) m, theta %.4f rad, aperture %.4f m, score %.3f\n",
                GraspTypeName(g.type), g.center.x(), g.center.y(), g.theta, g.aperture, g.score);
  }
  return grasps.empty() ? 1 : 0;
}
