#include "sim/sensor/sensor_def.h"

#include <cmath>
#include <nlohmann/json.hpp>

#include "core/checks.h"
#include "io/json_checks.h"

namespace binpick::sim {
namespace {

using nlohmann::json;

// A number in [lo, hi] (or (lo, hi] when lo_open); bounds written as JSON writes them.
double NumberIn(const json& j, const std::string& file, const std::string& path, double lo,
                double hi, bool lo_open = false) {
  return io::RequireNumberIn(j, file, path, lo, hi, lo_open, io::BoundStyle::kJson);
}

int IntegerIn(const json& j, const std::string& file, const std::string& path, int lo, int hi) {
  if (!j.is_number_integer()) io::ThrowJsonError(file, path, "expected an integer", j);
  const auto value = j.get<long long>();
  if (value < lo || value > hi) {
    io::ThrowJsonError(
        file, path,
        "expected an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]", j);
  }
  return static_cast<int>(value);
}

bool Boolean(const json& j, const std::string& file, const std::string& path) {
  if (!j.is_boolean()) io::ThrowJsonError(file, path, "expected true or false", j);
  return j.get<bool>();
}

Eigen::Vector3d Vec3(const json& j, const std::string& file, const std::string& path) {
  if (!j.is_array() || j.size() != 3) io::ThrowJsonError(file, path, "expected [x, y, z]", j);
  Eigen::Vector3d v;
  for (size_t i = 0; i < 3; ++i)
    v[static_cast<int>(i)] = io::RequireFiniteNumber(j[i], file, io::JsonPath(path, i));
  return v;
}

json Vec3ToJson(const Eigen::Vector3d& v) { return json::array({v.x(), v.y(), v.z()}); }

LineCameraDef ParseCamera(const json& j, const std::string& file, const std::string& path) {
  io::RequireObjectWithKeys(j, {"position", "look_at", "array_direction", "diodes", "field_of_view"},
                        file, path);
  LineCameraDef cam;
  if (j.contains("position")) cam.position = Vec3(j["position"], file, io::JsonPath(path, "position"));
  if (j.contains("look_at")) cam.look_at = Vec3(j["look_at"], file, io::JsonPath(path, "look_at"));
  if (j.contains("array_direction")) {
    cam.array_direction = Vec3(j["array_direction"], file, io::JsonPath(path, "array_direction"));
  }
  if (j.contains("diodes"))
    cam.diodes = IntegerIn(j["diodes"], file, io::JsonPath(path, "diodes"), 8, 1 << 20);
  if (j.contains("field_of_view")) {
    cam.field_of_view = NumberIn(j["field_of_view"], file, io::JsonPath(path, "field_of_view"), 0.0,
                                 core::kPi / 2, /*lo_open=*/true);
  }
  // Geometry that cannot define a reading.
  const Eigen::Vector3d axis = cam.look_at - cam.position;
  if (axis.norm() < 1e-6) {
    io::ThrowJsonError(file, io::JsonPath(path, "look_at"), "must differ from the camera position",
                   Vec3ToJson(cam.look_at));
  }
  if (cam.array_direction.squaredNorm() > 0.0) {
    const Eigen::Vector3d a = axis.normalized();
    const Eigen::Vector3d perp = cam.array_direction - cam.array_direction.dot(a) * a;
    if (perp.norm() < 1e-6 * cam.array_direction.norm()) {
      io::ThrowJsonError(file, io::JsonPath(path, "array_direction"),
                     "must not be parallel to the optical axis", Vec3ToJson(cam.array_direction));
    }
  }
  return cam;
}

}  // namespace

std::vector<LineCameraDef> SensorDef::DefaultCameras() {
  // Three cameras 120 degrees apart on a 37.5 cm circle around the bin axis, 4 m up.
  std::vector<LineCameraDef> cams(3);
  for (int i = 0; i < 3; ++i) {
    const double azimuth = core::kPi / 2 + 2.0 * core::kPi * i / 3.0;
    cams[static_cast<size_t>(i)].position =
        Eigen::Vector3d(0.375 * std::cos(azimuth), 0.375 * std::sin(azimuth), 4.0);
  }
  return cams;
}

namespace {

// The sensor section being parsed: its JSON, the file and the section's JSON path.
struct SensorSection {
  const json& j;
  const std::string& file;
  const std::string& json_path;
  std::string Path(const char* key) const { return io::JsonPath(json_path, key); }
  bool Has(const char* key) const { return j.contains(key); }
};

constexpr double kBig = 1e12;

// The laser: pivot, aim plane, mirrors, spot and range.
void ParseLaser(const SensorSection& s, SensorDef& def) {
  const json& j = s.j;
  const std::string& file = s.file;
  if (s.Has("laser_pivot")) def.laser_pivot = Vec3(j["laser_pivot"], file, s.Path("laser_pivot"));
  if (s.Has("aim_height"))
    def.aim_height = io::RequireFiniteNumber(j["aim_height"], file, s.Path("aim_height"));
  if (def.aim_height >= def.laser_pivot.z()) {
    io::ThrowJsonError(file, s.Path("aim_height"), "must be below laser_pivot z",
                       json(def.aim_height));
  }
  if (s.Has("max_mirror_angle")) {
    def.max_mirror_angle =
        NumberIn(j["max_mirror_angle"], file, s.Path("max_mirror_angle"), 0.0, core::kPi / 4, true);
  }
  if (s.Has("spot_diameter")) {
    def.spot_diameter = NumberIn(j["spot_diameter"], file, s.Path("spot_diameter"), 0.0, 0.1);
  }
  if (s.Has("spot_rays"))
    def.spot_rays = IntegerIn(j["spot_rays"], file, s.Path("spot_rays"), 1, 64);
  if (s.Has("max_range"))
    def.max_range = NumberIn(j["max_range"], file, s.Path("max_range"), 0.0, 1e3, true);
}

// The cameras, replacing the default ones when given.
void ParseCameras(const SensorSection& s, SensorDef& def) {
  if (!s.Has("cameras")) return;
  const json& cams = s.j["cameras"];
  if (!cams.is_array() || cams.empty() || cams.size() > 16) {
    io::ThrowJsonError(s.file, s.Path("cameras"), "expected an array of 1 to 16 cameras", cams);
  }
  def.cameras.clear();
  for (size_t i = 0; i < cams.size(); ++i) {
    def.cameras.push_back(ParseCamera(cams[i], s.file, io::JsonPath(s.Path("cameras"), i)));
  }
}

// `diodes`: the diodes of every camera, default or given, over any cameras[i].diodes (one
// key to sweep the cameras' resolution).
void ParseAllDiodes(const SensorSection& s, SensorDef& def) {
  if (!s.Has("diodes")) return;
  const int diodes = IntegerIn(s.j["diodes"], s.file, s.Path("diodes"), 8, 1 << 20);
  for (LineCameraDef& cam : def.cameras) cam.diodes = diodes;
}

// The diode arrays' imaging and signal model.
void ParseDiodes(const SensorSection& s, SensorDef& def) {
  const json& j = s.j;
  const std::string& file = s.file;
  if (s.Has("interpolation_steps")) {
    def.interpolation_steps =
        IntegerIn(j["interpolation_steps"], file, s.Path("interpolation_steps"), 1, 1 << 16);
  }
  if (s.Has("optics_blur_diodes")) {
    def.optics_blur_diodes =
        NumberIn(j["optics_blur_diodes"], file, s.Path("optics_blur_diodes"), 0.0, 64.0);
  }
  if (s.Has("signal_electrons")) {
    def.signal_electrons =
        NumberIn(j["signal_electrons"], file, s.Path("signal_electrons"), 0.0, kBig, true);
  }
  if (s.Has("reference_distance")) {
    def.reference_distance =
        NumberIn(j["reference_distance"], file, s.Path("reference_distance"), 0.0, 1e3, true);
  }
  if (s.Has("full_well_electrons")) {
    def.full_well_electrons =
        NumberIn(j["full_well_electrons"], file, s.Path("full_well_electrons"), 0.0, kBig, true);
  }
  if (s.Has("readout_noise_electrons")) {
    def.readout_noise_electrons =
        NumberIn(j["readout_noise_electrons"], file, s.Path("readout_noise_electrons"), 0.0, kBig);
  }
  if (s.Has("diode_threshold_sigmas")) {
    def.diode_threshold_sigmas =
        NumberIn(j["diode_threshold_sigmas"], file, s.Path("diode_threshold_sigmas"), 0.0, 1e3);
  }
  if (s.Has("min_signal_electrons")) {
    def.min_signal_electrons =
        NumberIn(j["min_signal_electrons"], file, s.Path("min_signal_electrons"), 0.0, kBig);
  }
  if (s.Has("noise")) def.noise = Boolean(j["noise"], file, s.Path("noise"));
}

// How many cameras a point needs, and whether the beam line is one of its planes.
void ParseTriangulation(const SensorSection& s, SensorDef& def) {
  const json& j = s.j;
  const std::string& file = s.file;
  if (s.Has("beam_triangulation")) {
    def.beam_triangulation = Boolean(j["beam_triangulation"], file, s.Path("beam_triangulation"));
  }
  if (s.Has("min_cameras")) {
    def.min_cameras = IntegerIn(j["min_cameras"], file, s.Path("min_cameras"), 1, 16);
  }
  if (def.min_cameras > static_cast<int>(def.cameras.size())) {
    io::ThrowJsonError(file, s.Path("min_cameras"),
                       "exceeds the number of cameras (" + std::to_string(def.cameras.size()) + ")",
                       json(def.min_cameras));
  }
  if (def.min_cameras < 2 && !def.beam_triangulation) {
    io::ThrowJsonError(file, s.Path("min_cameras"),
                       "a single plane cannot fix a point: use 2 or more, or beam_triangulation",
                       json(def.min_cameras));
  }
}

// Sensor time per point, mirror slew and settling.
void ParseTiming(const SensorSection& s, SensorDef& def) {
  const json& j = s.j;
  const std::string& file = s.file;
  if (s.Has("point_time"))
    def.point_time = NumberIn(j["point_time"], file, s.Path("point_time"), 0.0, 10.0);
  if (s.Has("slew_time_per_radian")) {
    def.slew_time_per_radian =
        NumberIn(j["slew_time_per_radian"], file, s.Path("slew_time_per_radian"), 0.0, 1e3);
  }
  if (s.Has("settle_time"))
    def.settle_time = NumberIn(j["settle_time"], file, s.Path("settle_time"), 0.0, 10.0);
}

// The MuJoCo geom groups the sensor sees.
void ParseVisibleGroups(const SensorSection& s, SensorDef& def) {
  if (!s.Has("visible_geom_groups")) return;
  const json& groups = s.j["visible_geom_groups"];
  if (!groups.is_array()) {
    io::ThrowJsonError(s.file, s.Path("visible_geom_groups"), "expected an array of groups 0..5",
                       groups);
  }
  def.visible_geom_groups.clear();
  for (size_t i = 0; i < groups.size(); ++i) {
    def.visible_geom_groups.push_back(
        IntegerIn(groups[i], s.file, io::JsonPath(s.Path("visible_geom_groups"), i), 0, 5));
  }
}

// A radial array direction needs the camera off the sensor axis.
void CheckRadialCameras(const SensorSection& s, const SensorDef& def) {
  for (size_t i = 0; i < def.cameras.size(); ++i) {
    const LineCameraDef& cam = def.cameras[i];
    const Eigen::Vector2d offset = (cam.position - def.laser_pivot).head<2>();
    if (cam.array_direction.squaredNorm() == 0.0 && offset.norm() < 1e-6) {
      io::ThrowJsonError(s.file,
                         io::JsonPath(io::JsonPath(s.Path("cameras"), i), "array_direction"),
                         "required for a camera on the sensor axis (radial is undefined)",
                         Vec3ToJson(cam.array_direction));
    }
  }
}

}  // namespace

SensorDef ParseSensorDef(const json& j, const std::string& file, const std::string& json_path) {
  io::RequireObjectWithKeys(j,
                            {"laser_pivot",
                             "aim_height",
                             "max_mirror_angle",
                             "spot_diameter",
                             "spot_rays",
                             "max_range",
                             "cameras",
                             "diodes",
                             "interpolation_steps",
                             "optics_blur_diodes",
                             "signal_electrons",
                             "reference_distance",
                             "full_well_electrons",
                             "readout_noise_electrons",
                             "diode_threshold_sigmas",
                             "min_signal_electrons",
                             "noise",
                             "min_cameras",
                             "beam_triangulation",
                             "point_time",
                             "slew_time_per_radian",
                             "settle_time",
                             "visible_geom_groups"},
                            file, json_path);
  const SensorSection s{j, file, json_path};
  SensorDef def;
  ParseLaser(s, def);
  ParseCameras(s, def);
  ParseAllDiodes(s, def);
  ParseDiodes(s, def);
  ParseTriangulation(s, def);
  ParseTiming(s, def);
  ParseVisibleGroups(s, def);
  CheckRadialCameras(s, def);
  return def;
}

json SensorDefToJson(const SensorDef& def) {
  json cams = json::array();
  for (const LineCameraDef& cam : def.cameras) {
    cams.push_back({{"position", Vec3ToJson(cam.position)},
                    {"look_at", Vec3ToJson(cam.look_at)},
                    {"array_direction", Vec3ToJson(cam.array_direction)},
                    {"diodes", cam.diodes},
                    {"field_of_view", cam.field_of_view}});
  }
  return {{"laser_pivot", Vec3ToJson(def.laser_pivot)},
          {"aim_height", def.aim_height},
          {"max_mirror_angle", def.max_mirror_angle},
          {"spot_diameter", def.spot_diameter},
          {"spot_rays", def.spot_rays},
          {"max_range", def.max_range},
          {"cameras", cams},
          {"interpolation_steps", def.interpolation_steps},
          {"optics_blur_diodes", def.optics_blur_diodes},
          {"signal_electrons", def.signal_electrons},
          {"reference_distance", def.reference_distance},
          {"full_well_electrons", def.full_well_electrons},
          {"readout_noise_electrons", def.readout_noise_electrons},
          {"diode_threshold_sigmas", def.diode_threshold_sigmas},
          {"min_signal_electrons", def.min_signal_electrons},
          {"noise", def.noise},
          {"min_cameras", def.min_cameras},
          {"beam_triangulation", def.beam_triangulation},
          {"point_time", def.point_time},
          {"slew_time_per_radian", def.slew_time_per_radian},
          {"settle_time", def.settle_time},
          {"visible_geom_groups", def.visible_geom_groups}};
}

}  // namespace binpick::sim
