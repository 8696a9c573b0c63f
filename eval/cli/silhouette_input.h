// `binpick silhouette`'s options and where its measurements come from: a height map or a
// 16-bit PNG depth image with its sensor and search region (the --scenario input is the
// pick trial's own, in silhouette_command.cc).
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/silhouette/breakpoint_follower.h"
#include "eval/cli/options.h"

namespace binpick::eval::cli::silhouette_internal {

// Numbers not given are std::nullopt, lists "": height-map options are refused, not
// ignored, with --scenario.
struct SilhouetteOptions {
  std::string heightmap;
  std::string depth_png;
  std::optional<double> depth_scale;
  std::optional<double> cell;
  std::string origin;
  std::optional<double> sensor_height;
  std::optional<double> noise_mm;  // none = 0
  std::optional<double> dropout;
  std::optional<double> spot_mm;
  std::string region;
  std::optional<double> floor_z;
  std::string interior;
  std::vector<std::string> set;
  std::string svg;
  SceneOptions scene;  // scenario "": a height map; index only with a scenario
  std::string ply;
  std::string ply_format = "binary";
};

// --set NAME=VALUE: any BreakpointParams field, by the names the scenario JSON uses.
void ApplySetting(const std::string& setting, core::BreakpointParams* p);

// Where the measurements come from.
struct Input {
  std::unique_ptr<core::RangeSensor> sensor;
  core::SearchRegion region;
  core::Vec2 lo = core::Vec2::Zero(), hi = core::Vec2::Zero();  // extent, for the figure
};

// The height-map sensor and its search region from --heightmap or --depth-png and the
// options that go with them; `seed` derives the sensor's noise stream.
Input MakeInput(const SilhouetteOptions& o, std::uint64_t seed);

// Options that only make sense for height maps are refused, not ignored.
void RefuseHeightMapOptions(const SilhouetteOptions& o);

}  // namespace binpick::eval::cli::silhouette_internal
