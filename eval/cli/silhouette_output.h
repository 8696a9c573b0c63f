// What `binpick silhouette` writes: the silhouette document, the scores against the pile's
// truth, the figure (the paper's figure 3a) and the measured points for a PLY file.
#pragma once

#include <nlohmann/json.hpp>
#include <vector>

#include "core/silhouette/breakpoint_follower.h"
#include "eval/cli/silhouette_input.h"
#include "eval/io/ply_writer.h"
#include "sim/pick/silhouette_trial.h"
#include "sim/scene/pile.h"
#include "sim/scene/scenario.h"

namespace binpick::eval::cli::silhouette_internal {

// Figure 3a of the paper: the laser's path (dotted), the measured points by purpose,
// and the approximated silhouette; the true outline (grey) when it is known.
std::string SilhouetteFigureSvg(const core::BreakpointResult& r, const Input& input,
                                const core::Silhouette* truth = nullptr);

// Every returned point of the height-map sensor's run (it knows no cameras or spread).
std::vector<PlyPoint> TracePoints(const core::BreakpointResult& r);

// The laser's recorded points, with the cameras that saw each and their depth spread.
std::vector<PlyPoint> LaserPoints(const std::vector<sim::RecordedPoint>& recorded);

// The silhouette document shared by both modes (what `binpick grasps` reads).
nlohmann::json ResultJson(const core::BreakpointResult& r);

// The truth (the topmost part, and the part under the search origin) and the scores of
// the extracted silhouette `r` against both, into `out`.
void AddTruthAndScores(const sim::Scene& scene, const sim::Scenario& scenario,
                       const sim::PileResult& pile, const core::BreakpointResult& r,
                       nlohmann::json* out_json);

}  // namespace binpick::eval::cli::silhouette_internal
