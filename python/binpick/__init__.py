"""binpick from Python: the C++ simulation testbed for robotic bin picking.

Scenarios, settled piles and their ground truth, the laser range sensor, break-point
following, the paper's grasp planner, the depth camera, picks, Monte-Carlo trials and
snapshots, with numpy arrays in and out; and ``PickEnv``, a Gymnasium-style environment.
See docs/python.md.
"""
import json
import os

from ._binpick import (Cell, InputError, Laser, Pile, Scenario, criteria,
                       default_scenario_path, find_grasps, load_scenario)
from ._binpick import _run_trials

__all__ = ["Cell", "InputError", "Laser", "Pile", "Scenario", "PickEnv", "criteria",
           "default_scenario_path", "find_grasps", "load_scenario", "read_run", "trials"]


def trials(scenario=None, out="binpick-trials", *, trials=None, seed=None, threads=1,
           criteria=None, planners=None, planner=None, planner_name="python",
           planner_timeout=30.0, resume=False, progress=False, set=None, clear=None,
           evaluate_all=None, snapshots=0, replay=False, shard=None):
    """Runs ``binpick trials`` (the command's own code) and writes its files to ``out``.

    scenario: a path, a dict or a Scenario (None: scenarios/paper.json). trials, seed:
    default to the scenario's trials.count / trials.seed; threads: None for the
    scenario's trials.threads, 0 for one per hardware thread. criteria: a list or "A,B"
    (default the scenario's planner.criterion). planners: grasp source names
    ("dense-antipodal", "exec:COMMAND") added after the criteria, as --planner.

    The other options of the command, by keyword:
      set={"PATH": [V1, V2, ...]}: --set PATH=V1,V2 (a value that is not a list or a tuple
        is one value; several PATHs sweep their product, the first slowest);
      clear=K: --clear=K (True: the command's default K, None: off);
      evaluate_all=K: --evaluate-all K (None: off; writes rank.json);
      snapshots=K, replay=True: --snapshots K, --replay;
      shard="I/K": --shard I/K; resume=True: --resume.

    Returns the run's summary (the dict of summary.json); for a sweep (an option of
    ``set`` with several values) a list of (point, summary), one per point in order, where
    point is {"folder": the point's sub-folder of out, "set": {PATH: value}}, as
    sweep.json lists them.

    planner: a Python function called once per pick with the request the exec protocol
    sends (a dict: protocol, seed, files=None, camera, gripper, bin, world_frame; plus
    depth, an H x W float32 array as depth.png holds it, and points, N x 3) that returns
    the same reply ({"grasps": [{"position", "approach", "closing", "opening", "score"}]}
    or {"error": "..."}). It picks, as criterion ``planner_name``, from the same piles
    as the criteria (in plain trials: clear and evaluate_all refuse it as they refuse an
    exec: planner). A raise or a malformed reply is the outcome ``planner_error``.
    With threads > 1 it is called from several threads (one at a time: the GIL).

    Bad arguments raise InputError (a ValueError) naming the option and the value,
    before any file is written.
    """
    return _run_trials(scenario=scenario, out=os.fspath(out), trials=trials, seed=seed,
                       threads=threads, criteria=criteria, planners=planners, planner=planner,
                       planner_name=planner_name, planner_timeout=planner_timeout,
                       resume=resume, progress=progress, set=set, clear=clear,
                       evaluate_all=evaluate_all, snapshots=snapshots, replay=replay,
                       shard=shard)


def read_run(folder):
    """The records (trials.jsonl, a list of dicts) and summary (summary.json) of a run."""
    folder = os.fspath(folder)
    with open(os.path.join(folder, "trials.jsonl")) as f:
        records = [json.loads(line) for line in f if line.strip()]
    with open(os.path.join(folder, "summary.json")) as f:
        summary = json.load(f)
    return records, summary


from .env import PickEnv  # noqa: E402  (needs the names above)
