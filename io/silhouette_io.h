// The silhouette file format shared by `binpick grasps` (input) and `binpick silhouette`
// (output), so the two pipe together:
//   {"contours": [{"points": [[x, y], ...], "closed": true}, ...]}
// Coordinates in metres, y up, the part on the left of each oriented contour.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "core/geometry/silhouette.h"

namespace binpick::io {

/// Parses and validates a silhouette document. `file` names the source in errors.
/// Throws core::InputError naming the file, the JSON path and the value for malformed
/// JSON, unknown keys, wrong types, non-finite numbers or a point that is not [x, y].
/// The other keys written by `binpick silhouette` (`measurements`, `origin`, `status`, and
/// with --scenario `scenario`, `seed`, `index`, `pile_status`, `points`, `returns`,
/// `sensor_time_s`, `truth`, `score`, `score_origin_part`, `ply`) are accepted and
/// ignored. Coordinates are metres, finite and within +-10 m. The result is not normalised
/// (see core::NormalizeSilhouette).
core::Silhouette ParseSilhouetteJson(const std::string& text, const std::string& file);

/// Reads `path` ("-" or /dev/stdin for standard input) and parses it.
core::Silhouette ReadSilhouetteFile(const std::string& path);

/// {"contours": [...]} for `silhouette`; other keys can be added to the returned object.
nlohmann::json SilhouetteToJson(const core::Silhouette& silhouette);

}  // namespace binpick::io
