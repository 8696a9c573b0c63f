#!/usr/bin/python3
"""Prints the criteria study's tables (docs/criteria.md) from the files of
scripts/criteria-study.sh: OUT/NAME_rank.json, OUT/NAME/summary.json, OUT/NAME_fit.json and
the transfer rankings OUT/A_model_on_B_rank.json.

    criteria-table.py OUT NAME [NAME...]
"""
import json
import os
import sys


def load(path):
    with open(path) as f:
        return json.load(f)


def pct(x):
    return "-" if x is None else "%.1f%%" % (100 * x)


def interval(w):
    return "[%.1f, %.1f]" % (100 * w[0], 100 * w[1])


def wilson(k, n, z=1.959963984540054):
    """Wilson score interval of k successes in n."""
    if n == 0:
        return [0.0, 1.0]
    p = k / n
    centre = (p + z * z / (2 * n)) / (1 + z * z / n)
    half = z / (1 + z * z / n) * (p * (1 - p) / n + z * z / (4 * n * n)) ** 0.5
    return [centre - half, centre + half]


def paired_against_paper(summary, name):
    """Paired first choices against `paper` (the trials' own records)."""
    for c in summary["comparisons"]:
        if {c["a"], c["b"]} == {"paper", name}:
            wins, losses = (c["only_b"], c["only_a"]) if c["a"] == "paper" else (c["only_a"], c["only_b"])
            return "%d / %d, p = %.3g" % (wins, losses, c["mcnemar_exact_p"])
    return "-"


def precision(entry, k):
    for p in entry["precision_at_k"]:
        if p["k"] == k:
            return "%s (%d)" % (pct(p["precision"]), p["trials"])
    return "-"


def rho(entry):
    r = entry["rank_correlation"]
    if r["spearman_mean"] is None:
        return "undefined (ties)"
    return "%+.3f (%d)" % (r["spearman_mean"], r["trials"])


def scenario_table(out, name, names):
    rank = load(os.path.join(out, name + "_rank.json"))
    summary = load(os.path.join(out, name, "summary.json"))
    fit = load(os.path.join(out, name + "_fit.json"))["cross_validation"]
    k = rank["k"]
    o = rank["oracle"]
    print("### `scenarios/%s.json`: %d piles, K = %d, oracle %s %s\n" % (
        name, rank["trials"], k, pct(o["success_rate"]), interval(o["wilson95"])))
    print("| criterion | first choice | Wilson 95%% | P@1 (piles) | P@%d (piles) | "
          "mean Spearman rho (piles) | vs paper: wins / losses, McNemar |" % k)
    print("|---|---|---|---|---|---|---|")
    for crit, e in rank["criteria"].items():
        f = e["first_choice"]
        vs = "-" if crit == "paper" else paired_against_paper(summary, crit)
        print("| %s | %s | %s | %s | %s | %s | %s |" % (
            crit, pct(f["success_rate"]), interval(f["wilson95"]), precision(e, 1),
            precision(e, k), rho(e), vs))
    # Over every pile, as the rows above: a pile without an executed candidate is a failure
    # of every criterion.
    fc = fit["first_choice"]
    n = rank["trials"]
    print("| learned (5-fold CV by pile) | %s (%d/%d) | %s | - | - | - | - |" % (
        pct(fc["successes"] / n), fc["successes"], n, interval(wilson(fc["successes"], n))))
    for other in names:
        path = os.path.join(out, "%s_model_on_%s_rank.json" % (other, name))
        if other == name or not os.path.exists(path):
            continue
        t = load(path)
        (crit, e), = t["criteria"].items()
        f = e["first_choice"]
        print("| learned on %s (transfer) | %s | %s | %s | %s | %s | - |" % (
            other, pct(f["success_rate"]), interval(f["wilson95"]), precision(e, 1),
            precision(e, k), rho(e)))
    print("\nLearned CV: log loss %.3f, accuracy %.3f against a base rate of %.3f, %d "
          "candidates of %d piles.\n" % (fit["log_loss"], fit["accuracy"], fit["base_rate"],
                                        fit["samples"], fc["piles"]))


def main():
    if len(sys.argv) < 3:
        sys.exit(__doc__)
    out, names = sys.argv[1], sys.argv[2:]
    for name in names:
        scenario_table(out, name, names)


if __name__ == "__main__":
    main()
