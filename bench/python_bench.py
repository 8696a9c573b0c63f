#!/usr/bin/env python3
"""What the Python layer costs.

1. A pick through Python over the same pick in C++. The C++ side is
   bench/pick_trial_bench (Google Benchmark): PickTrial::Run of trial i and the record
   `binpick pick` prints, in a C++ process with the scene compiled once (so no process
   start, no compilation). The Python side is Cell.pick(seed, i) on the same scenario,
   seed and indices, timed in Python. Both measure wall and CPU time per pick. The rounds
   alternate (C++ then Python, R times) and each pick keeps its fastest round, so that the
   load of a shared machine inflates neither side more than the other.
2. Reference, in process: a pick whose grasps come from a Python planner (its request
   built as numpy arrays), Python's time against the trial's own clock inside C++.
3. The laser: 1,000 points in one measure() call against 1,000 measure_one() calls.

    PYTHONPATH=build/python /usr/bin/python3 bench/python_bench.py \\
        [--cpp-bench build/bench/pick_trial_bench] [--rounds 3] [--out bench/results/python]

The printed report and the raw per-round times (JSON) go to --out.
"""
import argparse
import datetime
import json
import os
import subprocess
import time

import numpy as np

import binpick

HERE = os.path.dirname(os.path.abspath(__file__))
SEED = 11
PICKS = 10  # pick_trial_bench's indices 0..9


def fixed_planner(request):
    return {"grasps": [{"position": [0.01, -0.02, 0.015], "approach": [0, 0, -1],
                        "closing": [0, 1, 0], "opening": 0.04, "score": 1.0}]}


def cpp_round(binary, scenario):
    """{index: (wall_s, cpu_s, outcome_success)} from one run of pick_trial_bench."""
    env = dict(os.environ, BINPICK_BENCH_SCENARIO=scenario, BINPICK_BENCH_SEED=str(SEED))
    out = subprocess.run([binary, "--benchmark_format=json"], env=env, check=True,
                         capture_output=True, text=True).stdout
    times = {}
    for b in json.loads(out)["benchmarks"]:
        index = int(b["name"].split("/")[1])
        times[index] = (b["real_time"] / 1e3, b["cpu_time"] / 1e3, b["success"])
    return times


def python_round(cell):
    times = {}
    for i in range(PICKS):
        wall, cpu = time.perf_counter(), time.process_time()
        record = cell.pick(SEED, i)
        times[i] = (time.perf_counter() - wall, time.process_time() - cpu,
                    1.0 if record["outcome"] == "success" else 0.0)
    return times


def fastest(rounds, column):
    """Sum over picks of each pick's fastest round."""
    return sum(min(r[i][column] for r in rounds) for i in range(PICKS))


def pick_overhead(args, cell, say, raw):
    cpp, py = [], []
    for _ in range(args.rounds):
        cpp.append(cpp_round(args.cpp_bench, args.scenario))
        py.append(python_round(cell))
    raw["cpp_rounds"] = [{str(i): t for i, t in r.items()} for r in cpp]
    raw["python_rounds"] = [{str(i): t for i, t in r.items()} for r in py]
    same = all(c[i][2] == p[i][2] for c, p in zip(cpp, py) for i in range(PICKS))
    for label, column in (("wall", 0), ("cpu", 1)):
        p, c = fastest(py, column), fastest(cpp, column)
        raw[f"{label}_python_s"], raw[f"{label}_cpp_s"] = p, c
        say(f"pick through Python vs C++ ({label} time, {PICKS} picks, fastest of "
            f"{args.rounds} rounds each): Python {p / PICKS * 1e3:.1f} ms, C++ "
            f"{c / PICKS * 1e3:.1f} ms per pick, overhead {100 * (p / c - 1):+.2f}% "
            f"(target < 5%)")
    say(f"same outcomes in C++ and Python: {same}")


def planner_overhead(cell, say, raw):
    py_s = cpp_s = 0.0
    for i in range(PICKS):
        start = time.perf_counter()
        record = cell.pick(SEED, i, planner=fixed_planner)
        py_s += time.perf_counter() - start
        cpp_s += record["wall_time_s"]
    raw["planner_python_s"], raw["planner_cpp_clock_s"] = py_s, cpp_s
    say(f"pick with a Python planner (in process, against the trial's own C++ clock): "
        f"Python {py_s / PICKS * 1e3:.1f} ms, C++ {cpp_s / PICKS * 1e3:.1f} ms per pick, "
        f"overhead {100 * (py_s / cpp_s - 1):+.2f}%")


def laser_batching(cell, points, say, raw, repeats=5):
    """Fastest of `repeats` of each way (a shared machine's load comes and goes)."""
    pile = cell.settle(SEED, 0)
    targets = np.random.default_rng(1).uniform(-0.1, 0.1, size=(points, 2))
    one_call = many_calls = float("inf")
    for _ in range(repeats):
        laser = pile.laser(seed=3)
        start = time.perf_counter()
        batch, valid, _ = laser.measure(targets)
        one_call = min(one_call, time.perf_counter() - start)
        laser = pile.laser(seed=3)
        start = time.perf_counter()
        single = [laser.measure_one(x, y) for x, y in targets]
        many_calls = min(many_calls, time.perf_counter() - start)
    same = all((s is None and not v) or (s is not None and np.array_equal(s, b))
               for s, v, b in zip(single, valid, batch))
    raw["measure_one_call_s"], raw["measure_many_calls_s"] = one_call, many_calls
    say(f"measure: {points} points in one call {one_call * 1e3:.1f} ms "
        f"({one_call / points * 1e6:.1f} us/point), in {points} calls "
        f"{many_calls * 1e3:.1f} ms ({many_calls / points * 1e6:.1f} us/point), "
        f"ratio {many_calls / one_call:.2f} (fastest of {repeats}), identical points: {same}")


def machine():
    model = "unknown"
    with open("/proc/cpuinfo") as f:
        for line in f:
            if line.startswith("model name"):
                model = line.split(":", 1)[1].strip()
                break
    return {"nproc": os.cpu_count(), "cpu": model, "load": os.getloadavg()}


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--scenario", default=os.path.join(HERE, "..", "tests", "data",
                                                           "trials_tiny.json"))
    parser.add_argument("--cpp-bench", default=os.path.join(HERE, "..", "build", "bench",
                                                            "pick_trial_bench"))
    parser.add_argument("--rounds", type=int, default=3)
    parser.add_argument("--points", type=int, default=1000)
    parser.add_argument("--out", default=os.path.join(HERE, "results", "python"))
    args = parser.parse_args()
    args.scenario = os.path.abspath(args.scenario)
    lines, raw = [], {"date": datetime.date.today().isoformat(), "machine": machine(),
                      "scenario": args.scenario, "seed": SEED, "picks": PICKS,
                      "rounds": args.rounds}

    def say(line):
        print(line, flush=True)
        lines.append(line)

    say(f"{raw['date']}, {raw['machine']['nproc']} x {raw['machine']['cpu']}, load "
        f"{raw['machine']['load'][0]:.1f}")
    cell = binpick.Cell(args.scenario)
    cell.pick(SEED, 0)  # warm up (first-touch allocations), as pick_trial_bench does
    pick_overhead(args, cell, say, raw)
    planner_overhead(cell, say, raw)
    laser_batching(cell, args.points, say, raw)
    os.makedirs(args.out, exist_ok=True)
    with open(os.path.join(args.out, "python_bench.txt"), "w") as f:
        f.write("\n".join(lines) + "\n")
    with open(os.path.join(args.out, "python_bench.json"), "w") as f:
        json.dump(raw, f, indent=1)
        f.write("\n")


if __name__ == "__main__":
    main()
