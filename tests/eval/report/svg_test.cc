#include "eval/report/svg.h"

#include <gtest/gtest.h>

#include "core/planner/grasp.h"
#include "eval/report/svg_grasps.h"

namespace binpick::eval {
namespace {

// Minimal well-formedness: every '<tag' is closed, in order, and attributes are quoted.
bool WellFormed(const std::string& xml) {
  std::vector<std::string> stack;
  size_t i = 0;
  while ((i = xml.find('<', i)) != std::string::npos) {
    const size_t end = xml.find('>', i);
    if (end == std::string::npos) return false;
    const std::string tag = xml.substr(i + 1, end - i - 1);
    i = end + 1;
    if (tag.empty() || tag[0] == '?' || tag[0] == '!') continue;
    if (std::count(tag.begin(), tag.end(), '"') % 2 != 0) return false;
    if (tag[0] == '/') {
      if (stack.empty() || stack.back() != tag.substr(1)) return false;
      stack.pop_back();
    } else if (tag.back() != '/') {
      stack.push_back(tag.substr(0, tag.find(' ')));
    }
  }
  return stack.empty();
}

TEST(SvgTest, DocumentIsWellFormedAndEscapesText) {
  SvgDocument svg(400.0);
  svg.Polyline({{0, 0}, {1, 0}, {1, 1}}, true, {});
  svg.Segment({0, 0}, {1, 1}, {});
  SvgStyle dot;
  dot.fill = "red";
  svg.Point({0.5, 0.5}, 3.0, dot);
  svg.Text({0, 1}, "a < b & \"c\"", 10.0);
  const std::string text = svg.ToString();
  EXPECT_TRUE(WellFormed(text)) << text;
  EXPECT_NE(text.find("a &lt; b &amp; &quot;c&quot;"), std::string::npos);
  EXPECT_NE(text.find("<polygon"), std::string::npos);
  EXPECT_NE(text.find("<circle"), std::string::npos);
  // y up: the point (1, 1) is drawn above (smaller svg y than) (1, 0).
  EXPECT_NE(text.find("380.000,20.000"), std::string::npos) << text;
}

TEST(SvgTest, GraspFigureDrawsFingersForEachGrasp) {
  core::Silhouette s;
  s.contours.push_back({{{0, 0}, {0.06, 0}, {0.06, 0.04}, {0, 0.04}}, true});
  s = core::NormalizeSilhouette(s);
  const core::Grasper g;
  const auto grasps = core::FindGrasps(s, g);
  const std::string text = GraspFigureSvg(s, core::SegmentPrimitives(s, g), grasps, g);
  EXPECT_TRUE(WellFormed(text));
  // Silhouette + 2 fingers per grasp as polygons.
  size_t polygons = 0;
  for (size_t i = 0; (i = text.find("<polygon", i)) != std::string::npos; ++i) ++polygons;
  EXPECT_EQ(polygons, 1 + 2 * grasps.size());
  EXPECT_NE(text.find("trapezoid"), std::string::npos);
}

}  // namespace
}  // namespace binpick::eval
