// oracle_set_grasps [--min-jaw-overlap M]: the planner's grasps of the property tests'
// polygon set (tests/core/planner/grasp_oracle_test.cc: 220 seeded polygons of each of the
// five families, the test grasper), one JSON line per polygon, every number to 17
// digits. Two runs compared by scripts/compare_oracle_grasps.py tell how a planner change
// moves the grasps (how many appear, vanish, or keep their pose with other ranges).
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "core/planner/grasp.h"
#include "tests/support/random_polygons.h"

namespace {

using binpick::core::Grasp;
using binpick::core::Grasper;
using binpick::core::oracle::PolygonFamily;

constexpr int kPolygonsPerFamily = 220;  // as grasp_oracle_test.cc

std::string Number(double x) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.17g", x);
  return buffer;
}

std::string GraspJson(const Grasp& g) {
  return std::string("{\"type\":\"") + binpick::core::GraspTypeName(g.type) + "\",\"primitives\":[" +
         std::to_string(g.primitives[0]) + "," + std::to_string(g.primitives[1]) +
         "],\"theta\":" + Number(g.theta) + ",\"theta_range\":[" + Number(g.theta_range.lo) + "," +
         Number(g.theta_range.hi) + "],\"delta\":" + Number(g.delta) + ",\"delta_range\":[" +
         Number(g.delta_range.lo) + "," + Number(g.delta_range.hi) +
         "],\"aperture\":" + Number(g.aperture) + "}";
}

}  // namespace

int main(int argc, char** argv) {
  Grasper grasper;  // the oracle test's grasper
  grasper.finger_length = 0.03;
  grasper.finger_thickness = 0.006;
  grasper.max_opening = 0.15;
  grasper.friction = 0.0;
  if (argc == 3 && std::strcmp(argv[1], "--min-jaw-overlap") == 0) {
    grasper.min_jaw_overlap = std::strtod(argv[2], nullptr);
  } else if (argc != 1) {
    std::fprintf(stderr, "usage: oracle_set_grasps [--min-jaw-overlap M]\n");
    return 2;
  }
  const PolygonFamily families[] = {PolygonFamily::kConvex, PolygonFamily::kStar,
                                    PolygonFamily::kNotched, PolygonFamily::kWithHoles,
                                    PolygonFamily::kShortEdges};
  for (const PolygonFamily family : families) {
    for (int seed = 0; seed < kPolygonsPerFamily; ++seed) {
      const auto polygon = binpick::core::oracle::MakeRandomPolygon(family, static_cast<uint64_t>(seed));
      const std::vector<Grasp> grasps =
          binpick::core::FindGrasps(binpick::core::NormalizeSilhouette(polygon), grasper);
      std::string line = std::string("{\"family\":\"") +
                         binpick::core::oracle::PolygonFamilyName(family) +
                         "\",\"seed\":" + std::to_string(seed) + ",\"grasps\":[";
      for (size_t i = 0; i < grasps.size(); ++i) line += (i ? "," : "") + GraspJson(grasps[i]);
      std::printf("%s]}\n", line.c_str());
    }
  }
  return 0;
}
