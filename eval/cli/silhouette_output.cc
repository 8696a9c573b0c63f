// What `binpick silhouette` writes: the silhouette document and its scores, the figure,
// the measured points.
#include "eval/cli/silhouette_output.h"

#include <cmath>
#include <cstdint>
#include <sstream>
#include <string>
#include <vector>

#include "eval/report/svg.h"
#include "eval/stats/silhouette_score.h"
#include "io/silhouette_io.h"
#include "sim/scene/workpiece.h"

namespace binpick::eval::cli::silhouette_internal {
namespace {

// Finite numbers as they are; +inf (no silhouette) as null.
nlohmann::json FiniteOrNull(double v) { return std::isfinite(v) ? nlohmann::json(v) : nullptr; }

// The scores of `found` against `truth`, or null when there is no true outline with an
// area (no part under the origin, or a projected outline that is no valid ring).
nlohmann::json ScoreJson(const core::Silhouette& found, const core::Silhouette& truth) {
  if (!HasScorableArea(truth)) return nullptr;
  const SilhouetteScore score = ScoreSilhouette(found, truth);
  return {{"iou", score.iou},
          {"hausdorff_mm", FiniteOrNull(1e3 * score.hausdorff)},
          {"coverage", score.coverage},
          {"area_m2", score.area},
          {"true_area_m2", score.true_area}};
}

}  // namespace

std::string SilhouetteFigureSvg(const core::BreakpointResult& r, const Input& input,
                                const core::Silhouette* truth) {
  SvgDocument svg(800.0);
  SvgStyle frame;
  frame.stroke = "#cccccc";
  frame.stroke_width = 1.0;
  svg.Polyline({input.lo, {input.hi.x(), input.lo.y()}, input.hi, {input.lo.x(), input.hi.y()}},
               true, frame);
  // The laser's course, measurement after measurement (the random points excluded).
  std::vector<core::Vec2> path{r.origin_W.head<2>()};
  for (const core::MeasurementRecord& m : r.trace) {
    if (m.kind != core::MeasurementKind::kRandom) path.push_back(m.target_W);
  }
  SvgStyle laser;
  laser.stroke = "#888888";
  laser.stroke_width = 0.6;
  laser.dash = "2 2";
  if (path.size() >= 2) svg.Polyline(path, false, laser);
  if (truth != nullptr) {
    SvgStyle true_outline;
    true_outline.stroke = "#555555";
    true_outline.stroke_width = 1.5;
    for (const core::Contour& c : truth->contours) svg.Polyline(c.points, c.closed, true_outline);
  }
  for (const core::MeasurementRecord& m : r.trace) {
    SvgStyle dot;
    dot.stroke = "none";
    double radius = 1.6;
    switch (m.kind) {
      case core::MeasurementKind::kRandom:
        dot.fill = "#999999";
        radius = 2.5;
        break;
      case core::MeasurementKind::kMarch:
        dot.fill = "#1f77b4";
        break;
      case core::MeasurementKind::kFollow:
        dot.fill = "#ff7f0e";
        break;
      case core::MeasurementKind::kBisect:
        dot.fill = "#d62728";
        radius = 1.0;
        break;
    }
    if (!m.p_WS) {  // no return: hollow
      dot.stroke = dot.fill;
      dot.fill = "none";
      dot.stroke_width = 0.6;
    }
    svg.Point(m.target_W, radius, dot);
  }
  SvgStyle outline;
  outline.stroke = "#2ca02c";
  outline.stroke_width = 2.5;
  for (const core::Contour& c : r.silhouette.contours) svg.Polyline(c.points, c.closed, outline);
  SvgStyle origin;
  origin.fill = "black";
  origin.stroke = "none";
  svg.Point(r.origin_W.head<2>(), 4.0, origin);
  std::ostringstream caption;
  caption << "binpick silhouette: " << core::BreakpointStatusName(r.status) << ", "
          << r.measurements << " measurements (grey random, blue march, orange follow, red "
          << "bisection, hollow = no return; green = silhouette"
          << (truth != nullptr ? "; dark grey = true outline)" : ")");
  svg.Text({input.lo.x(), input.hi.y()}, caption.str(), 11.0);
  return svg.ToString();
}

std::vector<PlyPoint> TracePoints(const core::BreakpointResult& r) {
  std::vector<PlyPoint> points;
  for (const core::MeasurementRecord& m : r.trace) {
    if (m.p_WS) points.push_back({*m.p_WS, 0, 0.0});
  }
  return points;
}

std::vector<PlyPoint> LaserPoints(const std::vector<sim::RecordedPoint>& recorded) {
  std::vector<PlyPoint> points;
  points.reserve(recorded.size());
  for (const sim::RecordedPoint& p : recorded) {
    points.push_back({p.p_WS, static_cast<std::uint8_t>(p.cameras_used), p.depth_spread});
  }
  return points;
}

nlohmann::json ResultJson(const core::BreakpointResult& r) {
  nlohmann::json out = io::SilhouetteToJson(r.silhouette);
  out["measurements"] = r.measurements;
  out["origin"] = {r.origin_W.x(), r.origin_W.y(), r.origin_W.z()};
  out["status"] = core::BreakpointStatusName(r.status);
  return out;
}

void AddTruthAndScores(const sim::Scene& scene, const sim::Scenario& scenario,
                       const sim::PileResult& pile, const core::BreakpointResult& r,
                       nlohmann::json* out_json) {
  nlohmann::json& out = *out_json;
  const core::Silhouette& truth = pile.truth.topmost_outline;
  nlohmann::json t;
  t["topmost_part"] = pile.truth.topmost;
  t["topmost_model"] =
      pile.truth.topmost >= 0
          ? nlohmann::json(pile.truth.parts[static_cast<size_t>(pile.truth.topmost)].model)
          : nlohmann::json(nullptr);
  const bool searched =
      pile.status != sim::PileStatus::kExploded && r.status == core::BreakpointStatus::kOk;
  const int origin_part =
      searched ? sim::PartAtPoint(scene, *pile.data, r.origin_W, scenario.sensor.laser_pivot) : -1;
  t["origin_part"] = origin_part;
  t["origin_on_topmost"] = origin_part >= 0 && origin_part == pile.truth.topmost;
  out["truth"] = t;
  out["score"] = ScoreJson(r.silhouette, truth);  // null: no part in the bin
  // The part the search followed need not be the topmost one (the origin is the highest
  // of a few random points): its own outline scores the following itself.
  core::Silhouette followed;
  if (origin_part >= 0) {
    const sim::PartTruth& part = pile.truth.parts[static_cast<size_t>(origin_part)];
    followed = sim::TopViewOutline(scene.workpieces()[static_cast<size_t>(part.workpiece)],
                                   part.p_WP, part.q_WP);
  }
  out["score_origin_part"] = ScoreJson(r.silhouette, followed);
}

}  // namespace binpick::eval::cli::silhouette_internal
