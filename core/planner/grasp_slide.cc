// A trapezoid or a triangle moved along its jaws, within the positions the paper's section
// III.2 gives it (core/planner/grasp.h, GraspAtDelta).
#include <cmath>
#include <string>

#include "core/errors.h"
#include "core/planner/grasp.h"
#include "core/planner/internal/context.h"
#include "core/planner/internal/primitives_geometry.h"

namespace binpick::core {
namespace {

// The contact of a jaw at lateral offset c (its own frame) on primitive p.
Segment2 JawContact(const Primitive& p, const planner::Frame& frame, double c, double L) {
  if (p.type == PrimitiveType::kConvex) {
    const Vec2 v = 0.5 * (p.segment.a + p.segment.b);
    return {v, v};
  }
  const planner::StraightContact s = planner::StraightAt(p.segment, frame.u, frame.n, c, L);
  if (!s.valid) throw InputError("GraspAtDelta: the jaw does not touch its edge");
  return s.contact;
}

}  // namespace

bool SlidesAlongJaws(const Grasp& g) {
  return g.type == GraspType::kTrapezoid || g.type == GraspType::kTriangle;
}

Grasp GraspAtDelta(const Grasp& g, double delta, const std::vector<Primitive>& primitives,
                   const Grasper& grasper) {
  if (!SlidesAlongJaws(g)) {
    throw InputError(std::string("GraspAtDelta: a ") + GraspTypeName(g.type) +
                     " does not slide along its jaws");
  }
  for (const int k : g.primitives) {
    if (k < 0 || static_cast<size_t>(k) >= primitives.size()) {
      throw InputError("GraspAtDelta: primitive index " + std::to_string(k) + " out of range");
    }
  }
  if (!(delta >= g.delta_range.lo && delta <= g.delta_range.hi)) {
    throw InputError("GraspAtDelta: delta " + std::to_string(delta) + " outside delta_range");
  }
  const planner::Frame fr1 = planner::FrameAt(g.theta), fr2 = planner::FrameAt(g.theta + M_PI);
  const double L = grasper.finger_length;
  Grasp out = g;
  out.delta = delta;
  out.center = g.center + (delta - g.delta) * fr1.u;
  out.contacts = {JawContact(primitives[static_cast<size_t>(g.primitives[0])], fr1, delta, L),
                  JawContact(primitives[static_cast<size_t>(g.primitives[1])], fr2, -delta, L)};
  return out;
}

std::vector<double> SlideOffsets(const Grasp& g, double step, double margin, int max_count) {
  std::vector<double> out;
  if (!SlidesAlongJaws(g) || !(step > 0.0)) return out;
  const double lo = g.delta_range.lo + margin, hi = g.delta_range.hi - margin;
  for (int k = 1; static_cast<int>(out.size()) < max_count; ++k) {
    const double up = g.delta + k * step, down = g.delta - k * step;
    if (up > hi && down < lo) break;
    if (up <= hi) out.push_back(up);
    if (down >= lo && static_cast<int>(out.size()) < max_count) out.push_back(down);
  }
  return out;
}

}  // namespace binpick::core
