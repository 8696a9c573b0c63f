#!/usr/bin/python3
"""Compares two outputs of tests/support/oracle_set_grasps (the planner's grasps of the
property tests' 1,100 polygons), e.g. before and after a planner change:

    build/tests/support/oracle_set_grasps --min-jaw-overlap 0 > old.jsonl
    build/tests/support/oracle_set_grasps > new.jsonl
    scripts/compare_oracle_grasps.py old.jsonl new.jsonl

A grasp is identified by its type, primitives and representative theta (to 1e-9 rad). It
is unchanged when every number agrees to 1e-12; "range changed" when it exists in both
with another delta_range or theta_range (its delta and centre then move too); otherwise it
appeared or vanished. Prints the counts, by type and family, and the total Delta-delta.
"""
import collections
import json
import sys

TOL = 1e-12


def load(path):
    with open(path) as f:
        return [json.loads(line) for line in f]


def key(g):
    return (g["type"], tuple(g["primitives"]), round(g["theta"], 9))


def same(a, b, fields):
    for f in fields:
        x, y = a[f], b[f]
        if isinstance(x, list):
            if any(abs(p - q) > TOL for p, q in zip(x, y)):
                return False
        elif abs(x - y) > TOL:
            return False
    return True


def main(old_path, new_path):
    old, new = load(old_path), load(new_path)
    if len(old) != len(new):
        sys.exit("different polygon sets: %d and %d lines" % (len(old), len(new)))
    count = collections.Counter()
    by_type = collections.defaultdict(collections.Counter)
    by_family = collections.defaultdict(collections.Counter)
    width = collections.Counter()
    polygons_changed = 0
    for a, b in zip(old, new):
        if (a["family"], a["seed"]) != (b["family"], b["seed"]):
            sys.exit("polygon order differs at %s %d" % (a["family"], a["seed"]))
        ga = {key(g): g for g in a["grasps"]}
        gb = {key(g): g for g in b["grasps"]}
        changed = False
        for k in ga.keys() | gb.keys():
            if k in ga and k in gb:
                if same(ga[k], gb[k], ["theta_range", "delta_range", "delta", "aperture"]):
                    what = "unchanged"
                else:
                    what = "range changed"
                    if not same(ga[k], gb[k], ["aperture"]):
                        what = "aperture changed"
            else:
                what = "vanished" if k in ga else "appeared"
            changed = changed or what != "unchanged"
            count[what] += 1
            by_type[k[0]][what] += 1
            by_family[a["family"]][what] += 1
        polygons_changed += changed
        for g in a["grasps"]:
            width["old " + g["type"]] += g["delta_range"][1] - g["delta_range"][0]
        for g in b["grasps"]:
            width["new " + g["type"]] += g["delta_range"][1] - g["delta_range"][0]
    total_old = sum(len(a["grasps"]) for a in old)
    total_new = sum(len(b["grasps"]) for b in new)
    print("polygons: %d, %d with some grasp changed" % (len(old), polygons_changed))
    print("grasps: %d before, %d after" % (total_old, total_new))
    for what in ["unchanged", "range changed", "aperture changed", "vanished", "appeared"]:
        print("  %-16s %6d" % (what, count[what]))
    print("by type:")
    for t in sorted(by_type):
        c = by_type[t]
        print("  %-10s " % t + ", ".join("%s %d" % (w, c[w]) for w in sorted(c)) +
              "; sum of delta_range widths %.4f m -> %.4f m" % (width["old " + t], width["new " + t]))
    print("by family:")
    for fam in sorted(by_family):
        c = by_family[fam]
        print("  %-12s " % fam + ", ".join("%s %d" % (w, c[w]) for w in sorted(c)))


if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    main(sys.argv[1], sys.argv[2])
