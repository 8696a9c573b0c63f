"""binpick.trials() with the options of `binpick trials` (--set sweeps, --clear,
--evaluate-all, --snapshots/--replay, --shard): the same files as the command line."""
import json
import subprocess

import pytest

import binpick
from conftest import CLI, TINY, assert_same_run_folders, run_cli


def run_both(tmp_path, cli_args, **kwargs):
    run_cli("trials", "--scenario", TINY, "--trials", "2", "--seed", "11", "--threads", "1",
            "--out", str(tmp_path / "cli"), *cli_args)
    result = binpick.trials(TINY, tmp_path / "py", trials=2, seed=11, threads=1, **kwargs)
    return result, assert_same_run_folders(tmp_path / "cli", tmp_path / "py")


def test_sweep_writes_the_cli_folders_and_returns_points(tmp_path):
    result, files = run_both(tmp_path, ["--set", "gripper.grip_force=20,40"],
                             set={"gripper.grip_force": [20, 40]})
    assert "sweep.json" in files and "001_gripper.grip_force=40/trials.jsonl" in files
    assert [point for point, _ in result] == [
        {"folder": "000_gripper.grip_force=20", "set": {"gripper.grip_force": 20}},
        {"folder": "001_gripper.grip_force=40", "set": {"gripper.grip_force": 40}}]
    _, summary = binpick.read_run(tmp_path / "py" / "001_gripper.grip_force=40")
    assert result[1][1]["criteria"]["paper"]["trials"] == 2
    assert result[1][1]["criteria"]["paper"]["outcomes"] == summary["criteria"]["paper"]["outcomes"]


def test_one_value_is_no_sweep(tmp_path):
    result, files = run_both(tmp_path, ["--set", "gripper.grip_force=30"],
                             set={"gripper.grip_force": 30})
    assert isinstance(result, dict) and "sweep.json" not in files
    assert result["criteria"]["paper"]["trials"] == 2


@pytest.mark.parametrize("cli_args, kwargs, expected", [
    (["--clear=2"], {"clear": 2}, "trials.jsonl"),
    (["--clear"], {"clear": True}, "trials.jsonl"),
    (["--evaluate-all", "2"], {"evaluate_all": 2}, "rank.json"),
    (["--snapshots", "1", "--replay"], {"snapshots": 1, "replay": True},
     "snapshots/trial_000000/replay.html"),
    (["--shard", "1/2"], {"shard": "1/2"}, "trials.jsonl"),
])
def test_options_write_the_cli_files(tmp_path, cli_args, kwargs, expected):
    _, files = run_both(tmp_path, cli_args, **kwargs)
    assert expected in files
    records, _ = binpick.read_run(tmp_path / "py")
    if "clear" in kwargs:
        assert all(r["details"]["clear"]["k"] == (2 if kwargs["clear"] is not True else 5)
                   for r in records)
    if "shard" in kwargs:
        assert [r["index"] for r in records] == [1]


@pytest.mark.parametrize("kwargs, message", [
    ({"clear": -1}, "clear: expected None or K >= 1, got -1"),
    ({"clear": "x"}, "clear: expected an integer"),
    ({"evaluate_all": 0}, "evaluate_all: expected None or K >= 1, got 0"),
    ({"snapshots": -2}, "snapshots: expected K >= 0, got -2"),
    ({"shard": "3/2"}, "shard: expected I/K .* got '3/2'"),
    ({"shard": 3}, "shard: expected None or \"I/K\", got 3"),
    ({"set": {"gripper.grip_force": []}}, r"set\[gripper.grip_force\]: expected at least one"),
    ({"set": ["gripper.grip_force"]}, "set: expected a dict"),
    ({"set": {"bin.height[2]": [1, 2]}}, r"bin.height\[2\]"),
    ({"replay": True}, "--replay: replays go with the snapshots"),
    ({"clear": 2, "evaluate_all": 2}, "different experiments"),
    ({"threads": -1}, "threads: expected >= 0.* got -1"),
])
def test_bad_option_values_raise_before_any_file(tmp_path, kwargs, message):
    with pytest.raises(ValueError, match=message):
        binpick.trials(TINY, tmp_path / "run", trials=1, **kwargs)
    assert not (tmp_path / "run").exists()


def cli_error(*args):
    done = subprocess.run([CLI, *args], capture_output=True, text=True)
    assert done.returncode == 2
    return done.stderr.strip()


@pytest.mark.parametrize("cli_option, kwargs", [
    (["--evaluate-all", "2"], {"evaluate_all": 2}),
    (["--clear=3"], {"clear": 3}),
])
def test_python_planner_is_refused_as_an_exec_planner(tmp_path, cli_option, kwargs):
    cli = cli_error("trials", "--scenario", TINY, "--trials", "1", "--planner", "exec:true",
                    "--out", str(tmp_path / "cli"), *cli_option)
    with pytest.raises(binpick.InputError) as raised:
        binpick.trials(TINY, tmp_path / "py", trials=1, planner=lambda request: {},
                       planner_name="mine", **kwargs)
    assert cli == "binpick: error: " + str(raised.value).replace("'mine'", "'exec:true'")
    assert not (tmp_path / "cli").exists() and not (tmp_path / "py").exists()


def good_planner(request):
    return {"grasps": [{"position": [0.01, -0.02, 0.015], "approach": [0, 0, -1],
                        "closing": [0, 1, 0], "opening": 0.04, "score": 0.9}]}


def test_python_planner_in_a_sweep_with_snapshots(tmp_path):
    result = binpick.trials(TINY, tmp_path / "run", trials=1, seed=11, criteria="paper",
                            planner=good_planner, planner_name="numpy", snapshots=1,
                            set={"gripper.grip_force": [30, 50]})
    assert len(result) == 2
    for point, summary in result:
        assert list(summary["criteria"]) == ["paper", "numpy"]
        folder = tmp_path / "run" / point["folder"]
        records, _ = binpick.read_run(folder)
        index = json.loads((folder / "snapshots" / "index.json").read_text())
        # The replay ran the Python planner again, and it picked as in the record.
        shot = index["trials"][0]
        assert shot["replay_matches_record"] is True
        assert shot["outcomes"]["numpy"] == records[1]["outcome"]
        assert records[1]["outcome"] not in ("planner_error", "error")
