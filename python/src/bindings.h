// Shared pieces of the _binpick module: JSON <-> Python conversion, numpy helpers, and
// the classes several subsystems' bindings use (Cell: a compiled pick cell; Pile: one
// settled pile of it).
#pragma once

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "core/geometry/silhouette.h"
#include "sim/pick/grasp_source.h"
#include "sim/sensor/depth_camera.h"
#include "sim/pick/pick_trial.h"
#include "sim/scene/pile.h"
#include "sim/scene/scenario.h"

namespace binpick::python {

namespace py = pybind11;

/// JSON values as Python objects (dict, list, str, int, float, bool, None) and back.
py::object ToPython(const nlohmann::json& j);
py::object ToPython(const nlohmann::ordered_json& j);
/// Accepts what json.dumps accepts plus numpy arrays and numpy scalars. Throws
/// core::InputError naming `where` for anything else.
nlohmann::json FromPython(py::handle h, const std::string& where = "value");

/// Rows of 3-vectors as an N x 3 float64 array.
py::array_t<double> Rows3(const std::vector<Eigen::Vector3d>& points);
/// A silhouette as a list of {"points": N x 2 array, "closed": bool}.
py::list ContoursToPython(const core::Silhouette& silhouette);
/// Polygons from Python: a list of N x 2 arrays (closed contours) or of dicts
/// {"points": ..., "closed": bool}, or a dict {"contours": [...]}.
core::Silhouette SilhouetteFromPython(py::handle polygons);

/// A scenario as loaded and validated, with its JSON document (what a run records).
struct PyScenario {
  sim::Scenario scenario;
  nlohmann::json document;  ///< the document given (after defaults are not filled in).
  std::string file;         ///< the file, or "<dict>" for a dict.
};
/// A path, a dict or a PyScenario (None: scenarios/paper.json). Throws core::InputError.
PyScenario ToScenario(py::handle source);

/// A grasp to execute from Python: (x, y, z, theta, opening) or a reply-style dict
/// {"position": [..], "approach": [..], "closing": [..], "opening": w, "score": s}.
sim::PlannedGrasp GraspFromPython(py::handle grasp);

/// A grasp source whose grasps come from a function (set before each pick).
class CallbackSource : public sim::GraspSource {
 public:
  using PlanFunction =
      std::function<sim::SourcePlan(const sim::Scene&, const mjData&, std::uint64_t)>;
  CallbackSource(std::string name, PlanFunction plan) : name_(std::move(name)), plan_(plan) {}
  const std::string& name() const override { return name_; }
  sim::SourcePlan Plan(const sim::Scene& scene, const mjData& state, std::uint64_t seed) override {
    return plan_(scene, state, seed);
  }

 private:
  std::string name_;
  PlanFunction plan_;
};

/// The criterion name under which a Cell executes grasps given from Python.
inline constexpr const char* kGivenGraspSource = "grasp";
/// The criterion name of a Python planner (Cell.pick(planner=...), trials(planner=...)).
inline constexpr const char* kPythonPlannerSource = "python";

/// A grasp source calling a Python function with the exec protocol's request (borrowed: the
/// caller keeps it alive); its failures are the plan's error (outcome planner_error).
/// `*planner` is read at every pick.
std::unique_ptr<sim::GraspSource> MakePythonPlanner(const std::string& name,
                                                    const py::handle* planner,
                                                    const sim::Scenario& scenario);

/// A compiled pick cell (bin, parts, gripper, table) of one scenario.
struct Cell {
  explicit Cell(PyScenario s);
  PyScenario scenario;
  std::unique_ptr<sim::PickTrial> trial;
  std::vector<int> gripper_bodies;           ///< hidden from the sensors.
  std::vector<sim::PlannedGrasp> next_grasps;  ///< what kGivenGraspSource returns next.
  py::handle planner;  ///< what kPythonPlannerSource calls (borrowed, during a pick).
};

/// One settled pile of a Cell (its mjData belongs to the cell's model).
struct Pile {
  std::shared_ptr<Cell> cell;
  sim::PileResult result;
  std::uint64_t seed = 0;
  std::int64_t index = 0;
  const mjModel& model() const { return cell->trial->scene().model(); }
};

/// A depth frame of `state` exactly as a grasp source senses it (noise from `seed`).
sim::DepthFrame CaptureFrame(const sim::Scene& scene, const mjData& state, std::uint64_t seed);
/// {"depth": H x W float32, "intrinsics": {...}, "camera_pose": 4 x 4, "points": N x 3}.
py::dict FrameToPython(const core::DepthImage& image);

void BindScenario(py::module_& m);
void BindPile(py::module_& m);
void BindSensor(py::module_& m);
void BindPlanner(py::module_& m);
void BindDepth(py::module_& m);
void BindPick(py::module_& m);
void BindTrials(py::module_& m);
void BindRender(py::module_& m);

}  // namespace binpick::python
