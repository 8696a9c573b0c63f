// The planner's picture, like Figure 3 of the paper: the silhouette, its primitives
// coloured by type (S blue, V green, C red, slot bridges dashed blue) and the top grasps
// drawn as the two finger bodies (L x thickness rectangles behind the contact lines).
#pragma once

#include <string>
#include <vector>

#include "core/planner/grasp.h"
#include "core/geometry/silhouette.h"

namespace binpick::eval {

/// SVG text of the figure; `grasps` are drawn in order, the first one boldest, numbered.
std::string GraspFigureSvg(const core::Silhouette& silhouette,
                           const std::vector<core::Primitive>& primitives,
                           const std::vector<core::Grasp>& grasps, const core::Grasper& grasper);

}  // namespace binpick::eval
