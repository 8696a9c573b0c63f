// Internal to LoadWorkpiece (users include sim/scene/workpiece.h): the steps that have their
// own files. Loading reads a mesh file in this order: the header checks assimp needs before
// it reads the file (mesh_header_checks.cc), the import of its meshes (workpiece.cc), then
// the checks and preparation of each piece (convex_piece.cc), which uses the hull
// (convex_hull.cc).
#pragma once

#include <string>
#include <vector>

#include "core/checks.h"
#include "sim/scene/workpiece.h"

namespace binpick::sim::workpiece_internal {

/// Length of the diagonal of the points' bounding box (the scale of the mesh's tolerances).
double Extent(const std::vector<core::Vec3>& points);

// 6 significant digits (as ostream prints): the wording of mesh errors is pinned by tests.
inline std::string FormatDouble(double x) { return core::FormatNumber(x, 6); }

/// Refuses a PLY file whose header assimp 5.2.5 cannot survive: no `end_header` line, an
/// element declared twice, no data after the header, a NUL byte in an ASCII body.
void CheckPlyHeader(const std::string& path);

/// Refuses a PLY or OFF header that declares more elements than the file has bytes.
void CheckHeaderCounts(const std::string& path);

/// Checks one piece (finite, solid, closed), orients it outwards, replaces a non-convex
/// piece by its hull (with a warning in part->warnings), detects boxes; adds its volume
/// and first moment. `label` names the piece in errors; `single`: the part's only piece.
void PreparePiece(ConvexPiece* piece, const std::string& label, bool single, Workpiece* part,
                  double* total_volume, core::Vec3* total_moment);

/// Throws naming both meshes when a piece repeats another's vertices.
void CheckNoRepeatedPieces(const Workpiece& part, const std::vector<std::string>& names,
                           const std::string& path);

}  // namespace binpick::sim::workpiece_internal
