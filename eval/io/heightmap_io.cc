#include "eval/io/heightmap_io.h"

#include <cmath>
#include <cstdint>
#include <limits>
#include <string>

#include "core/errors.h"
#include "eval/io/output_file.h"
#include "io/json_checks.h"

// stb_image, PNG only, with internal linkage so no other translation unit can clash.
#define STB_IMAGE_IMPLEMENTATION
#define STB_IMAGE_STATIC
#define STBI_ONLY_PNG
#define STBI_NO_STDIO_WARNINGS
#include <stb/stb_image.h>

namespace binpick::eval {
namespace {

using io::JsonPath;
using io::ThrowJsonError;

constexpr double kMaxNodes = 1e8;  // refuse absurd sizes before allocating

int RequirePositiveInt(const nlohmann::json& j, const std::string& file, const std::string& path) {
  if (!j.is_number_integer() && !j.is_number_unsigned()) {
    io::ThrowJsonError(file, path, "expected a positive integer", j);
  }
  const std::int64_t v = j.get<std::int64_t>();
  if (v < 1 || v > 100000000) io::ThrowJsonError(file, path, "expected a positive integer", j);
  return static_cast<int>(v);
}

const nlohmann::json& Require(const nlohmann::json& root, const char* key,
                              const std::string& file) {
  if (!root.contains(key)) io::ThrowJsonError(file, key, "missing", nullptr);
  return root[key];
}

}  // namespace

core::HeightMap ParseHeightMapJson(const std::string& text, const std::string& file) {
  const nlohmann::json root = io::ParseJsonOrThrow(text, file);
  io::RequireObjectWithKeys(root, {"cell", "origin", "cols", "rows", "z"}, file, "");
  core::HeightMap map;
  map.cell = io::RequireFiniteNumber(Require(root, "cell", file), file, "cell");
  if (map.cell <= 0.0) io::ThrowJsonError(file, "cell", "expected a cell size > 0", root["cell"]);
  const nlohmann::json& origin = Require(root, "origin", file);
  if (!origin.is_array() || origin.size() != 2) {
    io::ThrowJsonError(file, "origin", "expected [x0, y0]", origin);
  }
  map.origin_W = core::Vec2(io::RequireFiniteNumber(origin[0], file, "origin[0]"),
                            io::RequireFiniteNumber(origin[1], file, "origin[1]"));
  map.cols = RequirePositiveInt(Require(root, "cols", file), file, "cols");
  map.rows = RequirePositiveInt(Require(root, "rows", file), file, "rows");
  const double nodes = static_cast<double>(map.cols) * static_cast<double>(map.rows);
  if (nodes > kMaxNodes) {
    io::ThrowJsonError(file, "rows", "cols*rows exceeds 1e8 nodes", root["rows"]);
  }
  const nlohmann::json& z = Require(root, "z", file);
  if (!z.is_array()) io::ThrowJsonError(file, "z", "expected an array of cols*rows heights", z);
  const size_t expected = static_cast<size_t>(map.cols) * static_cast<size_t>(map.rows);
  if (z.size() != expected) {
    io::ThrowJsonError(file, "z",
                   "expected cols*rows = " + std::to_string(expected) + " values, found " +
                       std::to_string(z.size()),
                   nlohmann::json(z.size()));
  }
  map.z.resize(expected);
  for (size_t i = 0; i < expected; ++i) {
    if (z[i].is_null()) {
      map.z[i] = std::numeric_limits<double>::quiet_NaN();
    } else if (z[i].is_number()) {
      map.z[i] = io::RequireFiniteNumber(z[i], file, io::JsonPath("z", i));
    } else {
      io::ThrowJsonError(file, io::JsonPath("z", i), "expected a finite number or null", z[i]);
    }
  }
  core::ValidateHeightMap(map);
  return map;
}

core::HeightMap ReadHeightMapFile(const std::string& path) {
  return ParseHeightMapJson(ReadFileOrThrow(path), path);
}

nlohmann::json HeightMapToJson(const core::HeightMap& map) {
  nlohmann::json z = nlohmann::json::array();
  for (double h : map.z) z.push_back(std::isnan(h) ? nlohmann::json(nullptr) : nlohmann::json(h));
  return {{"cell", map.cell},
          {"origin", {map.origin_W.x(), map.origin_W.y()}},
          {"cols", map.cols},
          {"rows", map.rows},
          {"z", std::move(z)}};
}

core::HeightMap ReadDepthPng(const std::string& path, const DepthPngOptions& options) {
  core::ThrowUnless(
      std::isfinite(options.depth_scale) && options.depth_scale > 0.0,
      "option --depth-scale: expected a number > 0, got " + std::to_string(options.depth_scale));
  core::ThrowUnless(std::isfinite(options.cell) && options.cell > 0.0,
                    "option --cell: expected a number > 0, got " + std::to_string(options.cell));
  core::ThrowUnless(options.origin_W.allFinite(), "option --origin: expected finite X,Y");
  core::ThrowUnless(std::isfinite(options.sensor_height),
                    "option --sensor-height: expected a finite number");
  // Read the bytes ourselves so a missing file reads like every other input error.
  const std::string bytes = ReadFileOrThrow(path);
  core::ThrowUnless(bytes.size() < static_cast<size_t>(std::numeric_limits<int>::max()),
                    path + ": file too large for a PNG depth image");
  int width = 0, height = 0, channels = 0;
  stbi_us* pixels =
      stbi_load_16_from_memory(reinterpret_cast<const stbi_uc*>(bytes.data()),
                               static_cast<int>(bytes.size()), &width, &height, &channels, 1);
  if (!pixels) {
    throw core::InputError(path + ": not a readable PNG depth image (" +
                           std::string(stbi_failure_reason()) + ")");
  }
  core::HeightMap map;
  map.cell = options.cell;
  map.origin_W = options.origin_W;
  map.cols = width;
  map.rows = height;
  map.z.resize(static_cast<size_t>(width) * static_cast<size_t>(height));
  for (int r = 0; r < height; ++r) {
    const int image_row = height - 1 - r;  // top image row = largest y
    for (int c = 0; c < width; ++c) {
      const stbi_us v = pixels[static_cast<size_t>(image_row) * static_cast<size_t>(width) +
                               static_cast<size_t>(c)];
      map.At(c, r) = v == 0 ? std::numeric_limits<double>::quiet_NaN()
                            : options.sensor_height - options.depth_scale * v;
    }
  }
  stbi_image_free(pixels);
  core::ValidateHeightMap(map);
  return map;
}

}  // namespace binpick::eval
