// Height-map inputs of `binpick silhouette`:
//  - JSON: {"cell": m, "origin": [x0, y0], "cols": W, "rows": H,
//           "z": [W*H heights, row-major, row 0 at y0, null = no return]}
//    Node (col, row) lies at (x0 + col * cell, y0 + row * cell); metres, z up.
//  - 16-bit PNG depth image: pixel value v is a distance below the sensor,
//    z = sensor_height - v * depth_scale; v = 0 is no return. The image's top row is the
//    map's last row (largest y) so the picture reads as seen from above, y up.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "core/silhouette/heightmap.h"

namespace binpick::eval {

/// Parses and validates a JSON height map. Errors (core::InputError) name `file`, the
/// field and the bad value: missing or unknown keys, cell <= 0, cols/rows not positive
/// integers, a z array of the wrong length, a z entry that is neither a finite number
/// nor null.
core::HeightMap ParseHeightMapJson(const std::string& text, const std::string& file);

/// Reads and parses a JSON height map file.
core::HeightMap ReadHeightMapFile(const std::string& path);

/// The JSON form (NaN heights written as null); ParseHeightMapJson reads it back.
nlohmann::json HeightMapToJson(const core::HeightMap& map);

struct DepthPngOptions {
  double depth_scale = 0.001;                ///< metres per pixel unit (> 0).
  double cell = 0.001;                       ///< pixel size on the ground, m (> 0).
  core::Vec2 origin_W = core::Vec2::Zero();  ///< position of the bottom-left pixel.
  double sensor_height = 0.0;                ///< z of the sensor, m.
};

/// Reads a PNG (16-bit grey; 8-bit and colour images are converted to 16-bit grey by
/// stb_image) as a height map. Throws InputError naming the file for an unreadable image
/// and naming the option for a bad scale, cell, origin or height.
core::HeightMap ReadDepthPng(const std::string& path, const DepthPngOptions& options);

}  // namespace binpick::eval
