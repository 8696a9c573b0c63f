"""Bad inputs raise; the environment is deterministic; Python planners' failures are
planner_error outcomes."""
import numpy as np
import pytest

import binpick
from conftest import TINY


def test_input_error_is_value_error():
    assert issubclass(binpick.InputError, ValueError)


@pytest.mark.parametrize("document, path", [
    ({"bin": {"height": -1}}, "bin.height"),
    ({"workpieces": [{"model": "flange", "density": "heavy"}]}, "workpieces[0].density"),
    ({"no_such_section": 1}, "no_such_section"),
])
def test_bad_scenario_names_the_json_path(document, path):
    with pytest.raises(binpick.InputError, match=path.replace("[", r"\[").replace("]", r"\]")):
        binpick.load_scenario(document)


def test_bad_inputs_raise(tmp_path):
    with pytest.raises(binpick.InputError):
        binpick.load_scenario(str(tmp_path / "missing.json"))
    with pytest.raises(binpick.InputError, match="N x 2"):
        binpick.find_grasps([np.zeros((4, 3))])
    with pytest.raises(binpick.InputError, match="friction"):
        binpick.find_grasps([np.eye(3)[:, :2]], grasper={"friction": -1})
    with pytest.raises(binpick.InputError, match="unknown"):
        binpick.find_grasps([np.eye(3)[:, :2]], criterion="no-such-criterion")
    with pytest.raises(binpick.InputError, match="opening"):
        binpick.Cell(TINY).pick(1, 0, grasp=(0, 0, 0, 0, -1))
    with pytest.raises(binpick.InputError):
        binpick.trials(TINY, tmp_path / "x", trials=1, criteria=["no-such-criterion"])
    assert not (tmp_path / "x").exists()


def test_env_is_deterministic():
    env = binpick.PickEnv(TINY, laser=True)
    results = []
    for _ in range(2):
        obs, info = env.reset(seed=5)
        assert obs["depth"].shape == (480, 640) and info["pile_status"] == "settled"
        points, valid, _ = obs["laser"](np.array([[0.0, 0.0]]))
        top = np.unravel_index(np.argmin(np.where(obs["depth"] > 0, obs["depth"], 9)),
                               obs["depth"].shape)
        obs2, reward, terminated, truncated, info2 = env.step((0.0, 0.0, 0.01, 0.3, 0.03))
        assert terminated and not truncated and reward in (0.0, 1.0)
        assert (reward == 1.0) == (info2["outcome"] == "success")
        results.append((obs["depth"], points, top, reward, info2["outcome"], info2["slip_mm"],
                        info2["points"], obs2["depth"]))
    a, b = results
    assert np.array_equal(a[0], b[0]) and np.array_equal(a[1], b[1], equal_nan=True)
    assert a[2:7] == b[2:7] and np.array_equal(a[7], b[7])


def good_planner(request):
    assert request["protocol"] == "binpick-planner/2"
    assert "binpick-planner/1" in request["reply_protocols"]
    assert request["camera"]["max_incidence_rad"] > 0
    assert request["depth"].dtype == np.float32 and request["depth"].ndim == 2
    assert request["points"].shape[1] == 3
    assert request["files"] is None and "gripper" in request and "camera" in request
    return {"grasps": [{"position": [0.01, -0.02, 0.015], "approach": [0, 0, -2],
                        "closing": [0, 1, 0], "opening": 0.04, "score": 0.9}]}


def raising_planner(request):
    raise RuntimeError("no idea")


def garbage_planner(request):
    return {"grasps": [{"position": [0, 0]}]}


def not_a_dict_planner(request):
    return 42


@pytest.mark.parametrize("planner, good, detail", [
    (good_planner, True, ""),
    (raising_planner, False, "planner raised RuntimeError: no idea"),
    (garbage_planner, False, "grasps[0].position"),
    (not_a_dict_planner, False, "expected a dict"),
])
def test_python_planner_in_trials(tmp_path, planner, good, detail):
    binpick.trials(TINY, tmp_path / "run", trials=1, seed=11, criteria="paper",
                   planner=planner, planner_name="numpy")
    records, _ = binpick.read_run(tmp_path / "run")
    assert [r["criterion"] for r in records] == ["paper", "numpy"]
    mine = records[1]
    if good:
        assert mine["outcome"] not in ("planner_error", "error"), mine
        assert mine["details"]["grasps_found"] == 1
    else:
        assert mine["outcome"] == "planner_error"
        assert detail in mine["details"]["detail"]
