// Fuzzes mesh loading through assimp (sim::LoadWorkpiece) and what the scene builds from a
// workpiece (its top-view outline): any file is either a workpiece or a core::InputError.
// Input: the first byte chooses the file extension (obj, stl, ply, off), the rest is the
// file's content, written to a temporary file that LoadWorkpiece then reads like any
// user's mesh file (in /dev/shm when there is one: a RAM file system, no disk I/O).
#include <unistd.h>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>

#include "core/errors.h"
#include "sim/scene/workpiece.h"

namespace {

// An accepted workpiece is usable: finite, with volume, indices in range, an outline.
void CheckWorkpiece(const binpick::sim::Workpiece& part) {
  if (part.pieces.empty() || !(part.volume > 0.0) || !std::isfinite(part.volume)) std::abort();
  if (!part.centroid.allFinite() || !std::isfinite(part.bounding_radius)) std::abort();
  for (const binpick::sim::ConvexPiece& piece : part.pieces) {
    if (piece.triangles.size() < 4) std::abort();
    for (const auto& v : piece.vertices) {
      if (!v.allFinite()) std::abort();
    }
    for (const auto& t : piece.triangles) {
      for (int i : t) {
        if (i < 0 || static_cast<size_t>(i) >= piece.vertices.size()) std::abort();
      }
    }
  }
  const binpick::core::Silhouette outline =
      binpick::sim::TopViewOutline(part, binpick::core::Vec3(0.1, -0.2, 0.3),
                                   Eigen::Quaterniond(0.9, 0.1, 0.3, -0.2).normalized());
  if (outline.contours.empty()) std::abort();
  if (!std::isfinite(
          binpick::sim::TopZ(part, binpick::core::Vec3::Zero(), Eigen::Quaterniond::Identity()))) {
    std::abort();
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 1) return 0;
  static const char* const kExtensions[] = {"obj", "stl", "ply", "off"};
  static const std::string kPrefix =
      std::string(access("/dev/shm", W_OK) == 0 ? "/dev/shm" : "/tmp") + "/binpick_mesh_fuzz_" +
      std::to_string(getpid()) + ".";
  const std::string path = kPrefix + kExtensions[data[0] % 4];
  {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data + 1), static_cast<std::streamsize>(size - 1));
  }
  try {
    CheckWorkpiece(binpick::sim::LoadWorkpiece(path, 1.0));
  } catch (const binpick::core::InputError&) {
  }
  std::remove(path.c_str());
  return 0;
}
