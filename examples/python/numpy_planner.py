#!/usr/bin/env python3
"""A grasp planner written in numpy, compared with the paper's planner on paired trials.

The planner is examples/planners/top_surface.py's method on the request's numpy arrays:
the returns within 1 cm of the highest point (and 5 cm around it), their principal axes
in the horizontal plane, a grasp across the narrow axis, then one across the long axis.
binpick.trials() calls it in process once per pick with the exec protocol's request; the
paper's criterion picks from the same piles (paired). Run from the repository root:

    PYTHONPATH=build/python /usr/bin/python3 examples/python/numpy_planner.py --trials 40
"""
import argparse
import math

import numpy as np

import binpick


def top_surface_planner(request):
    gripper, bin_ = request["gripper"], request["bin"]
    half = np.array(bin_["inner_size"]) / 2 - 0.01
    p = request["points"]
    p = p[(np.abs(p[:, 0]) < half[0]) & (np.abs(p[:, 1]) < half[1])
          & (p[:, 2] > bin_["floor_z"] + 0.003)]
    if len(p) == 0:
        return {"grasps": []}
    top = p[np.argmax(p[:, 2])]
    patch = p[(p[:, 2] > top[2] - 0.01) & (np.hypot(*(p[:, :2] - top[:2]).T) < 0.05)]
    centre = patch[:, :2].mean(axis=0)
    d = patch[:, :2] - centre
    major = 0.5 * math.atan2(2 * (d[:, 0] @ d[:, 1]), d[:, 0] @ d[:, 0] - d[:, 1] @ d[:, 1])
    grasps = []
    for angle, score in ((major + math.pi / 2, 1.0), (major, 0.5)):
        axis = np.array([math.cos(angle), math.sin(angle)])
        along = d @ axis
        width = float(along.max() - along.min())
        if width + 2 * gripper["min_opening_clearance"] > gripper["max_opening"]:
            continue
        mid = centre + 0.5 * (along.max() + along.min()) * axis
        grasps.append({"position": [mid[0], mid[1], top[2] - gripper["insertion_depth"]],
                       "approach": [0.0, 0.0, -1.0], "closing": [axis[0], axis[1], 0.0],
                       "opening": width, "score": score})
    return {"grasps": grasps}


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--scenario", default=None, help="scenario file (default paper.json)")
    parser.add_argument("--trials", type=int, default=40)
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--threads", type=int, default=2)
    parser.add_argument("--out", default="build/numpy-planner-run")
    args = parser.parse_args()
    summary = binpick.trials(args.scenario, args.out, trials=args.trials, seed=args.seed,
                             threads=args.threads, criteria=["paper"],
                             planner=top_surface_planner, planner_name="numpy-top-surface")
    records, _ = binpick.read_run(args.out)
    by = {}
    for r in records:
        by.setdefault(r["index"], {})[r["criterion"]] = r["outcome"] == "success"
    both = sum(1 for t in by.values() if t["paper"] and t["numpy-top-surface"])
    only_paper = sum(1 for t in by.values() if t["paper"] and not t["numpy-top-surface"])
    only_numpy = sum(1 for t in by.values() if not t["paper"] and t["numpy-top-surface"])
    for name, c in summary["criteria"].items():
        lo, hi = c["wilson95"]
        print(f"{name:<20} {c['successes']:>3}/{c['trials']:<3} {100 * c['success_rate']:5.1f}% "
              f"[{100 * lo:.1f}, {100 * hi:.1f}]")
    print(f"paired: both {both}, only paper {only_paper}, only numpy {only_numpy}, "
          f"neither {len(by) - both - only_paper - only_numpy}")


if __name__ == "__main__":
    main()
