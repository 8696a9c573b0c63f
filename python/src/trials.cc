// `binpick trials` as a function, optionally with a Python planner among the criteria.
#include <thread>

#include "bindings.h"
#include "core/errors.h"
#include "eval/run/pick_trial_worker.h"
#include "eval/run/trial_runner.h"

namespace binpick::python {
namespace {

// A PickTrialWorker with a Python planner added as a grasp source.
class PlannerTrialWorker : public eval::TrialWorker {
 public:
  PlannerTrialWorker(const sim::Scenario& scenario, double timeout_s, const std::string& name,
                     const py::handle* planner)
      : trial_(scenario) {
    trial_.set_planner_timeout(timeout_s);
    trial_.AddGraspSource(MakePythonPlanner(name, planner, scenario));
  }
  std::vector<eval::TrialRecord> Run(const eval::TrialContext& context) override {
    std::vector<eval::TrialRecord> records;
    for (const sim::PickTrialResult& r : trial_.Run(context.seed, context.index, *context.criteria)) {
      records.push_back(eval::PickTrialResultToRecord(r));
    }
    return records;
  }

 private:
  sim::PickTrial trial_;
};

struct TrialsArgs {
  py::object scenario, trials, seed, criteria, planners, planner;
  std::string out, planner_name;
  int threads = 1;
  double planner_timeout = 30.0;
  bool resume = false, progress = false;
};

py::object RunTrials(const TrialsArgs& a) {
  const PyScenario s = ToScenario(a.scenario);
  const nlohmann::json& doc = s.document;
  eval::RunOptions options;
  options.out_dir = a.out;
  options.scenario_file = s.file;
  options.trials = a.trials.is_none() ? s.scenario.trials.count : a.trials.cast<std::int64_t>();
  options.seed = a.seed.is_none() ? s.scenario.trials.seed : a.seed.cast<std::uint64_t>();
  options.threads = a.threads == 0 ? static_cast<int>(std::max(1u, std::thread::hardware_concurrency()))
                                   : a.threads;
  if (a.criteria.is_none()) {
    options.criteria = {s.scenario.planner.criterion};
  } else if (py::isinstance<py::str>(a.criteria)) {
    options.criteria = eval::ParseCriteriaList(a.criteria.cast<std::string>());
  } else {
    options.criteria = a.criteria.cast<std::vector<std::string>>();
  }
  if (!a.planners.is_none()) {
    for (const std::string& p : a.planners.cast<std::vector<std::string>>()) {
      core::ThrowUnless(sim::IsGraspSourceName(p),
                        "planners: expected dense-antipodal or exec:COMMAND, got '" + p + "'");
      options.criteria.push_back(p);
    }
  }
  eval::CheckCriteriaExist(options.criteria);
  const bool python = !a.planner.is_none();
  if (python) {
    core::ThrowUnless(PyCallable_Check(a.planner.ptr()) != 0, "planner: expected a callable");
    core::ThrowUnless(!a.planner_name.empty(), "planner_name: expected a name");
    options.criteria.push_back(a.planner_name);
  }
  for (size_t i = 0; i < options.criteria.size(); ++i) {
    for (size_t j = 0; j < i; ++j) {
      core::ThrowUnless(options.criteria[i] != options.criteria[j],
                        "criteria: '" + options.criteria[i] + "' given twice");
    }
  }
  core::ThrowUnless(options.trials >= 0, "trials: expected >= 0, got " + std::to_string(options.trials));
  core::ThrowUnless(options.threads >= 1, "threads: expected >= 0, got " + std::to_string(a.threads));
  core::ThrowUnless(a.planner_timeout > 0.0, "planner_timeout: expected seconds > 0");
  options.resume = a.resume;
  options.mujoco_version = eval::MujocoVersion();
  options.progress = a.progress ? stderr : nullptr;

  const py::handle planner = a.planner;  // borrowed: `a` keeps it alive during the run
  const std::string file = s.file, name = a.planner_name;
  const double timeout = a.planner_timeout;
  const eval::TrialWorkerFactory factory =
      python ? eval::TrialWorkerFactory([file, timeout, name, &planner](const nlohmann::json& j, int) {
        return std::unique_ptr<eval::TrialWorker>(std::make_unique<PlannerTrialWorker>(
            eval::ScenarioFromJson(j, file), timeout, name, &planner));
      })
             : eval::PickTrialWorkers(file, timeout);
  std::vector<eval::RunResult> results;
  {
    py::gil_scoped_release release;
    results = eval::RunSweep(options, eval::SweepPoints(doc, {}), factory);
  }
  return ToPython(results.at(0).summary);
}

}  // namespace

void BindTrials(py::module_& m) {
  m.def(
      "_run_trials",
      [](py::object scenario, const std::string& out, py::object trials, py::object seed,
         int threads, py::object criteria, py::object planners, py::object planner,
         const std::string& planner_name, double planner_timeout, bool resume, bool progress) {
        TrialsArgs a{scenario, trials, seed, criteria, planners, planner, out, planner_name,
                     threads, planner_timeout, resume, progress};
        return RunTrials(a);
      },
      py::arg("scenario"), py::arg("out"), py::arg("trials"), py::arg("seed"), py::arg("threads"),
      py::arg("criteria"), py::arg("planners"), py::arg("planner"), py::arg("planner_name"),
      py::arg("planner_timeout"), py::arg("resume"), py::arg("progress"),
      "binpick.trials() without its defaults (see there).");
}

}  // namespace binpick::python
