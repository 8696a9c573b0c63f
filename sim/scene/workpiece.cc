// LoadWorkpiece: a mesh file read through assimp into the convex pieces of a part, each
// checked and prepared (convex_piece.cc) after the header checks (mesh_header_checks.cc).
#include "sim/scene/workpiece.h"

#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <algorithm>
#include <assimp/Importer.hpp>
#include <cmath>
#include <cstddef>
#include <filesystem>
#include <limits>
#include <string>
#include <vector>

#include "core/checks.h"
#include "core/errors.h"
#include "sim/scene/workpiece_steps.h"

namespace binpick::sim {
namespace {

namespace fs = std::filesystem;
using core::Vec3;
using workpiece_internal::CheckHeaderCounts;
using workpiece_internal::CheckNoRepeatedPieces;
using workpiece_internal::CheckPlyHeader;
using workpiece_internal::FormatDouble;
using workpiece_internal::PreparePiece;

// The meshes of `node` and its children as pieces, in metres through the node transforms;
// stops with *bad_face set at a face that names a vertex its mesh does not have.
void CollectPieces(const aiScene& scene, const aiNode& node, const aiMatrix4x4& parent,
                   double scale, std::vector<ConvexPiece>* pieces, std::vector<std::string>* names,
                   std::string* bad_face) {
  const aiMatrix4x4 transform = parent * node.mTransformation;
  for (unsigned k = 0; k < node.mNumMeshes; ++k) {
    const aiMesh& mesh = *scene.mMeshes[node.mMeshes[k]];
    ConvexPiece piece;
    piece.vertices.reserve(mesh.mNumVertices);
    for (unsigned i = 0; i < mesh.mNumVertices; ++i) {
      const aiVector3D p = transform * mesh.mVertices[i];
      piece.vertices.emplace_back(scale * static_cast<double>(p.x),
                                  scale * static_cast<double>(p.y),
                                  scale * static_cast<double>(p.z));
    }
    // Polygons are fanned here rather than by aiProcess_Triangulate, which aborts the
    // process on some malformed PLY bodies (an assertion; found by fuzz/mesh_fuzz.cc).
    // A fan is exact for the convex faces of convex pieces; a non-convex face fails the
    // closed-surface and convexity checks below like any other defect.
    for (unsigned f = 0; f < mesh.mNumFaces; ++f) {
      const aiFace& face = mesh.mFaces[f];
      if (face.mNumIndices < 3 || face.mIndices == nullptr) continue;  // points and lines
      bool in_range = true;
      for (unsigned i = 0; i < face.mNumIndices; ++i) {
        in_range = in_range && face.mIndices[i] < mesh.mNumVertices;
      }
      if (!in_range) {
        *bad_face = "face " + std::to_string(f) + " of mesh " + std::to_string(k) +
                    " refers to a vertex beyond its " + std::to_string(mesh.mNumVertices);
        return;
      }
      for (unsigned i = 1; i + 1 < face.mNumIndices; ++i) {
        piece.triangles.push_back({static_cast<int>(face.mIndices[0]),
                                   static_cast<int>(face.mIndices[i]),
                                   static_cast<int>(face.mIndices[i + 1])});
      }
    }
    pieces->push_back(std::move(piece));
    names->push_back(mesh.mName.length > 0 ? mesh.mName.C_Str()
                                           : "mesh " + std::to_string(pieces->size() - 1));
  }
  for (unsigned c = 0; c < node.mNumChildren; ++c) {
    CollectPieces(scene, *node.mChildren[c], transform, scale, pieces, names, bad_face);
    if (!bad_face->empty()) return;
  }
}

constexpr double kMaxPartSize = 10.0;  // m, the largest extent of a workpiece

// Reads the mesh file through `importer` (which owns the scene); throws for a bad unit
// scale, a missing file, a malformed header or an import error.
const aiScene& ImportMesh(const std::string& path, double unit_scale, Assimp::Importer& importer) {
  core::ThrowUnless(std::isfinite(unit_scale) && unit_scale > 0.0,
                    path + ": unit scale must be finite and > 0, got " + FormatDouble(unit_scale));
  std::error_code ec;
  core::ThrowUnless(fs::is_regular_file(path, ec), path + ": mesh file not found");
  CheckPlyHeader(path);
  CheckHeaderCounts(path);
  // ValidateDataStructure: a malformed file (e.g. PLY faces with missing or out of range
  // indices) is an import error. No aiProcess_Triangulate: it asserts (aborts the
  // process) on some malformed PLY bodies (found by fuzz/mesh_fuzz.cc); CollectPieces
  // fans the polygons instead.
  const aiScene* scene =
      importer.ReadFile(path, aiProcess_ValidateDataStructure | aiProcess_JoinIdenticalVertices);
  if (scene == nullptr || scene->mRootNode == nullptr ||
      (scene->mFlags & AI_SCENE_FLAGS_INCOMPLETE)) {
    throw core::InputError(path + ": cannot read mesh file: " + importer.GetErrorString());
  }
  return *scene;
}

// The scene's meshes with triangles as the part's pieces (in metres); returns their names.
std::vector<std::string> CollectTrianglePieces(const aiScene& scene, const std::string& path,
                                               double unit_scale, Workpiece* part) {
  std::vector<std::string> names;
  aiMatrix4x4 identity;
  std::string bad_face;
  CollectPieces(scene, *scene.mRootNode, identity, unit_scale, &part->pieces, &names, &bad_face);
  core::ThrowUnless(bad_face.empty(), path + ": " + bad_face);
  // Pieces without triangles (points, lines) are dropped, with their names.
  for (size_t k = part->pieces.size(); k-- > 0;) {
    if (!part->pieces[k].triangles.empty()) continue;
    part->pieces.erase(part->pieces.begin() + static_cast<std::ptrdiff_t>(k));
    names.erase(names.begin() + static_cast<std::ptrdiff_t>(k));
  }
  core::ThrowUnless(!part->pieces.empty(), path + ": mesh file contains no triangles");
  return names;
}

// Bounding box, and bounding radius about the centroid.
void ComputeBounds(Workpiece* part) {
  part->aabb_min = part->aabb_max = part->pieces[0].vertices[0];
  for (const ConvexPiece& piece : part->pieces) {
    for (const Vec3& v : piece.vertices) {
      part->aabb_min = part->aabb_min.cwiseMin(v);
      part->aabb_max = part->aabb_max.cwiseMax(v);
      part->bounding_radius = std::max(part->bounding_radius, (v - part->centroid).norm());
    }
  }
}

}  // namespace

Workpiece LoadWorkpiece(const std::string& path, double unit_scale, const std::string& name) {
  // Import the file; its triangle meshes are the pieces.
  Assimp::Importer importer;
  const aiScene& scene = ImportMesh(path, unit_scale, importer);
  Workpiece part;
  part.name = name.empty() ? fs::path(path).stem().string() : name;
  part.source_file = path;
  const std::vector<std::string> names = CollectTrianglePieces(scene, path, unit_scale, &part);
  // Check and prepare each piece; sum volumes and moments.
  double total_volume = 0.0;
  Vec3 total_moment = Vec3::Zero();
  const bool single = part.pieces.size() == 1;
  for (size_t k = 0; k < part.pieces.size(); ++k) {
    const std::string label = path + ": mesh '" + names[k] + "' (piece " + std::to_string(k) + ")";
    PreparePiece(&part.pieces[k], label, single, &part, &total_volume, &total_moment);
  }
  CheckNoRepeatedPieces(part, names, path);
  // Mass properties and bounds.
  part.volume = total_volume;
  part.centroid = total_moment / total_volume;
  ComputeBounds(&part);
  // Parts for a bin are well under 10 m across (the silhouette reader's bound too). Larger
  // ones are a unit mistake (millimetres read as metres), and kilometre-long slivers left
  // the top-view outline empty (boost::geometry's union; found by mesh_fuzz).
  const double across = (part.aabb_max - part.aabb_min).maxCoeff();
  core::ThrowUnless(across <= kMaxPartSize,
                    path + ": the part is " + FormatDouble(across) + " m across (at most " +
                        FormatDouble(kMaxPartSize) + " m); check its unit scale (" +
                        FormatDouble(unit_scale) + " m per mesh unit; 0.001 for millimetres)");
  return part;
}

double TopZ(const Workpiece& part, const Vec3& p_WP, const Eigen::Quaterniond& q_WP) {
  const Eigen::Matrix3d R = q_WP.normalized().toRotationMatrix();
  double top = -std::numeric_limits<double>::infinity();
  for (const ConvexPiece& piece : part.pieces) {
    for (const Vec3& v : piece.vertices) top = std::max(top, (R * v + p_WP).z());
  }
  return top;
}

}  // namespace binpick::sim
