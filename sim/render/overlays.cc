#include "sim/render/overlays.h"

#include <algorithm>
#include <cmath>
#include <optional>

namespace binpick::sim {
namespace {

Rgba KindColour(core::MeasurementKind kind) {
  switch (kind) {
    case core::MeasurementKind::kRandom:
      return kRandomColour;
    case core::MeasurementKind::kMarch:
      return kMarchColour;
    case core::MeasurementKind::kFollow:
      return kFollowColour;
    case core::MeasurementKind::kBisect:
      return kBisectColour;
  }
  return kRandomColour;
}

Eigen::Vector3d At(const core::Vec2& p, double z) { return Eigen::Vector3d(p.x(), p.y(), z); }

}  // namespace

Overlay LaserPathOverlay(const core::BreakpointResult& result, const OverlayScale& scale,
                         double lift) {
  Overlay out;
  const double path_radius = 0.5 * scale.line_radius;
  const double dot = 1.5 * scale.line_radius;
  // The random points are drawn as dots only: the path starts at the origin.
  std::optional<Eigen::Vector3d> previous;
  bool started = false;
  for (const core::MeasurementRecord& m : result.trace) {
    if (!m.p_WS) {
      out.Sphere(At(m.target_W, lift), 0.6 * dot, kNoReturnColour);
      continue;
    }
    const Eigen::Vector3d p = *m.p_WS + Eigen::Vector3d(0.0, 0.0, lift);
    const Rgba colour = KindColour(m.kind);
    out.Sphere(p, dot, colour);
    if (m.kind == core::MeasurementKind::kRandom) continue;
    if (!started) {
      previous = result.origin_W + Eigen::Vector3d(0.0, 0.0, lift);
      started = true;
    }
    if (previous) out.Segment(*previous, p, path_radius, colour);
    previous = p;
  }
  if (result.status == core::BreakpointStatus::kOk || result.measurements > 0) {
    out.Sphere(result.origin_W + Eigen::Vector3d(0.0, 0.0, lift), 3.0 * scale.line_radius,
               kOriginColour);
  }
  return out;
}

Overlay SilhouetteOverlay(const core::Silhouette& silhouette,
                          const std::vector<core::Primitive>& primitives, double z,
                          const OverlayScale& scale) {
  Overlay out;
  const double r = scale.line_radius;
  for (const core::Contour& contour : silhouette.contours) {
    const size_t n = contour.points.size();
    if (n == 0) continue;
    const size_t edges = contour.closed ? n : n - 1;
    for (size_t i = 0; i < edges; ++i) {
      out.Segment(At(contour.points[i], z), At(contour.points[(i + 1) % n], z), 0.6 * r,
                  kSilhouetteColour);
    }
  }
  // Primitives slightly above the outline so they are seen over it.
  const double zp = z + r;
  for (const core::Primitive& p : primitives) {
    switch (p.type) {
      case core::PrimitiveType::kStraight:
        out.Segment(At(p.segment.a, zp), At(p.segment.b, zp), r, kStraightColour);
        break;
      case core::PrimitiveType::kConvex:
        out.Sphere(At(0.5 * (p.segment.a + p.segment.b), zp + r), 2.0 * r, kConvexColour);
        break;
      case core::PrimitiveType::kConcave: {
        const core::Contour& contour = silhouette.contours[static_cast<size_t>(p.contour)];
        if (p.vertex == p.end_vertex) {
          out.Sphere(At(contour.points[static_cast<size_t>(p.vertex)], zp + r), 2.0 * r,
                     kConcaveColour);
        } else {
          out.Segment(At(p.segment.a, zp), At(p.segment.b, zp), r, kConcaveColour);
        }
        break;
      }
    }
  }
  return out;
}

Overlay GraspFingersOverlay(const std::vector<core::Grasp>& grasps, const GripperDef& gripper,
                            double tip_z, int count) {
  Overlay out;
  const double L = gripper.finger_length, thick = gripper.finger_thickness;
  const double depth = gripper.finger_depth;
  const int shown = std::min<int>(count, static_cast<int>(grasps.size()));
  // Worst first, so that the best is drawn last (on top where they overlap).
  for (int i = std::min(shown, 3) - 1; i >= 0; --i) {
    const core::Grasp& g = grasps[static_cast<size_t>(i)];
    const Eigen::Vector3d u(std::cos(g.theta), std::sin(g.theta), 0.0);
    const Eigen::Vector3d n(-u.y(), u.x(), 0.0);
    Eigen::Matrix3d R;
    R.col(0) = u;
    R.col(1) = n;
    R.col(2) = Eigen::Vector3d::UnitZ();
    const core::Vec2 n2(n.x(), n.y());
    const double c = g.center.dot(n2);
    const double t1 = c - 0.5 * g.aperture, t2 = c + 0.5 * g.aperture;
    Rgba colour = kGraspRankColours[i];
    colour.a = kFingerAlpha;
    const Eigen::Vector3d half(0.5 * L, 0.5 * thick, 0.5 * depth);
    const double zc = tip_z + 0.5 * depth;
    out.Box(g.delta * u + (t1 - 0.5 * thick) * n + zc * Eigen::Vector3d::UnitZ(), R, half, colour);
    out.Box(g.delta * u + (t2 + 0.5 * thick) * n + zc * Eigen::Vector3d::UnitZ(), R, half, colour);
  }
  return out;
}

double FingertipDrawHeight(const core::BreakpointResult& result, const GripperDef& gripper) {
  return std::max(0.0, result.origin_W.z() - gripper.insertion_depth);
}

}  // namespace binpick::sim
