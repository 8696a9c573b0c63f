// The paper's planner: stable two-finger grasps of polygons, ranked by a criterion; the
// same fields as `binpick grasps`.
#include "bindings.h"
#include "core/errors.h"
#include "core/planner/grasp.h"
#include "core/planner/ranking.h"
#include "eval/io/grasp_json.h"

namespace binpick::python {
namespace {

core::Grasper GrasperFromPython(py::handle h) {
  core::Grasper g;
  if (h.is_none()) return g;
  core::ThrowUnless(py::isinstance<py::dict>(h),
                    "grasper: expected a dict {finger_length, finger_thickness, max_opening, "
                    "friction, min_jaw_overlap}");
  for (const auto& item : h.cast<py::dict>()) {
    const std::string key = py::str(item.first);
    double* field = key == "finger_length"      ? &g.finger_length
                    : key == "finger_thickness" ? &g.finger_thickness
                    : key == "max_opening"      ? &g.max_opening
                    : key == "friction"         ? &g.friction
                    : key == "min_jaw_overlap"  ? &g.min_jaw_overlap
                                                : nullptr;
    core::ThrowUnless(field != nullptr, "grasper." + key + ": unknown key");
    try {
      *field = item.second.cast<double>();
    } catch (const py::cast_error&) {
      throw core::InputError("grasper." + key + ": expected a number, got " +
                             std::string(py::str(py::repr(item.second))));
    }
  }
  core::ValidateGrasper(g);
  return g;
}

py::list FindGrasps(py::handle polygons, py::handle grasper_py, const std::string& criterion_name,
                    py::object top) {
  const core::Grasper grasper = GrasperFromPython(grasper_py);
  const core::Criterion& criterion = core::FindCriterion(criterion_name);
  const core::Silhouette raw = SilhouetteFromPython(polygons);
  nlohmann::json result;
  {
    py::gil_scoped_release release;
    const core::Silhouette silhouette = core::NormalizeSilhouette(raw);
    std::vector<core::Grasp> grasps = core::FindGrasps(silhouette, grasper);
    const std::vector<core::Primitive> primitives = core::SegmentPrimitives(silhouette, grasper);
    core::RankGrasps(criterion, core::RankingContext(silhouette, grasper), &grasps);
    result = eval::GraspsToJson(grasps, primitives);
  }
  py::list out = ToPython(result["grasps"]).cast<py::list>();
  if (!top.is_none()) {
    const auto k = top.cast<py::ssize_t>();
    core::ThrowUnless(k > 0, "top: expected a positive integer, got " + std::to_string(k));
    if (static_cast<py::ssize_t>(py::len(out)) > k) out = out[py::slice(0, k, 1)];
  }
  return out;
}

}  // namespace

void BindPlanner(py::module_& m) {
  m.def("find_grasps", &FindGrasps, py::arg("polygons"), py::arg("grasper") = py::none(),
        py::arg("criterion") = "paper", py::arg("top") = py::none(),
        "Every stable two-finger grasp of a silhouette, ranked best first by `criterion`.\n"
        "polygons: a list of N x 2 arrays (closed contours, part on the left: outer\n"
        "counter-clockwise, holes clockwise) or of {'points', 'closed'} dicts, or a\n"
        "silhouette dict {'contours': [...]}. grasper: {'finger_length', 'finger_thickness',\n"
        "'max_opening', 'friction', 'min_jaw_overlap'} (defaults 0.03, 0.01, 0.12, 0 and the\n"
        "paper's finger rule: as `binpick grasps`).\n"
        "Returns a list of dicts with every field `binpick grasps` prints.");
  m.def(
      "criteria",
      [] {
        py::list out;
        for (const core::Criterion& c : core::Criteria()) out.append(py::make_tuple(c.name, c.description));
        return out;
      },
      "The ranking criteria: (name, description) pairs.");
}

}  // namespace binpick::python
