#!/usr/bin/python3
"""Paired comparison of two `binpick trials` runs on the same piles (same seed, index).

Usage: compare.py BEFORE/trials.jsonl AFTER/trials.jsonl
Prints success of each with the Wilson 95% interval, the discordant pairs, McNemar's
exact two-sided p (binomial on the discordant pairs) and the outcome counts.
"""
import collections
import json
import math
import sys


def load(path):
    runs = {}
    with open(path) as f:
        for line in f:
            r = json.loads(line)
            runs[(r["seed"], r["index"], r["criterion"])] = r
    return runs


def wilson(x, n, z=1.959964):
    if n == 0:
        return (0.0, 1.0)
    p = x / n
    centre = (x + z * z / 2) / (n + z * z)
    half = z / (n + z * z) * math.sqrt(x * (n - x) / n + z * z / 4)
    return (0.0 if x == 0 else centre - half, 1.0 if x == n else centre + half)


def mcnemar_exact(b, c):
    n = b + c
    if n == 0:
        return 1.0
    k = min(b, c)
    tail = sum(math.comb(n, i) for i in range(k + 1)) / 2.0 ** n
    return min(1.0, 2.0 * tail)


def main(before_path, after_path):
    before, after = load(before_path), load(after_path)
    keys = sorted(set(before) & set(after))
    ok = lambda r: r["outcome"] == "success"
    print(f"paired trials: {len(keys)}")
    for name, runs in (("before", before), ("after", after)):
        x = sum(ok(runs[k]) for k in keys)
        lo, hi = wilson(x, len(keys))
        print(f"{name}: {x}/{len(keys)} = {100 * x / len(keys):.1f}% "
              f"(Wilson 95% [{100 * lo:.1f}, {100 * hi:.1f}])")
    b = [k for k in keys if ok(before[k]) and not ok(after[k])]
    c = [k for k in keys if not ok(before[k]) and ok(after[k])]
    print(f"discordant: success only before {len(b)}, success only after {len(c)}; "
          f"McNemar exact p = {mcnemar_exact(len(b), len(c)):.3f}")
    changed = [k for k in keys if before[k]["outcome"] != after[k]["outcome"]]
    for k in changed:
        print(f"  index {k[1]}: {before[k]['outcome']} -> {after[k]['outcome']}: "
              f"{after[k]['details']['detail']}")
    for name, runs in (("before", before), ("after", after)):
        counts = collections.Counter(runs[k]["outcome"] for k in keys)
        print(f"{name} outcomes: " + ", ".join(f"{o} {n}" for o, n in counts.most_common()))


if __name__ == "__main__":
    main(*sys.argv[1:3])
