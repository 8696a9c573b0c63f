#include "io/silhouette_io.h"

#include <gtest/gtest.h>

#include "core/errors.h"

namespace binpick::eval {
namespace {

std::string ErrorOf(const std::string& text) {
  try {
    io::ParseSilhouetteJson(text, "shape.json");
  } catch (const core::InputError& e) {
    return e.what();
  }
  return "";
}

TEST(SilhouetteIoTest, ParsesClosedAndOpenContours) {
  const core::Silhouette s = io::ParseSilhouetteJson(
      R"({"contours":[{"points":[[0,0],[1,0],[1,1]],"closed":true},
                      {"points":[[2,0],[3,0.5]],"closed":false}]})",
      "shape.json");
  ASSERT_EQ(s.contours.size(), 2u);
  EXPECT_TRUE(s.contours[0].closed);
  EXPECT_FALSE(s.contours[1].closed);
  EXPECT_EQ(s.contours[0].points[2], core::Vec2(1, 1));
  EXPECT_DOUBLE_EQ(s.contours[1].points[1].y(), 0.5);
}

TEST(SilhouetteIoTest, ClosedDefaultsToTrue) {
  const core::Silhouette s =
      io::ParseSilhouetteJson(R"({"contours":[{"points":[[0,0],[1,0],[1,1]]}]})", "s.json");
  EXPECT_TRUE(s.contours.at(0).closed);
}

TEST(SilhouetteIoTest, RoundTripsThroughJson) {
  core::Silhouette s;
  s.contours.push_back({{{0.0, 0.0}, {0.1, 0.0}, {0.1, 0.25}}, true});
  s.contours.push_back({{{0.5, 0.5}, {0.6, 0.7}}, false});
  const core::Silhouette back = io::ParseSilhouetteJson(io::SilhouetteToJson(s).dump(), "x.json");
  ASSERT_EQ(back.contours.size(), 2u);
  EXPECT_EQ(back.contours[0].points, s.contours[0].points);
  EXPECT_EQ(back.contours[1].closed, false);
}

TEST(SilhouetteIoTest, AcceptsTheSilhouetteCommandsMetadata) {
  EXPECT_NO_THROW(io::ParseSilhouetteJson(
      R"({"contours":[],"measurements":120,"origin":[0,0,0.1],"status":"ok"})", "s.json"));
}

TEST(SilhouetteIoTest, CoordinatesBeyondTenMetresAreErrors) {
  // Found by fuzzing: a vertex at 1222 km made the planner bucket its edges into ~1e8
  // cells (minutes for one silhouette). The reader refuses it, naming the coordinate.
  EXPECT_EQ(ErrorOf(R"({"contours":[{"points":[[5,0],[1222222.0,1],[0.1,0.05],[0,0.05]]}]})"),
            "shape.json: contours[0].points[1][0]: expected a coordinate within +-10 m "
            "(silhouettes are in metres), got 1222222.0");
  EXPECT_NE(ErrorOf(R"({"contours":[{"points":[[0,0],[1,-10.5],[1,1]]}]})")
                .find("contours[0].points[1][1]"),
            std::string::npos);
  EXPECT_NO_THROW(io::ParseSilhouetteJson(R"({"contours":[{"points":[[-10,0],[10,0],[0,10]]}]})",
                                      "s.json"));
}

TEST(SilhouetteIoTest, ErrorsNameFilePathAndValue) {
  EXPECT_EQ(ErrorOf(R"({"contours":[{"points":[[0,0],[1,"a"]]}]})"),
            "shape.json: contours[0].points[1][1]: expected a finite number, got \"a\"");
  EXPECT_NE(ErrorOf(R"({"contours":[{"points":[[0,0]],"colour":1}]})").find("contours[0].colour"),
            std::string::npos);
  EXPECT_NE(ErrorOf(R"({"contour":[]})").find("unknown key"), std::string::npos);
  EXPECT_NE(ErrorOf(R"({"contours":[{"points":[[0,0,1]]}]})").find("expected a point [x, y]"),
            std::string::npos);
  EXPECT_NE(ErrorOf(R"({"contours":[{"points":[[0,0]],"closed":"yes"}]})").find("closed"),
            std::string::npos);
  EXPECT_NE(ErrorOf(R"({"contours":[)").find("malformed JSON"), std::string::npos);
  EXPECT_NE(ErrorOf(R"({"contours":[{"points":[[1e999,0]]}]})").find("1e999"),
            std::string::npos);
  EXPECT_NE(ErrorOf(R"({})").find("contours: missing"), std::string::npos);
  EXPECT_NE(ErrorOf(R"([1,2])").find("expected an object"), std::string::npos);
}

}  // namespace
}  // namespace binpick::eval
