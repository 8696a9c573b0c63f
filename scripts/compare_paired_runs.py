#!/usr/bin/python3
"""Paired comparison of two `binpick trials` runs over the same piles (same scenario, seed
and trial indices, one criterion; e.g. the same run with and without a --set value):

    scripts/compare_paired_runs.py NAME_A DIR_A NAME_B DIR_B

Prints a Markdown table, one row per run: successes, the Wilson 95% interval, median and
p95 points per pick, failures by outcome; then the paired counts (trials only A picked,
only B) with McNemar's exact two-sided p-value, and each discordant trial with B's detail:
the same statistics as `binpick trials` computes between the criteria of one run
(docs/trials.md, "Statistics").
"""
import collections
import json
import math
import os
import sys


def load(folder):
    records = {}
    with open(os.path.join(folder, "trials.jsonl")) as f:
        for line in f:
            r = json.loads(line)
            records[(r["seed"], r["index"])] = r
    return records


def wilson(successes, n, z=1.959963984540054):
    if n == 0:
        return (0.0, 1.0)
    p = successes / n
    centre = (p + z * z / (2 * n)) / (1 + z * z / n)
    half = z / (1 + z * z / n) * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n))
    return (max(0.0, centre - half), min(1.0, centre + half))


def quantile(values, q):
    """Linear interpolation between order statistics (numpy's default)."""
    v = sorted(values)
    if not v:
        return float("nan")
    x = q * (len(v) - 1)
    lo = math.floor(x)
    hi = min(lo + 1, len(v) - 1)
    return v[lo] + (x - lo) * (v[hi] - v[lo])


def mcnemar_exact_p(only_a, only_b):
    d = only_a + only_b
    if d == 0:
        return 1.0
    k = min(only_a, only_b)
    tail = sum(math.comb(d, i) for i in range(k + 1)) / 2.0 ** d
    return min(1.0, 2.0 * tail)


def row(name, records):
    n = len(records)
    ok = sum(r["outcome"] == "success" for r in records.values())
    lo, hi = wilson(ok, n)
    points = [r["points"] for r in records.values()]
    failures = collections.Counter(r["outcome"] for r in records.values() if r["outcome"] != "success")
    fail = ", ".join("%s %d" % (k, c) for k, c in sorted(failures.items(), key=lambda x: (-x[1], x[0])))
    return "| %s | %d / %d, %.1f%% | [%.1f, %.1f] | %g | %g | %s |" % (
        name, ok, n, 100.0 * ok / n, 100 * lo, 100 * hi, quantile(points, 0.5),
        quantile(points, 0.95), fail or "none")


def main(name_a, dir_a, name_b, dir_b):
    a, b = load(dir_a), load(dir_b)
    if a.keys() != b.keys():
        sys.exit("the runs cover different trials")
    print("| rule | success | Wilson 95% | median points | p95 points | failures by outcome |")
    print("|---|---|---|---|---|---|")
    print(row(name_a, a))
    print(row(name_b, b))
    only_a = sum(a[k]["outcome"] == "success" and b[k]["outcome"] != "success" for k in a)
    only_b = sum(b[k]["outcome"] == "success" and a[k]["outcome"] != "success" for k in a)
    both = sum(a[k]["outcome"] == "success" and b[k]["outcome"] == "success" for k in a)
    same_pile = sum(a[k]["trial_seed"] == b[k]["trial_seed"] for k in a)
    print()
    print("paired over %d trials (%d with the same trial seed): both picked %d, only %s %d, "
          "only %s %d, neither %d; McNemar exact p = %.3g" %
          (len(a), same_pile, both, name_a, only_a, name_b, only_b,
           len(a) - both - only_a - only_b, mcnemar_exact_p(only_a, only_b)))
    for k in sorted(a, key=lambda key: key[1]):
        if (a[k]["outcome"] == "success") != (b[k]["outcome"] == "success"):
            print("  index %d: %s -> %s: %s" % (k[1], a[k]["outcome"], b[k]["outcome"],
                                               b[k]["details"].get("detail", "")))


if __name__ == "__main__":
    if len(sys.argv) != 5:
        sys.exit(__doc__)
    main(*sys.argv[1:])
