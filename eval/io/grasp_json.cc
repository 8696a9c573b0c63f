#include "eval/io/grasp_json.h"

namespace binpick::eval {
namespace {
nlohmann::json Point(const core::Vec2& p) { return nlohmann::json::array({p.x(), p.y()}); }
nlohmann::json Seg(const core::Segment2& s) {
  return nlohmann::json::array({Point(s.a), Point(s.b)});
}
}  // namespace

nlohmann::json PrimitiveToJson(const core::Primitive& p) {
  nlohmann::json j;
  j["type"] = core::PrimitiveTypeName(p.type);
  j["contour"] = p.contour;
  j["vertex"] = p.vertex;
  j["end_vertex"] = p.end_vertex;
  if (p.bridge) j["bridge"] = true;
  j["segment"] = Seg(p.segment);
  j["l"] = p.l;
  j["a"] = p.a;
  j["d"] = p.d;
  j["h"] = p.h;
  return j;
}

nlohmann::json GraspToJson(const core::Grasp& g, const std::vector<core::Primitive>& prims) {
  nlohmann::json j;
  j["type"] = core::GraspTypeName(g.type);
  j["aperture"] = g.aperture;
  j["center"] = Point(g.center);
  j["theta"] = g.theta;
  j["theta_range"] = nlohmann::json::array({g.theta_range.lo, g.theta_range.hi});
  j["delta"] = g.delta;
  j["delta_range"] = nlohmann::json::array({g.delta_range.lo, g.delta_range.hi});
  j["contacts"] = nlohmann::json::array({Seg(g.contacts[0]), Seg(g.contacts[1])});
  j["score"] = g.score;
  nlohmann::json used = nlohmann::json::array();
  for (const int k : g.primitives) {
    if (k >= 0 && k < static_cast<int>(prims.size())) {
      nlohmann::json p = PrimitiveToJson(prims[k]);
      p["index"] = k;
      used.push_back(p);
    }
  }
  j["primitives"] = used;
  return j;
}

nlohmann::json GraspsToJson(const std::vector<core::Grasp>& grasps,
                            const std::vector<core::Primitive>& prims) {
  nlohmann::json list = nlohmann::json::array();
  for (const auto& g : grasps) list.push_back(GraspToJson(g, prims));
  return {{"grasps", list}};
}

}  // namespace binpick::eval
