#include "eval/report/svg_grasps.h"

#include <cstdio>

#include "eval/report/svg.h"

namespace binpick::eval {

std::string GraspFigureSvg(const core::Silhouette& silhouette,
                           const std::vector<core::Primitive>& primitives,
                           const std::vector<core::Grasp>& grasps, const core::Grasper& grasper) {
  SvgDocument svg(900.0, 30.0);
  // The part: contours in grey.
  for (const auto& contour : silhouette.contours) {
    SvgStyle style;
    style.stroke = "#555555";
    style.fill = contour.closed ? "#eeeeee" : "none";
    style.stroke_width = 1.0;
    svg.Polyline(contour.points, contour.closed, style);
  }
  // Primitives by type.
  for (const auto& p : primitives) {
    SvgStyle style;
    style.stroke_width = 2.0;
    switch (p.type) {
      case core::PrimitiveType::kStraight:
        style.stroke = "#1f77b4";
        if (p.bridge) style.dash = "5 3";
        svg.Segment(p.segment.a, p.segment.b, style);
        break;
      case core::PrimitiveType::kConvex:
        style.stroke = "none";
        style.fill = "#2ca02c";
        svg.Point(0.5 * (p.segment.a + p.segment.b), 3.5, style);
        break;
      case core::PrimitiveType::kConcave:
        if (p.vertex != p.end_vertex) break;  // wide notches: drawn by their grasps only
        style.stroke = "none";
        style.fill = "#d62728";
        svg.Point(silhouette.contours[p.contour].points[p.vertex], 3.5, style);
        break;
    }
  }
  // Grasps: finger bodies.
  const char* colours[] = {"#ff7f0e", "#9467bd", "#8c564b", "#e377c2", "#17becf", "#bcbd22"};
  const double L = grasper.finger_length, thick = grasper.finger_thickness;
  for (size_t i = 0; i < grasps.size(); ++i) {
    const core::Grasp& g = grasps[i];
    const core::Vec2 u = core::Direction(g.theta), n = core::LeftNormal(g.theta);
    const double c = g.center.dot(n);
    const double t1 = c - 0.5 * g.aperture, t2 = c + 0.5 * g.aperture;
    const auto rect = [&](double y0, double y1) {
      return std::vector<core::Vec2>{
          (g.delta - 0.5 * L) * u + y0 * n, (g.delta + 0.5 * L) * u + y0 * n,
          (g.delta + 0.5 * L) * u + y1 * n, (g.delta - 0.5 * L) * u + y1 * n};
    };
    SvgStyle style;
    style.stroke = colours[i % 6];
    style.fill = colours[i % 6];
    style.opacity = i == 0 ? 0.8 : 0.45;
    style.stroke_width = i == 0 ? 2.0 : 1.0;
    svg.Polyline(rect(t1 - thick, t1), true, style);
    svg.Polyline(rect(t2, t2 + thick), true, style);
    SvgStyle axis;
    axis.stroke = colours[i % 6];
    axis.dash = "3 3";
    axis.stroke_width = 1.0;
    svg.Segment(t1 * n + g.delta * u, t2 * n + g.delta * u, axis);
    char label[64];
    std::snprintf(label, sizeof label, "%zu %s", i + 1, core::GraspTypeName(g.type));
    svg.Text((g.delta + 0.5 * L) * u + (t2 + thick) * n, label, 12.0, colours[i % 6]);
  }
  return svg.ToString();
}

}  // namespace binpick::eval
