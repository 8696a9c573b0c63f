#include "io/silhouette_io.h"

#include <cmath>
#include <iostream>
#include <iterator>

#include "io/json_checks.h"
#include "core/file_io.h"

namespace binpick::io {

namespace {

// Silhouettes are part outlines in metres. The planner buckets primitives in cells of its
// reach (about 0.12 m), so a contour spanning kilometres (a unit mix-up) would take it hours.
constexpr double kMaxCoordinate = 10.0;  // m

double Coordinate(const nlohmann::json& j, const std::string& file, const std::string& path) {
  const double value = RequireFiniteNumber(j, file, path);
  if (std::abs(value) > kMaxCoordinate)
    ThrowJsonError(file, path, "expected a coordinate within +-10 m (silhouettes are in metres)",
                   j);
  return value;
}

}  // namespace

core::Silhouette ParseSilhouetteJson(const std::string& text, const std::string& file) {
  const nlohmann::json root = ParseJsonOrThrow(text, file);
  RequireObjectWithKeys(root,
                        {"contours", "measurements", "origin", "status", "scenario", "seed",
                         "index", "pile_status", "points", "returns", "sensor_time_s", "truth",
                         "score", "score_origin_part", "ply"},
                        file, "");
  if (!root.contains("contours")) ThrowJsonError(file, "contours", "missing", nullptr);
  const nlohmann::json& contours = root["contours"];
  if (!contours.is_array()) ThrowJsonError(file, "contours", "expected an array", contours);

  core::Silhouette silhouette;
  for (size_t c = 0; c < contours.size(); ++c) {
    const std::string contour_path = JsonPath("contours", c);
    const nlohmann::json& item = contours[c];
    RequireObjectWithKeys(item, {"points", "closed"}, file, contour_path);
    core::Contour contour;
    if (item.contains("closed")) {
      if (!item["closed"].is_boolean())
        ThrowJsonError(file, JsonPath(contour_path, "closed"), "expected true or false",
                       item["closed"]);
      contour.closed = item["closed"].get<bool>();
    }
    const std::string points_path = JsonPath(contour_path, "points");
    if (!item.contains("points")) ThrowJsonError(file, points_path, "missing", nullptr);
    const nlohmann::json& points = item["points"];
    if (!points.is_array()) ThrowJsonError(file, points_path, "expected an array", points);
    for (size_t p = 0; p < points.size(); ++p) {
      const std::string point_path = JsonPath(points_path, p);
      if (!points[p].is_array() || points[p].size() != 2)
        ThrowJsonError(file, point_path, "expected a point [x, y]", points[p]);
      contour.points.emplace_back(Coordinate(points[p][0], file, JsonPath(point_path, 0)),
                                  Coordinate(points[p][1], file, JsonPath(point_path, 1)));
    }
    silhouette.contours.push_back(std::move(contour));
  }
  return silhouette;
}

core::Silhouette ReadSilhouetteFile(const std::string& path) {
  if (path == "-") {
    const std::string text{std::istreambuf_iterator<char>(std::cin),
                           std::istreambuf_iterator<char>()};
    return ParseSilhouetteJson(text, "<stdin>");
  }
  return ParseSilhouetteJson(core::ReadFileOrThrow(path), path);
}

nlohmann::json SilhouetteToJson(const core::Silhouette& silhouette) {
  nlohmann::json contours = nlohmann::json::array();
  for (const core::Contour& contour : silhouette.contours) {
    nlohmann::json points = nlohmann::json::array();
    for (const core::Vec2& p : contour.points) points.push_back({p.x(), p.y()});
    contours.push_back({{"points", std::move(points)}, {"closed", contour.closed}});
  }
  return {{"contours", std::move(contours)}};
}

}  // namespace binpick::io
