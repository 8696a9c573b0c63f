// The pick cell and its settled piles: the same piles `binpick trials` picks from, with
// their ground truth.
#include "bindings.h"
#include "core/errors.h"
#include "sim/pick/gripper_model.h"

namespace binpick::python {
namespace {

py::dict TruthToPython(const sim::GroundTruth& truth) {
  const auto n = static_cast<py::ssize_t>(truth.parts.size());
  py::array_t<double> positions({n, py::ssize_t{3}}), quaternions({n, py::ssize_t{4}});
  py::array_t<double> top_z(n);
  py::array_t<bool> in_bin(n);
  auto p = positions.mutable_unchecked<2>();
  auto q = quaternions.mutable_unchecked<2>();
  auto t = top_z.mutable_unchecked<1>();
  auto b = in_bin.mutable_unchecked<1>();
  py::list models;
  for (py::ssize_t i = 0; i < n; ++i) {
    const sim::PartTruth& part = truth.parts[static_cast<size_t>(i)];
    for (py::ssize_t k = 0; k < 3; ++k) p(i, k) = part.p_WP[k];
    q(i, 0) = part.q_WP.w(), q(i, 1) = part.q_WP.x(), q(i, 2) = part.q_WP.y(), q(i, 3) = part.q_WP.z();
    t(i) = part.top_z;
    b(i) = part.in_bin;
    models.append(part.model);
  }
  py::dict d;
  d["positions"] = positions;
  d["quaternions"] = quaternions;
  d["models"] = models;
  d["top_z"] = top_z;
  d["in_bin"] = in_bin;
  d["topmost"] = truth.topmost;
  d["topmost_model"] = truth.topmost >= 0
                           ? py::object(py::str(truth.parts[static_cast<size_t>(truth.topmost)].model))
                           : py::object(py::none());
  d["topmost_outline"] = ContoursToPython(truth.topmost_outline);
  return d;
}

// Moves every part that is no longer in the bin to a parking area far from the cell, at
// rest (as a clearing run tidies the cell between picks).
int ParkOutOfBin(Pile& pile) {
  const sim::Scene& scene = pile.cell->trial->scene();
  const mjModel& m = scene.model();
  mjData* d = pile.result.data.get();
  mj_kinematics(&m, d);
  const sim::GroundTruth truth = sim::ComputeGroundTruth(scene, *d);
  int parked = 0;
  for (size_t i = 0; i < truth.parts.size(); ++i) {
    if (truth.parts[i].in_bin) continue;
    const int body = scene.parts()[i].body_id;
    const int joint = m.body_jntadr[body];
    if (joint < 0 || m.jnt_type[joint] != mjJNT_FREE) continue;
    mjtNum* qpos = d->qpos + m.jnt_qposadr[joint];
    qpos[0] = 50.0 + 2.0 * static_cast<double>(i);
    qpos[1] = 50.0;
    qpos[2] = 1.0;
    for (int k = 0; k < 6; ++k) d->qvel[m.jnt_dofadr[joint] + k] = 0.0;
    ++parked;
  }
  mj_forward(&m, d);
  pile.result.truth = sim::ComputeGroundTruth(scene, *d);
  return parked;
}

}  // namespace

Cell::Cell(PyScenario s) : scenario(std::move(s)) {
  trial = std::make_unique<sim::PickTrial>(scenario.scenario);
  const sim::GripperIds ids = sim::FindGripperIds(trial->scene().model());
  gripper_bodies = {ids.hand_body, ids.finger_body[0], ids.finger_body[1]};
  // Grasps given from Python: sensed like any grasp source (the depth frame), so the
  // descent is set from the frame as for an external planner.
  trial->AddGraspSource(std::make_unique<CallbackSource>(
      kGivenGraspSource,
      [this](const sim::Scene& scene, const mjData& state, std::uint64_t seed) {
        sim::DepthFrame frame = CaptureFrame(scene, state, seed);
        sim::SourcePlan plan;
        plan.grasps = next_grasps;
        plan.points = frame.points;
        plan.sensing_time_s = frame.sensing_time_s;
        plan.depth = std::move(frame.image);
        return plan;
      }));
  trial->AddGraspSource(MakePythonPlanner(kPythonPlannerSource, &planner, scenario.scenario));
}

void BindPile(py::module_& m) {
  py::class_<Cell, std::shared_ptr<Cell>>(
      m, "Cell",
      "A compiled pick cell of a scenario: bin, parts, gripper and table. Compiling takes\n"
      "about a second; reuse one Cell for many piles.")
      .def(py::init([](py::object scenario) { return std::make_shared<Cell>(ToScenario(scenario)); }),
           py::arg("scenario") = py::none())
      .def_property_readonly("scenario", [](const Cell& c) { return c.scenario; })
      .def(
          "settle",
          [](const std::shared_ptr<Cell>& cell, std::uint64_t seed, std::int64_t index) {
            core::ThrowUnless(index >= 0, "index: expected a trial index >= 0, got " +
                                              std::to_string(index));
            auto pile = std::make_shared<Pile>();
            pile->cell = cell;
            pile->seed = seed;
            pile->index = index;
            {
              py::gil_scoped_release release;
              pile->result = cell->trial->SettledPile(seed, index);
            }
            return pile;
          },
          py::arg("seed") = 1, py::arg("index") = 0,
          "The settled pile of trial `index` of a `binpick trials --seed SEED` run (the same\n"
          "drop, settling and pick-physics resettling).");

  py::class_<Pile, std::shared_ptr<Pile>>(m, "Pile", "A settled pile of a Cell (live MuJoCo state).")
      .def_readonly("seed", &Pile::seed)
      .def_readonly("index", &Pile::index)
      .def_property_readonly("status", [](const Pile& p) { return sim::PileStatusName(p.result.status); },
                             "'settled', 'not_settled', 'exploded' or 'lost_parts'.")
      .def_property_readonly("detail", [](const Pile& p) { return p.result.detail; })
      .def_property_readonly("draw", [](const Pile& p) { return p.result.draw; })
      .def_property_readonly("sim_time", [](const Pile& p) { return p.result.sim_time; })
      .def_property_readonly(
          "truth", [](const Pile& p) { return TruthToPython(p.result.truth); },
          "Ground truth: positions (N x 3), quaternions (N x 4, w x y z), models, top_z,\n"
          "in_bin, topmost (index or -1), topmost_model, topmost_outline (polylines).")
      .def(
          "park_out_of_bin", [](Pile& p) { return ParkOutOfBin(p); },
          "Moves the parts no longer in the bin far away, at rest; returns how many.");
}

}  // namespace binpick::python
