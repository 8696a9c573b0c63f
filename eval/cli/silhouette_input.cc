// `binpick silhouette`'s options: --set, the height-map input, the options refused with
// --scenario.
#include "eval/cli/silhouette_input.h"

#include <cmath>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "core/errors.h"
#include "core/silhouette/heightmap.h"
#include "eval/io/heightmap_io.h"

namespace binpick::eval::cli::silhouette_internal {
namespace {

std::vector<double> ParseList(const std::string& option, const std::string& text, size_t count,
                              const std::string& form) {
  std::vector<double> out;
  std::stringstream in(text);
  std::string item;
  while (std::getline(in, item, ',')) out.push_back(ParseNumberOption(option, item));
  core::ThrowUnless(out.size() == count && !text.empty() && text.back() != ',',
                    "option " + option + ": expected " + form + ", got '" + text + "'");
  return out;
}

}  // namespace

void ApplySetting(const std::string& setting, core::BreakpointParams* p) {
  const size_t eq = setting.find('=');
  core::ThrowUnless(eq != std::string::npos && eq > 0,
                    "option --set: expected NAME=VALUE, got '" + setting + "'");
  const std::string name = setting.substr(0, eq);
  const std::string value = setting.substr(eq + 1);
  const std::string option = "--set " + name;
  auto as_int = [&](int* field) {
    const double v = ParseNumberOption(option, value);
    core::ThrowUnless(v == std::floor(v) && std::abs(v) < 1e9,
                      "option " + option + ": expected an integer, got '" + value + "'");
    *field = static_cast<int>(v);
  };
  struct Real {
    const char* name;
    double* field;
  };
  const Real reals[] = {{"dz", &p->dz},
                        {"march_step", &p->march_step},
                        {"follow_step", &p->follow_step},
                        {"max_follow_step_ratio", &p->max_follow_step_ratio},
                        {"bracket_probe", &p->bracket_probe},
                        {"max_distance", &p->max_distance},
                        {"bisection_accuracy", &p->bisection_accuracy},
                        {"max_unobserved_sector", &p->max_unobserved_sector},
                        {"max_turn", &p->max_turn},
                        {"turn_step", &p->turn_step},
                        {"polyline_tolerance", &p->polyline_tolerance},
                        {"corner_min_turn", &p->corner_min_turn}};
  for (const Real& r : reals) {
    if (name == r.name) {
      *r.field = ParseNumberOption(option, value);
      return;
    }
  }
  struct Integer {
    const char* name;
    int* field;
  };
  const Integer ints[] = {
      {"num_random_points", &p->num_random_points}, {"min_directions", &p->min_directions},
      {"empty_directions", &p->empty_directions},   {"max_directions", &p->max_directions},
      {"max_restarts", &p->max_restarts},           {"max_measurements", &p->max_measurements}};
  for (const Integer& i : ints) {
    if (name == i.name) {
      as_int(i.field);
      return;
    }
  }
  std::string names;
  for (const Real& r : reals) names += std::string(names.empty() ? "" : ", ") + r.name;
  for (const Integer& i : ints) names += std::string(", ") + i.name;
  throw core::InputError("option --set: unknown parameter '" + name + "' (known: " + names + ")");
}

Input MakeInput(const SilhouetteOptions& o, std::uint64_t seed) {
  const bool json = !o.heightmap.empty(), png = !o.depth_png.empty();
  core::ThrowUnless(
      json != png,
      "give exactly one of --heightmap FILE.json, --depth-png FILE or --scenario FILE.json");
  if (json) {
    core::ThrowUnless(!o.depth_scale && !o.cell && o.origin.empty() && !o.sensor_height,
                      "--depth-scale, --cell, --origin and --sensor-height go with --depth-png");
  }
  core::HeightMap map;
  if (json) {
    map = ReadHeightMapFile(o.heightmap);
  } else {
    core::ThrowUnless(o.depth_scale && o.cell && o.sensor_height,
                      "--depth-png needs --depth-scale, --cell and --sensor-height");
    DepthPngOptions d;
    d.depth_scale = *o.depth_scale;
    d.cell = *o.cell;
    d.sensor_height = *o.sensor_height;
    if (!o.origin.empty()) {
      const auto xy = ParseList("--origin", o.origin, 2, "X,Y");
      d.origin_W = core::Vec2(xy[0], xy[1]);
    }
    map = ReadDepthPng(o.depth_png, d);
  }
  core::HeightMapSensorOptions sensor_options;
  if (o.noise_mm) sensor_options.noise_sigma = 0.001 * *o.noise_mm;
  if (o.dropout) sensor_options.dropout_probability = *o.dropout;
  if (o.spot_mm) sensor_options.spot_radius = 0.001 * *o.spot_mm;
  // The sensor's stream is not the algorithm's: derived from the seed, distinct.
  sensor_options.seed = core::SplitMix64(seed ^ 0x5e4502ULL);

  Input input;
  input.lo = map.origin_W;
  input.hi = map.Node(map.cols - 1, map.rows - 1);
  input.region.min_W = input.lo;
  input.region.max_W = input.hi;
  if (!o.region.empty()) {
    const auto r = ParseList("--region", o.region, 4, "X0,Y0,X1,Y1");
    core::ThrowUnless(r[0] <= r[2] && r[1] <= r[3],
                      "option --region: expected X0 <= X1 and Y0 <= Y1, got '" + o.region + "'");
    input.region.min_W = core::Vec2(r[0], r[1]);
    input.region.max_W = core::Vec2(r[2], r[3]);
  }
  if (o.floor_z) input.region.floor_z = *o.floor_z;
  if (!o.interior.empty()) {
    const auto r = ParseList("--interior", o.interior, 4, "X0,Y0,X1,Y1");
    core::ThrowUnless(r[0] < r[2] && r[1] < r[3],
                      "option --interior: expected X0 < X1 and Y0 < Y1, got '" + o.interior + "'");
    input.region.interior_min_W = core::Vec2(r[0], r[1]);
    input.region.interior_max_W = core::Vec2(r[2], r[3]);
  }
  input.sensor = std::make_unique<core::HeightMapSensor>(std::move(map), sensor_options);
  return input;
}

void RefuseHeightMapOptions(const SilhouetteOptions& o) {
  const struct {
    const char* name;
    bool given;
  } height_map_only[] = {{"--depth-scale", o.depth_scale.has_value()},
                         {"--cell", o.cell.has_value()},
                         {"--origin", !o.origin.empty()},
                         {"--sensor-height", o.sensor_height.has_value()},
                         {"--noise-mm", o.noise_mm.has_value()},
                         {"--dropout", o.dropout.has_value()},
                         {"--spot-mm", o.spot_mm.has_value()},
                         {"--region", !o.region.empty()},
                         {"--floor-z", o.floor_z.has_value()},
                         {"--interior", !o.interior.empty()}};
  for (const auto& option : height_map_only) {
    core::ThrowUnless(!option.given, std::string("option ") + option.name +
                                         " goes with --heightmap or --depth-png, not "
                                         "--scenario (the sensor and the bin are the "
                                         "scenario's)");
  }
}

}  // namespace binpick::eval::cli::silhouette_internal
