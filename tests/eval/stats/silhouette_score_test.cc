#include "eval/stats/silhouette_score.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "core/errors.h"

namespace binpick::eval {
namespace {

using core::Contour;
using core::Silhouette;
using core::Vec2;

Contour Square(double x0, double y0, double side, bool ccw = true) {
  Contour c;
  c.points = {{x0, y0}, {x0 + side, y0}, {x0 + side, y0 + side}, {x0, y0 + side}};
  if (!ccw) std::reverse(c.points.begin(), c.points.end());
  return c;
}

TEST(SilhouetteScoreTest, IdenticalIsPerfect) {
  const Silhouette truth{{Square(0, 0, 0.1)}};
  const SilhouetteScore s = ScoreSilhouette(truth, truth);
  EXPECT_NEAR(s.iou, 1.0, 1e-12);
  EXPECT_NEAR(s.hausdorff, 0.0, 1e-12);
  EXPECT_NEAR(s.coverage, 1.0, 1e-12);
  EXPECT_NEAR(s.area, 0.01, 1e-12);
  EXPECT_NEAR(s.true_area, 0.01, 1e-12);
}

TEST(SilhouetteScoreTest, ShiftedSquare) {
  // 10 cm square shifted by 1 cm: IoU 90/110, Hausdorff 1 cm, half the outline within
  // 5 mm (worked out edge by edge: 9.5 + 9.5 + 1 + 0 cm of 40 cm).
  const Silhouette truth{{Square(0, 0, 0.1)}};
  const Silhouette found{{Square(0.01, 0, 0.1, /*ccw=*/false)}};  // orientation is ignored
  const SilhouetteScore s = ScoreSilhouette(found, truth);
  EXPECT_NEAR(s.iou, 0.09 / 0.11, 1e-9);
  EXPECT_NEAR(s.hausdorff, 0.01, 1e-9);
  EXPECT_NEAR(s.coverage, 0.5, 0.01);
}

TEST(SilhouetteScoreTest, HoleCountsInTheRegion) {
  const Silhouette ring{{Square(0, 0, 0.1), Square(0.03, 0.03, 0.04, false)}};
  const Silhouette plate{{Square(0, 0, 0.1)}};
  const SilhouetteScore s = ScoreSilhouette(plate, ring);
  EXPECT_NEAR(s.true_area, 0.01 - 0.0016, 1e-12);
  EXPECT_NEAR(s.iou, (0.01 - 0.0016) / 0.01, 1e-9);
  EXPECT_NEAR(s.coverage, 40.0 / 56.0, 0.01);  // the hole's 16 cm of outline are missed
  EXPECT_NEAR(s.hausdorff, 0.03, 1e-9);        // from the hole's edge to the outer edge
}

TEST(SilhouetteScoreTest, OpenChainIsClosedByItsChordForIoU) {
  const Silhouette truth{{Square(0, 0, 0.1)}};
  Contour open;
  open.closed = false;
  open.points = {{0.1, 0.0}, {0.1, 0.1}, {0.0, 0.1}};  // two sides; chord = the diagonal
  const SilhouetteScore s = ScoreSilhouette(Silhouette{{open}}, truth);
  EXPECT_NEAR(s.iou, 0.5, 1e-9);
  // Two sides, plus 5 mm of each missing side next to the chain's ends: 21 of 40 cm.
  EXPECT_NEAR(s.coverage, 21.0 / 40.0, 0.005);
  // The uncovered corner (0, 0) is 0.1 from the chain as drawn (open: no diagonal).
  EXPECT_NEAR(s.hausdorff, 0.1, 1e-9);
}

TEST(SilhouetteScoreTest, EmptyAndInvalidInputs) {
  const Silhouette truth{{Square(0, 0, 0.1)}};
  const SilhouetteScore s = ScoreSilhouette(Silhouette{}, truth);
  EXPECT_EQ(s.iou, 0.0);
  EXPECT_EQ(s.coverage, 0.0);
  EXPECT_EQ(s.hausdorff, std::numeric_limits<double>::infinity());
  Contour open = Square(0, 0, 0.1);
  open.closed = false;
  EXPECT_THROW(ScoreSilhouette(truth, Silhouette{{open}}), core::InputError);
  SilhouetteScoreOptions bad;
  bad.sample_step = 0.0;
  EXPECT_THROW(ScoreSilhouette(truth, truth, bad), core::InputError);
}

TEST(SilhouetteScoreTest, SelfCrossingFoundContourIsIgnoredNotFatal) {
  const Silhouette truth{{Square(0, 0, 0.1)}};
  Contour bow;
  bow.points = {{0, 0}, {0.1, 0.1}, {0.1, 0}, {0, 0.1}};  // a bow tie
  const SilhouetteScore s = ScoreSilhouette(Silhouette{{bow}}, truth);
  EXPECT_EQ(s.iou, 0.0);
  EXPECT_GT(s.coverage, 0.0);  // its edges still cover parts of the outline
}

// A true outline that is no valid ring (a bow tie) has no area to score against: the
// check says so before ScoreSilhouette would throw.
TEST(SilhouetteScoreTest, HasScorableArea) {
  EXPECT_TRUE(HasScorableArea(Silhouette{{Square(0, 0, 0.1)}}));
  EXPECT_TRUE(HasScorableArea(Silhouette{{Square(0, 0, 0.1, false)}}));  // any orientation
  Contour bow;
  bow.points = {{0, 0}, {0.1, 0.1}, {0.1, 0}, {0, 0.1}};
  EXPECT_FALSE(HasScorableArea(Silhouette{{bow}}));
  EXPECT_THROW(ScoreSilhouette(Silhouette{{bow}}, Silhouette{{bow}}), core::InputError);
  Contour open = Square(0, 0, 0.1);
  open.closed = false;
  EXPECT_FALSE(HasScorableArea(Silhouette{{open}}));
  EXPECT_FALSE(HasScorableArea(Silhouette{}));
}

}  // namespace
}  // namespace binpick::eval
