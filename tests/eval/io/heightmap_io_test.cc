#include "eval/io/heightmap_io.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include "core/errors.h"

namespace binpick::eval {
namespace {

std::string ErrorOf(const std::string& text) {
  try {
    ParseHeightMapJson(text, "map.json");
  } catch (const core::InputError& e) {
    return e.what();
  }
  return "";
}

TEST(HeightMapIoTest, ParsesTheIssueFormat) {
  const core::HeightMap map = ParseHeightMapJson(
      R"({"cell": 0.01, "origin": [0.5, -1], "cols": 3, "rows": 2,
          "z": [0, 0.1, null, 1, 2, 3]})",
      "map.json");
  EXPECT_EQ(map.cols, 3);
  EXPECT_EQ(map.rows, 2);
  EXPECT_EQ(map.origin_W, core::Vec2(0.5, -1.0));
  EXPECT_DOUBLE_EQ(map.At(1, 0), 0.1);
  EXPECT_TRUE(std::isnan(map.At(2, 0)));
  EXPECT_DOUBLE_EQ(map.At(0, 1), 1.0);  // row-major, row 0 at y0
  EXPECT_DOUBLE_EQ(*map.HeightAt({0.52, -0.99}), 3.0);
}

TEST(HeightMapIoTest, RoundTrip) {
  core::HeightMap map = core::MakeFlatHeightMap(0.002, core::Vec2(1, 2), 4, 3, 0.25);
  map.At(3, 2) = std::nan("");
  const core::HeightMap back = ParseHeightMapJson(HeightMapToJson(map).dump(), "x");
  EXPECT_EQ(back.cols, 4);
  EXPECT_EQ(back.rows, 3);
  EXPECT_EQ(back.cell, 0.002);
  EXPECT_TRUE(std::isnan(back.At(3, 2)));
  EXPECT_EQ(back.At(1, 1), 0.25);
}

TEST(HeightMapIoTest, ErrorsNameFileFieldAndValue) {
  const std::string ok_tail = R"("origin": [0, 0], "cols": 2, "rows": 1, "z": [0, 1])";
  EXPECT_EQ(ErrorOf(R"({"cell": 0.01, )" + ok_tail + "}"), "");
  // Each bad document and the parts its message must hold.
  const std::vector<std::pair<std::string, std::vector<std::string>>> cases = {
      {R"({"cell": -0.01, )" + ok_tail + "}", {"map.json: cell", "-0.01"}},
      {R"({)" + ok_tail + "}", {"map.json: cell: missing"}},
      {R"({"cell": 0.01, "colour": 1, )" + ok_tail + "}", {"colour"}},
      {R"({"cell": 0.01, "origin": [0, 0], "cols": 2.5, "rows": 1, "z": [0, 1]})",
       {"map.json: cols", "2.5"}},
      {R"({"cell": 0.01, "origin": [0, 0], "cols": 2, "rows": 0, "z": [0, 1]})",
       {"map.json: rows"}},
      {R"({"cell": 0.01, "origin": [0, 0], "cols": 2, "rows": 1, "z": [0, 1, 2]})",
       {"map.json: z", "cols*rows = 2"}},
      {R"({"cell": 0.01, "origin": [0, 0], "cols": 2, "rows": 1, "z": [0, "a"]})",
       {"map.json: z[1]", "\"a\""}},
      {R"({"cell": 0.01, "origin": [0], "cols": 2, "rows": 1, "z": [0, 1]})", {"map.json: origin"}},
      {R"({"cell": 0.01, "origin": [0, 0], "cols": 100000, "rows": 100000, "z": []})", {"1e8"}},
      {R"({"cell": 0.01, )", {"map.json: malformed JSON"}},
      {R"([1, 2])", {"expected an object"}},
  };
  for (const auto& [text, parts] : cases) {
    const std::string e = ErrorOf(text);
    for (const std::string& part : parts) EXPECT_NE(e.find(part), std::string::npos) << e;
  }
}

TEST(HeightMapIoTest, DepthPngMatchesTheJsonExample) {
  const std::string dir = std::string(BINPICK_SOURCE_DIR) + "/examples/heightmaps/";
  const core::HeightMap json = ReadHeightMapFile(dir + "box.json");
  DepthPngOptions options;
  options.depth_scale = 0.0001;  // the example's 0.1 mm per unit, sensor 1 m up
  options.cell = json.cell;
  options.origin_W = json.origin_W;
  options.sensor_height = 1.0;
  const core::HeightMap png = ReadDepthPng(dir + "box_depth.png", options);
  ASSERT_EQ(png.cols, json.cols);
  ASSERT_EQ(png.rows, json.rows);
  for (int r = 0; r < png.rows; ++r) {
    for (int c = 0; c < png.cols; ++c) {
      ASSERT_NEAR(png.At(c, r), json.At(c, r), 1e-4) << c << "," << r;
    }
  }
}

TEST(HeightMapIoTest, DepthPngErrors) {
  const std::string dir = std::string(BINPICK_SOURCE_DIR) + "/examples/heightmaps/";
  DepthPngOptions options;
  try {
    ReadDepthPng(dir + "box.json", options);  // not a PNG
    FAIL();
  } catch (const core::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("box.json"), std::string::npos) << e.what();
  }
  EXPECT_THROW(ReadDepthPng(dir + "missing.png", options), core::InputError);
  options.depth_scale = 0.0;
  try {
    ReadDepthPng(dir + "box_depth.png", options);
    FAIL();
  } catch (const core::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("--depth-scale"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace binpick::eval
