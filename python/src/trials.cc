// `binpick trials` as a function (the command's own eval::PrepareTrials, RunSweep and
// FinishTrialsPoint), optionally with a Python planner among the criteria.
#include "bindings.h"
#include "core/errors.h"
#include "eval/run/trials_request.h"
#include "sim/pick/clearing_run.h"

namespace binpick::python {
namespace {

struct TrialsArgs {
  py::object scenario, trials, seed, threads, criteria, planners, planner, sets, clear,
      evaluate_all, shard;
  std::string out, planner_name;
  double planner_timeout = 30.0;
  std::int64_t snapshots = 0;
  bool resume = false, progress = false, replay = false;
};

std::string TypeName(py::handle h) { return py::str(h.get_type().attr("__name__")); }

// An integer argument (bool refused: True is not a count).
std::int64_t IntArg(py::handle h, const std::string& name) {
  core::ThrowUnless(py::isinstance<py::int_>(h) && !py::isinstance<py::bool_>(h),
                    name + ": expected an integer, got " + std::string(py::repr(h)));
  return h.cast<std::int64_t>();
}

// clear=None|False (off), True (the command line's default K) or K >= 1;
// evaluate_all=None or K >= 1.
int ModeArg(py::handle h, const std::string& name, int if_true) {
  if (h.is_none() || (py::isinstance<py::bool_>(h) && !h.cast<bool>())) return 0;
  if (if_true > 0 && py::isinstance<py::bool_>(h)) return if_true;
  const std::int64_t k = IntArg(h, name);
  core::ThrowUnless(k >= 1 && k <= 1000000,
                    name + ": expected None or K >= 1, got " + std::to_string(k));
  return static_cast<int>(k);
}

// set={"PATH": [V1, V2, ...] or V}: several values sweep PATH (as --set PATH=V1,V2).
std::vector<eval::SetOption> SetsArg(py::handle sets) {
  std::vector<eval::SetOption> out;
  if (sets.is_none()) return out;
  core::ThrowUnless(py::isinstance<py::dict>(sets),
                    "set: expected a dict {\"PATH\": [values]}, got a " + TypeName(sets));
  for (const auto& item : sets.cast<py::dict>()) {
    core::ThrowUnless(py::isinstance<py::str>(item.first),
                      "set: expected PATH strings as keys, got " + std::string(py::repr(item.first)));
    eval::SetOption option;
    option.path = item.first.cast<std::string>();
    core::ThrowUnless(!option.path.empty(), "set: expected a PATH, got ''");
    const std::string where = "set[" + option.path + "]";
    if (py::isinstance<py::list>(item.second) || py::isinstance<py::tuple>(item.second)) {
      for (const auto& v : item.second) option.values.push_back(FromPython(v, where));
    } else {
      option.values.push_back(FromPython(item.second, where));
    }
    core::ThrowUnless(!option.values.empty(), where + ": expected at least one value, got []");
    out.push_back(std::move(option));
  }
  return out;
}

std::string CriteriaArg(py::handle criteria) {
  if (criteria.is_none()) return "";
  if (py::isinstance<py::str>(criteria)) return criteria.cast<std::string>();
  std::string joined;
  for (const std::string& c : criteria.cast<std::vector<std::string>>()) {
    core::ThrowUnless(!c.empty() && c.find(',') == std::string::npos,
                      "criteria: expected criterion names, got '" + c + "'");
    joined += (joined.empty() ? "" : ",") + c;
  }
  core::ThrowUnless(!joined.empty(), "criteria: expected at least one name, got []");
  return joined;
}

eval::TrialsRequest RequestFromArgs(const TrialsArgs& a) {
  eval::TrialsRequest r;
  r.out = a.out;
  if (!a.trials.is_none()) r.trials = IntArg(a.trials, "trials");
  if (!a.seed.is_none()) r.seed = a.seed.cast<std::uint64_t>();
  if (!a.threads.is_none()) {
    const std::int64_t threads = IntArg(a.threads, "threads");
    core::ThrowUnless(threads >= 0 && threads <= 4096,
                      "threads: expected >= 0 (0: one per hardware thread), got " +
                          std::to_string(threads));
    r.threads = static_cast<int>(threads);
  }
  core::ThrowUnless(!r.trials || *r.trials >= 0,
                    "trials: expected >= 0, got " + std::to_string(r.trials.value_or(0)));
  r.criteria = CriteriaArg(a.criteria);
  if (!a.planners.is_none()) r.planners = a.planners.cast<std::vector<std::string>>();
  r.planner_timeout_s = a.planner_timeout;
  core::ThrowUnless(a.planner_timeout > 0.0, "planner_timeout: expected seconds > 0, got " +
                                                 std::string(py::repr(py::float_(a.planner_timeout))));
  if (!a.shard.is_none()) {
    core::ThrowUnless(py::isinstance<py::str>(a.shard),
                      "shard: expected None or \"I/K\", got " + std::string(py::repr(a.shard)));
    r.shard = a.shard.cast<std::string>();
  }
  r.resume = a.resume;
  r.sets = SetsArg(a.sets);
  r.clear = ModeArg(a.clear, "clear", sim::kDefaultClearFailures);
  r.evaluate_all = ModeArg(a.evaluate_all, "evaluate_all", 0);
  core::ThrowUnless(a.snapshots >= 0, "snapshots: expected K >= 0, got " + std::to_string(a.snapshots));
  r.snapshots = a.snapshots;
  r.replay = a.replay;
  return r;
}

// A sweep point for Python: {"folder": ..., "set": {PATH: value}}.
py::dict PointToPython(const eval::SweepPoint& point) {
  py::dict values;
  for (const std::string& a : point.assignments) {
    const size_t eq = a.find('=');
    values[py::str(a.substr(0, eq))] = ToPython(nlohmann::json::parse(a.substr(eq + 1)));
  }
  py::dict d;
  d["folder"] = point.folder;
  d["set"] = values;
  return d;
}

py::object RunTrials(const TrialsArgs& a) {
  const PyScenario s = ToScenario(a.scenario);
  eval::TrialsRequest request = RequestFromArgs(a);
  const py::handle planner = a.planner;  // borrowed: `a` keeps it alive during the run
  if (!planner.is_none()) {
    core::ThrowUnless(PyCallable_Check(planner.ptr()) != 0,
                      "planner: expected a callable, got a " + TypeName(planner));
    core::ThrowUnless(!a.planner_name.empty(), "planner_name: expected a name, got ''");
    request.in_process_sources = {a.planner_name};
    request.in_process_option = "planner_name";
    const std::string name = a.planner_name;
    request.setup = [name, &planner](sim::PickTrial& trial) {
      trial.AddGraspSource(MakePythonPlanner(name, &planner, trial.scene().scenario()));
    };
  }
  eval::PreparedTrials run = eval::PrepareTrials(request, s.document, s.file);
  run.options.progress = a.progress ? stderr : nullptr;
  std::vector<eval::RunResult> results;
  {
    py::gil_scoped_release release;
    results = eval::RunSweep(run.options, run.points, run.factory);
    for (const eval::SweepPoint& point : run.points) {
      eval::FinishTrialsPoint(request, run.options, eval::PointFolder(run.options.out_dir, point));
    }
  }
  if (run.points.size() == 1) return ToPython(results.at(0).summary);
  py::list sweep;
  for (size_t k = 0; k < results.size(); ++k) {
    sweep.append(py::make_tuple(PointToPython(run.points[k]), ToPython(results[k].summary)));
  }
  return std::move(sweep);
}

}  // namespace

void BindTrials(py::module_& m) {
  m.def(
      "_run_trials",
      [](py::kwargs kw) {
        TrialsArgs a;
        a.scenario = kw["scenario"];
        a.out = kw["out"].cast<std::string>();
        a.trials = kw["trials"];
        a.seed = kw["seed"];
        a.threads = kw["threads"];
        a.criteria = kw["criteria"];
        a.planners = kw["planners"];
        a.planner = kw["planner"];
        a.planner_name = kw["planner_name"].cast<std::string>();
        a.planner_timeout = kw["planner_timeout"].cast<double>();
        a.resume = kw["resume"].cast<bool>();
        a.progress = kw["progress"].cast<bool>();
        a.sets = kw["set"];
        a.clear = kw["clear"];
        a.evaluate_all = kw["evaluate_all"];
        a.snapshots = IntArg(kw["snapshots"], "snapshots");
        a.replay = kw["replay"].cast<bool>();
        a.shard = kw["shard"];
        return RunTrials(a);
      },
      "binpick.trials() without its defaults (see there).");
}

}  // namespace binpick::python
