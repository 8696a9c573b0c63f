#!/usr/bin/env python3
"""What the Python layer costs.

1. A pick through Python over the same pick in C++: Cell.pick(seed, i) timed in Python
   against the trial's own wall time measured inside the C++ PickTrial::Run (the
   record's wall_time_s), over the same trials; the difference is the binding's work
   (argument handling, the record's conversion to a dict, the GIL). The same for a pick
   whose grasps come from a Python planner (its request built as numpy arrays).
2. The laser: 1,000 points in one measure() call against 1,000 measure_one() calls.

    PYTHONPATH=build/python /usr/bin/python3 bench/python_bench.py [--picks 10]
"""
import argparse
import os
import time

import numpy as np

import binpick

HERE = os.path.dirname(os.path.abspath(__file__))


def fixed_planner(request):
    return {"grasps": [{"position": [0.01, -0.02, 0.015], "approach": [0, 0, -1],
                        "closing": [0, 1, 0], "opening": 0.04, "score": 1.0}]}


def pick_overhead(cell, picks, **kwargs):
    python_s = cpp_s = 0.0
    for i in range(picks):
        start = time.perf_counter()
        record = cell.pick(11, i, **kwargs)
        python_s += time.perf_counter() - start
        cpp_s += record["wall_time_s"]
    return python_s, cpp_s


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--scenario", default=os.path.join(HERE, "..", "tests", "data",
                                                           "trials_tiny.json"))
    parser.add_argument("--picks", type=int, default=10)
    parser.add_argument("--points", type=int, default=1000)
    args = parser.parse_args()
    cell = binpick.Cell(args.scenario)
    cell.pick(11, 0)  # warm up (first-touch allocations)
    for label, kwargs in (("paper pipeline", {}), ("python planner", {"planner": fixed_planner})):
        py_s, cpp_s = pick_overhead(cell, args.picks, **kwargs)
        print(f"pick ({label}): {args.picks} picks, Python {py_s / args.picks * 1e3:.1f} ms, "
              f"C++ {cpp_s / args.picks * 1e3:.1f} ms per pick, overhead "
              f"{100 * (py_s / cpp_s - 1):+.2f}%")

    pile = cell.settle(11, 0)
    rng = np.random.default_rng(1)
    targets = rng.uniform(-0.1, 0.1, size=(args.points, 2))
    laser = pile.laser(seed=3)
    start = time.perf_counter()
    batch, valid, _ = laser.measure(targets)
    one_call = time.perf_counter() - start
    laser = pile.laser(seed=3)
    start = time.perf_counter()
    single = [laser.measure_one(x, y) for x, y in targets]
    many_calls = time.perf_counter() - start
    same = all((s is None and not v) or (s is not None and np.array_equal(s, b))
               for s, v, b in zip(single, valid, batch))
    print(f"measure: {args.points} points in one call {one_call * 1e3:.1f} ms "
          f"({one_call / args.points * 1e6:.1f} us/point), in {args.points} calls "
          f"{many_calls * 1e3:.1f} ms ({many_calls / args.points * 1e6:.1f} us/point), "
          f"ratio {many_calls / one_call:.2f}, identical points: {same}")


if __name__ == "__main__":
    main()
