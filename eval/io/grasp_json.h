// JSON of planner results, the `binpick grasps` output format:
//   {"grasps": [{"type", "aperture", "center": [x, y], "theta", "theta_range": [lo, hi],
//                "delta", "delta_range": [lo, hi], "contacts": [[[x,y],[x,y]], [[x,y],[x,y]]],
//                "score", "primitives": [{"type": "S", "contour", "vertex", ...}, ...]}]}
#pragma once

#include <nlohmann/json.hpp>
#include <vector>

#include "core/planner/grasp.h"

namespace binpick::eval {

nlohmann::json PrimitiveToJson(const core::Primitive& primitive);

/// One grasp; `primitives` is the list its indices refer to.
nlohmann::json GraspToJson(const core::Grasp& grasp,
                           const std::vector<core::Primitive>& primitives);

/// {"grasps": [...]} in the given order.
nlohmann::json GraspsToJson(const std::vector<core::Grasp>& grasps,
                            const std::vector<core::Primitive>& primitives);

}  // namespace binpick::eval
