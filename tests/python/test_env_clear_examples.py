"""PickEnv's bin-clearing episodes, and the examples of examples/python/ run."""
import subprocess
import sys

import numpy as np
import pytest

import binpick
from conftest import SOURCE, TINY


def highest_point_grasp(obs, inner_size):
    """A deterministic policy: grasp at the highest return inside the bin's walls."""
    depth, k, pose = obs["depth"], obs["intrinsics"], obs["camera_pose"]
    v, u = np.nonzero(depth > 0)
    z = depth[v, u].astype(float)
    cam = np.stack([(u - k["cx"]) / k["fx"] * z, (v - k["cy"]) / k["fy"] * z, z], axis=1)
    world = cam @ pose[:3, :3].T + pose[:3, 3]
    half = np.array(inner_size) / 2 - 0.01
    world = world[(np.abs(world[:, 0]) < half[0]) & (np.abs(world[:, 1]) < half[1])]
    x, y, top = world[np.argmax(world[:, 2])]
    return (x, y, top - 0.01, 0.3, 0.05)


def clearing_episode(env, seed):
    obs, info = env.reset(seed=seed)
    inner_size = info["bin"]["inner_size"]
    steps = [info["parts_in_bin"]]
    done = False
    while not done:
        obs, reward, terminated, truncated, info = env.step(highest_point_grasp(obs, inner_size))
        steps.append((reward, terminated, truncated, info["outcome"], info["parts_in_bin"],
                      info["points"], info["slip_mm"]))
        done = terminated or truncated
    return steps


@pytest.mark.parametrize("seed", [5, 7])  # 5 empties the bin, 7 ends after 2 failures
def test_clearing_episode_is_deterministic_and_ends_by_its_rules(seed):
    env = binpick.PickEnv(TINY, mode="clear", max_failures=2, max_steps=3)
    first = clearing_episode(env, seed=seed)
    assert clearing_episode(env, seed=seed) == first
    parts, picks = first[0], first[1:]
    assert parts == 2 and 1 <= len(picks) <= 3 and picks[0][0] == 1.0
    left, failures = parts, 0
    for k, (reward, terminated, truncated, outcome, in_bin, _, _) in enumerate(picks):
        assert reward == (1.0 if outcome == "success" else 0.0)
        assert in_bin <= left and (reward == 0.0 or in_bin < left)
        failures = 0 if reward else failures + 1
        last = k == len(picks) - 1
        # Only the last step ends the episode: emptied, 2 failures, or truncated at 3.
        assert terminated == (last and (in_bin == 0 or failures >= 2 or
                                        outcome == "physics_failure"))
        assert truncated == (last and not terminated and len(picks) == 3)
        left = in_bin


def run_example(name, *args):
    done = subprocess.run([sys.executable, str(SOURCE / "examples" / "python" / name), *args],
                          capture_output=True, text=True, timeout=600)
    assert done.returncode == 0, done.stderr
    return done.stdout


def test_random_agent_example_runs():
    out = run_example("random_agent.py", "--scenario", TINY, "--episodes", "2")
    assert out.strip()


def test_numpy_planner_example_compares_paired_trials(tmp_path):
    out = run_example("numpy_planner.py", "--scenario", TINY, "--trials", "2", "--threads", "1",
                      "--out", str(tmp_path / "run"))
    assert "paired: both" in out and "numpy-top-surface" in out
    records, _ = binpick.read_run(tmp_path / "run")
    assert [r["criterion"] for r in records] == ["paper", "numpy-top-surface"] * 2
