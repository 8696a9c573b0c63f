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
           planner_timeout=30.0, resume=False, progress=False):
    """Runs ``binpick trials`` and returns the summary (a dict); files go to ``out``.

    scenario: a path, a dict or a Scenario (None: scenarios/paper.json). trials, seed:
    default to the scenario's trials.count / trials.seed. criteria: a list or "A,B"
    (default the scenario's planner.criterion). planners: grasp source names
    ("dense-antipodal", "exec:COMMAND") added after the criteria, as --planner.

    planner: a Python function called once per pick with the request the exec protocol
    sends (a dict: protocol, seed, files=None, camera, gripper, bin, world_frame; plus
    depth, an H x W float32 array as depth.png holds it, and points, N x 3) that returns
    the same reply ({"grasps": [{"position", "approach", "closing", "opening", "score"}]}
    or {"error": "..."}). It picks, as criterion ``planner_name``, from the same piles
    as the criteria. A raise or a malformed reply is the outcome ``planner_error``.
    With threads > 1 it is called from several threads (one at a time: the GIL).
    """
    return _run_trials(scenario, os.fspath(out), trials, seed, threads, criteria, planners,
                       planner, planner_name, planner_timeout, resume, progress)


def read_run(folder):
    """The records (trials.jsonl, a list of dicts) and summary (summary.json) of a run."""
    folder = os.fspath(folder)
    with open(os.path.join(folder, "trials.jsonl")) as f:
        records = [json.loads(line) for line in f if line.strip()]
    with open(os.path.join(folder, "summary.json")) as f:
        summary = json.load(f)
    return records, summary


from .env import PickEnv  # noqa: E402  (needs the names above)
