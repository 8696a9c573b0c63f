// Export of measured points as PLY (Stanford polygon format, version 1.0), readable by
// MeshLab, CloudCompare, Open3D and PCL.
//
// Layout: one `vertex` element per point with properties
//   float x, y, z        world frame W, metres, z up
//   uchar cameras        cameras whose planes gave the point (laser sensor), 0 if unknown
//   float depth_spread   spread of the spot's sub-ray hits along the beam, metres; large
//                        values flag mixed returns at step edges (0 if unknown)
// No faces. The header carries `comment` lines (e.g. scenario and seed). Binary output is
// `binary_little_endian 1.0` regardless of the host; ASCII prints coordinates with 9
// significant digits (float precision: about 0.25 um at 4 m).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "core/geometry/geometry.h"

namespace binpick::eval {

enum class PlyFormat { kBinaryLittleEndian, kAscii };

struct PlyPoint {
  core::Vec3 p_W = core::Vec3::Zero();
  std::uint8_t cameras = 0;
  double depth_spread = 0.0;
};

/// The whole PLY file as bytes. Comments must not contain line breaks (InputError).
std::string PlyToString(const std::vector<PlyPoint>& points, PlyFormat format,
                        const std::vector<std::string>& comments = {});

/// Writes the file atomically (eval::WriteFileAtomically): all or nothing.
void WritePlyFile(const std::string& path, const std::vector<PlyPoint>& points, PlyFormat format,
                  const std::vector<std::string>& comments = {});

/// "binary" -> kBinaryLittleEndian, "ascii" -> kAscii; anything else throws InputError.
PlyFormat ParsePlyFormat(const std::string& name);

}  // namespace binpick::eval
