"""The Python API gives what the command line gives for the same inputs and seeds."""
import json

import numpy as np
import pytest

import binpick
from conftest import SOURCE, TINY, cli_json, run_cli, strip_wall_clock


@pytest.mark.parametrize("name", ["rectangle", "l_bracket", "ring", "gear"])
def test_find_grasps_equals_cli(name):
    path = str(SOURCE / "examples" / "silhouettes" / f"{name}.json")
    expected = cli_json("grasps", "--silhouette", path, "--criterion", "paper")["grasps"]
    with open(path) as f:
        document = json.load(f)
    polygons = [{"points": np.array(c["points"]), "closed": c.get("closed", True)}
                for c in document["contours"]]
    grasps = binpick.find_grasps(polygons, criterion="paper")
    assert len(grasps) == len(expected) > 0
    assert grasps == expected


def test_find_grasps_grasper_and_top():
    square = np.array([[0, 0], [0.04, 0], [0.04, 0.04], [0, 0.04]])
    wide = binpick.find_grasps([square], grasper={"max_opening": 0.12})
    narrow = binpick.find_grasps([square], grasper={"max_opening": 0.03})
    assert len(wide) > 0 and narrow == []
    assert len(binpick.find_grasps([square], top=1)) == 1


def test_find_grasps_finger_rule():
    # A 4 cm square, 3 cm jaws: the paper's rule keeps the jaw on the edge (|delta - d| <=
    # 5 mm); min_jaw_overlap M lets it overhang to an overlap of M (as --min-jaw-overlap).
    square = np.array([[0, 0], [0.04, 0], [0.04, 0.04], [0, 0.04]])
    for grasper, width in [(None, 0.01), ({"min_jaw_overlap": 0.01}, 0.05)]:
        grasps = binpick.find_grasps([square], grasper=grasper)
        assert len(grasps) == 2
        for g in grasps:
            assert g["delta_range"][1] - g["delta_range"][0] == pytest.approx(width, abs=1e-12)
    with pytest.raises(binpick.InputError, match="min_jaw_overlap"):
        binpick.find_grasps([square], grasper={"min_jaw_overlap": -1})


def test_pile_truth_and_silhouette_equal_cli(tiny_cell):
    cli = cli_json("silhouette", "--scenario", TINY, "--seed", "11", "--index", "1")
    pile = tiny_cell.settle(seed=11, index=1)
    assert pile.status == cli["pile_status"] == "settled"
    truth = pile.truth
    assert truth["topmost"] == cli["truth"]["topmost_part"]
    assert truth["topmost_model"] == cli["truth"]["topmost_model"]
    assert truth["positions"].shape == (2, 3) and truth["quaternions"].shape == (2, 4)
    assert np.allclose(np.linalg.norm(truth["quaternions"], axis=1), 1.0)
    assert len(truth["topmost_outline"]) >= 1
    s = pile.silhouette()
    assert s["status"] == cli["status"]
    assert s["points"] == cli["points"]
    assert len(s["contours"]) == len(cli["contours"])
    for mine, theirs in zip(s["contours"], cli["contours"]):
        assert mine["closed"] == theirs["closed"]
        assert np.array_equal(mine["points"], np.array(theirs["points"]).reshape(-1, 2))


def test_pick_record_equals_cli(tiny_cell):
    cli = cli_json("pick", "--scenario", TINY, "--seed", "11", "--index", "0")
    record = tiny_cell.pick(11, 0)
    assert strip_wall_clock(record) == strip_wall_clock(cli)
    assert record["outcome"] in ("success", "missed", "no_grasp", "dropped_lift",
                                 "dropped_transport", "approach_collision", "no_workpiece",
                                 "unstable_placement", "physics_failure", "collision")


def test_trials_records_equal_cli(tmp_path):
    run_cli("trials", "--scenario", TINY, "--trials", "2", "--seed", "11", "--threads", "1",
            "--criteria", "paper", "--out", str(tmp_path / "cli"))
    summary = binpick.trials(TINY, tmp_path / "py", trials=2, seed=11, threads=2,
                             criteria=["paper"])
    cli_records, cli_summary = binpick.read_run(tmp_path / "cli")
    records, read_summary = binpick.read_run(tmp_path / "py")
    assert len(records) == 2
    assert strip_wall_clock(records) == strip_wall_clock(cli_records)
    assert summary["criteria"]["paper"]["trials"] == 2
    for key in ("trials", "successes", "success_rate", "wilson95", "outcomes"):
        assert read_summary["criteria"]["paper"][key] == cli_summary["criteria"]["paper"][key]


def test_laser_many_equals_one_at_a_time(tiny_cell):
    pile = tiny_cell.settle(seed=11, index=0)
    targets = np.array([[0.0, 0.0], [0.02, -0.01], [5.0, 5.0], [0.05, 0.05]])
    points, valid, times = pile.laser(seed=7).measure(targets)
    assert points.shape == (4, 3) and valid.dtype == bool and times.shape == (4,)
    assert not valid[2] and np.isnan(points[2]).all()  # far outside the mirrors' field
    assert valid[0] and valid[1]
    one = pile.laser(seed=7)
    for i, (x, y) in enumerate(targets):
        p = one.measure_one(x, y)
        assert (p is None) == (not valid[i])
        if p is not None:
            assert np.array_equal(np.array(p), points[i])
    assert one.stats["points"] == 4
    xyz = np.hstack([targets, np.ones((4, 1))])
    again, _, _ = pile.laser(seed=7).measure(xyz)  # N x 3 in: z ignored
    assert np.array_equal(again, points, equal_nan=True)


def test_depth_capture(tiny_cell):
    pile = tiny_cell.settle(seed=11, index=0)
    frame = pile.capture()
    depth = frame["depth"]
    k = frame["intrinsics"]
    assert depth.dtype == np.float32 and depth.shape == (k["height"], k["width"])
    assert frame["camera_pose"].shape == (4, 4)
    assert frame["points"].shape == (np.count_nonzero(depth), 3)
    assert np.array_equal(pile.capture()["depth"], depth)  # same stream, same frame
    assert not np.array_equal(pile.capture(seed=99)["depth"], depth)


def test_render(tiny_cell):
    image = tiny_cell.settle(seed=11, index=0).render(64, 48, view="top")
    assert image.shape == (48, 64, 3) and image.dtype == np.uint8
    assert image.std() > 0  # not a blank picture


def test_execute_given_grasp(tiny_cell):
    record = tiny_cell.pick(11, 0, grasp=(0.0, 0.0, 0.01, 0.0, 0.03))
    assert record["criterion"] == "grasp"
    assert record["outcome"] != "planner_error"
    assert record["points"] == 640 * 480
