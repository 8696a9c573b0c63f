// Workpieces: rigid parts made of convex pieces, loaded from mesh files through assimp.
//
// Frames and units: every vertex is in the PART frame P of the mesh file, scaled to
// metres by the unit scale; a posed part is X_WP (position p_WP, orientation q_WP).
// MuJoCo collides the convex hull of every mesh geom, so a non-convex part must be
// several convex pieces: each mesh in the file is one piece. Pieces of one part may touch
// but should not overlap (mass is the sum over pieces).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <string>
#include <vector>

#include "core/geometry/geometry.h"
#include "core/geometry/silhouette.h"

namespace binpick::sim {

/// One convex piece of a part: a closed triangle mesh in the part frame, metres.
struct ConvexPiece {
  std::vector<core::Vec3> vertices;
  std::vector<std::array<int, 3>> triangles;  ///< counter-clockwise seen from outside.
  /// True when the piece is exactly a rectangular box (8 vertices); it is then collided
  /// as a MuJoCo box primitive (more contacts, faster) with these parameters.
  bool is_box = false;
  core::Vec3 box_center = core::Vec3::Zero();     ///< in P.
  core::Vec3 box_half_size = core::Vec3::Zero();  ///< half extents along the box axes.
  Eigen::Quaterniond box_orientation = Eigen::Quaterniond::Identity();  ///< box axes in P.
};

/// A rigid part. `name` is the model name (built-in) or the mesh file's stem.
struct Workpiece {
  std::string name;
  std::string source_file;  ///< the mesh file it was loaded from.
  std::vector<ConvexPiece> pieces;
  double volume = 0.0;                       ///< m^3, sum over pieces.
  core::Vec3 centroid = core::Vec3::Zero();  ///< volume centroid in P.
  double bounding_radius = 0.0;              ///< max |v - centroid| over vertices, m.
  core::Vec3 aabb_min = core::Vec3::Zero();  ///< bounding box in P.
  core::Vec3 aabb_max = core::Vec3::Zero();
  std::vector<std::string> warnings;  ///< e.g. a non-convex mesh used as hull.
};

/// Loads a part from any file assimp reads (OBJ, STL, PLY, glTF, ...). Each mesh in the
/// file is one convex piece; `unit_scale` converts file units to metres (0.001 for mm).
/// A single non-convex mesh is replaced by its convex hull and a warning is added to
/// Workpiece::warnings saying so. Several meshes that are not convex each use their
/// hull, also with a warning. Throws core::InputError naming the file for a missing or
/// unreadable file, a file without triangles, a degenerate (flat or zero-volume) piece,
/// a piece that is not a closed, consistently oriented surface (an edge not shared by
/// exactly two triangles, one in each direction: a hole, a fin, a flipped triangle),
/// NaN/inf coordinates, or unit_scale not finite and > 0.
Workpiece LoadWorkpiece(const std::string& path, double unit_scale = 1.0,
                        const std::string& name = "");

/// Names of the built-in models in models/ (files models/<name>.obj), sorted.
std::vector<std::string> BuiltinModelNames();

/// The models/ folder: $BINPICK_MODELS_DIR if set, else <source>/models found through
/// FindDataDir. Throws core::InputError if it cannot be found.
std::string ModelsDir();

/// Path of the built-in model `name`. Throws core::InputError listing the known names
/// when there is no such model.
std::string BuiltinModelPath(const std::string& name);

/// Finds a data folder of the source tree (`models`, `scenarios`): tried in order
/// $BINPICK_SOURCE_DIR/<sub>, <dir of the running executable>/../<sub> and /../../<sub>,
/// <compile-time source dir>/<sub>, ./<sub>. Returns "" if none exists.
std::string FindDataDir(const std::string& sub);

/// Convex hull of a 3-D point set as outward-facing triangles (indices into `points`;
/// unused points are kept). Returns no triangles for fewer than 4 points or a set
/// that is (nearly) flat.
std::vector<std::array<int, 3>> ConvexHull3(const std::vector<core::Vec3>& points);

/// The outline of a posed part seen from above (+z down onto the x-y plane): the union
/// of the projected convex hulls of its pieces. Outer contours counter-clockwise, holes
/// clockwise (core/silhouette.h); a hole appears only where one sees through the part.
core::Silhouette TopViewOutline(const Workpiece& part, const core::Vec3& p_WP,
                                const Eigen::Quaterniond& q_WP);

/// Highest z of the posed part's vertices, metres.
double TopZ(const Workpiece& part, const core::Vec3& p_WP, const Eigen::Quaterniond& q_WP);

}  // namespace binpick::sim
