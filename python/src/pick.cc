// Picks: one complete trial as `binpick pick` runs it (a criterion, a grasp given from
// Python, or a Python planner), and a grasp executed in place on a live pile.
#include <chrono>

#include "bindings.h"
#include "core/errors.h"
#include "sim/pick/external_planner.h"
#include "sim/sensor/capture_io.h"

namespace binpick::python {
namespace {

using Clock = std::chrono::steady_clock;

// The first line of a Python exception's text.
std::string FirstLine(const std::string& text) {
  const std::string line = text.substr(0, text.find('\n'));
  return line.size() > 300 ? line.substr(0, 300) + "..." : line;
}

// The request of the exec protocol, as Python objects: the same document (its `files`
// None: nothing is written), plus the frame itself as `depth` (H x W float32, quantised
// as depth.png is) and `points` (N x 3, world frame).
py::dict PlannerRequest(const core::DepthImage& image, const sim::Scenario& scenario,
                        std::uint64_t seed) {
  const core::DepthImage quantized = sim::QuantizeDepth(image);
  nlohmann::ordered_json j = sim::PlannerRequestJson(sim::CaptureFiles{}, quantized, scenario, seed);
  j["files"] = nullptr;
  py::dict request = ToPython(j).cast<py::dict>();
  py::dict frame = FrameToPython(quantized);
  request["depth"] = frame["depth"];
  request["points"] = frame["points"];
  return request;
}

// Calls the planner (with the GIL) and parses its reply as the exec protocol does; a
// raise or a bad reply is the plan's error (outcome planner_error).
void CallPlanner(py::handle planner, const sim::Scenario& scenario, std::uint64_t seed,
                 sim::SourcePlan* plan) {
  py::gil_scoped_acquire gil;
  if (!planner || planner.is_none()) {
    plan->error = "no Python planner given";
    return;
  }
  const auto start = Clock::now();
  std::string reply;
  try {
    py::object result = planner(PlannerRequest(plan->depth, scenario, seed));
    if (!py::isinstance<py::dict>(result)) {
      plan->error = "malformed reply: expected a dict {\"grasps\": [...]}, got a " +
                    std::string(py::str(result.get_type().attr("__name__")));
    } else {
      reply = FromPython(result, "reply").dump();
    }
  } catch (py::error_already_set& e) {
    plan->error = "planner raised " + FirstLine(e.what());
  } catch (const std::exception& e) {
    plan->error = std::string("malformed reply: ") + e.what();
  }
  plan->planning_time_s = std::chrono::duration<double>(Clock::now() - start).count();
  if (!plan->error.empty()) return;
  std::string error;
  plan->grasps = sim::ParsePlannerReply(reply, &error);
  if (!error.empty()) plan->error = error;
}

py::object Record(const sim::PickTrialResult& result, const Cell& cell, std::uint64_t seed,
                  std::int64_t index) {
  nlohmann::ordered_json record = sim::PickTrialResultToJson(result);
  record["scenario"] = cell.scenario.file;
  record["seed"] = seed;
  record["index"] = index;
  return ToPython(record);
}

// The criterion of a pick: exactly one of criterion, grasp, planner (none: the scenario's).
std::string PickCriterion(Cell& cell, py::handle criterion, py::handle grasp, py::handle planner) {
  const int given = !criterion.is_none() + !grasp.is_none() + !planner.is_none();
  core::ThrowUnless(given <= 1, "pick: give one of criterion, grasp and planner");
  if (!grasp.is_none()) {
    cell.next_grasps.clear();
    if (py::isinstance<py::list>(grasp)) {
      for (const auto& g : grasp) cell.next_grasps.push_back(GraspFromPython(g));
    } else {
      cell.next_grasps.push_back(GraspFromPython(grasp));
    }
    return kGivenGraspSource;
  }
  if (!planner.is_none()) return kPythonPlannerSource;
  const std::string name =
      criterion.is_none() ? cell.scenario.scenario.planner.criterion : criterion.cast<std::string>();
  if (!sim::IsGraspSourceName(name)) core::FindCriterion(name);
  return name;
}

}  // namespace

std::unique_ptr<sim::GraspSource> MakePythonPlanner(const std::string& name,
                                                    const py::handle* planner,
                                                    const sim::Scenario& scenario) {
  return std::make_unique<CallbackSource>(
      name, [planner, scenario](const sim::Scene& scene, const mjData& state, std::uint64_t seed) {
        sim::SourcePlan plan;
        sim::DepthFrame frame = CaptureFrame(scene, state, seed);
        plan.points = frame.points;
        plan.sensing_time_s = frame.sensing_time_s;
        plan.depth = std::move(frame.image);
        CallPlanner(*planner, scenario, seed, &plan);
        return plan;
      });
}

void BindPick(py::module_& m) {
  py::class_<Cell, std::shared_ptr<Cell>> cell =
      py::reinterpret_borrow<py::class_<Cell, std::shared_ptr<Cell>>>(m.attr("Cell"));
  cell.def(
      "pick",
      [](Cell& c, std::uint64_t seed, std::int64_t index, py::object criterion, py::object grasp,
         py::object planner) {
        core::ThrowUnless(index >= 0, "index: expected a trial index >= 0, got " +
                                          std::to_string(index));
        const std::string name = PickCriterion(c, criterion, grasp, planner);
        // The cell's "python" source calls the planner of this pick (borrowed from the caller).
        c.planner = planner;
        std::vector<sim::PickTrialResult> results;
        {
          py::gil_scoped_release release;
          results = c.trial->Run(seed, index, {name});
        }
        c.planner = py::none();
        return Record(results.at(0), c, seed, index);
      },
      py::arg("seed") = 1, py::arg("index") = 0, py::kw_only(), py::arg("criterion") = py::none(),
      py::arg("grasp") = py::none(), py::arg("planner") = py::none(),
      "Trial `index` of seed `seed` as `binpick pick` runs it (its own settled pile) and the\n"
      "record `binpick pick` prints (a dict). With criterion: a ranking criterion or a grasp\n"
      "source name (default: the scenario's). With grasp: that grasp ((x, y, z, theta,\n"
      "opening) or a reply-style dict, or a ranked list of them) instead of a planner.\n"
      "With planner: a Python function taking the exec protocol's request (see trials()).");

  py::class_<Pile, std::shared_ptr<Pile>> pile =
      py::reinterpret_borrow<py::class_<Pile, std::shared_ptr<Pile>>>(m.attr("Pile"));
  pile.def(
      "execute",
      [](Pile& p, py::object grasp, std::uint64_t stream_seed, py::object criterion) {
        Cell& c = *p.cell;
        const std::string name = PickCriterion(c, criterion, grasp, py::none());
        sim::PickTrialResult result;
        {
          py::gil_scoped_release release;
          result = c.trial->PickFrom(p.result.data.get(), stream_seed, name);
          mj_kinematics(&p.model(), p.result.data.get());
          p.result.truth = sim::ComputeGroundTruth(c.trial->scene(), *p.result.data);
        }
        return Record(result, c, p.seed, p.index);
      },
      py::arg("grasp") = py::none(), py::arg("stream_seed") = 0, py::arg("criterion") = py::none(),
      "One pick IN PLACE on this pile's current state (the pile then holds what the pick\n"
      "left): the grasp given ((x, y, z, theta, opening) or a dict), or with criterion the\n"
      "whole pipeline of that criterion. Random streams derive from stream_seed. Returns\n"
      "the pick's record (outcome, slip, points, ...).");
}

}  // namespace binpick::python
