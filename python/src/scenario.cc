// Scenarios from a file or a dict, validated as the command line validates them.
#include <fstream>
#include <sstream>

#include "bindings.h"
#include "core/errors.h"

namespace binpick::python {
namespace {

nlohmann::json ReadDocument(const std::string& path) {
  std::ifstream in(path);
  core::ThrowUnless(in.good(), path + ": cannot open the scenario file");
  std::stringstream text;
  text << in.rdbuf();
  nlohmann::json j = nlohmann::json::parse(text.str(), nullptr, false);
  core::ThrowUnless(!j.is_discarded() && j.is_object(), path + ": not a JSON object");
  return j;
}

}  // namespace

PyScenario ToScenario(py::handle source) {
  if (py::isinstance<PyScenario>(source)) return source.cast<PyScenario>();
  PyScenario s;
  if (source.is_none() || py::isinstance<py::str>(source) || py::hasattr(source, "__fspath__")) {
    s.file = source.is_none()
                 ? sim::DefaultScenarioPath()
                 : py::str(py::module_::import("os").attr("fspath")(source)).cast<std::string>();
    s.scenario = sim::LoadScenario(s.file);
    s.document = ReadDocument(s.file);
    return s;
  }
  core::ThrowUnless(py::isinstance<py::dict>(source),
                    "scenario: expected a file path, a dict or a Scenario, got a " +
                        std::string(py::str(source.get_type().attr("__name__"))));
  s.file = "<dict>";
  s.document = FromPython(source, "scenario");
  s.scenario = sim::ParseScenario(s.document, s.file);
  return s;
}

void BindScenario(py::module_& m) {
  py::class_<PyScenario>(m, "Scenario",
                         "A validated scenario (bin, workpieces, drop, physics, sensor, gripper, "
                         "planner, depth camera, trials).")
      .def_readonly("file", &PyScenario::file, "The file it came from, or '<dict>'.")
      .def_property_readonly(
          "document", [](const PyScenario& s) { return ToPython(s.document); },
          "The JSON document as given (a dict).")
      .def_property_readonly("part_count", [](const PyScenario& s) { return s.scenario.PartCount(); })
      .def(
          "to_dict", [](const PyScenario& s) { return ToPython(sim::ScenarioToJson(s.scenario)); },
          "Every field with its defaults filled in (what a run records).")
      .def("__repr__", [](const PyScenario& s) {
        return "<binpick.Scenario " + s.file + ", " + std::to_string(s.scenario.PartCount()) +
               " parts>";
      });
  m.def(
      "load_scenario", [](py::object source) { return ToScenario(source); }, py::arg("source") = py::none(),
      "Loads and validates a scenario: a file path, a dict, or None for scenarios/paper.json.\n"
      "Raises binpick.InputError (a ValueError) naming the file, the JSON path and the value.");
  m.def("default_scenario_path", &sim::DefaultScenarioPath, "The path of scenarios/paper.json.");
}

}  // namespace binpick::python
