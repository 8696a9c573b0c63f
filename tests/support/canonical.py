"""Run files of binpick with the wall-clock keys removed, for tests that compare two runs.

Imported by the CLI tests (PYTHONPATH=tests/support /usr/bin/python3 - ... <<'PY') and run as
  /usr/bin/python3 tests/support/canonical.py IN OUT SOURCE_DIR
for the golden form: keys sorted, one JSON document a line, the source folder written SRC/.
"""
import json
import sys

# Measured times: they differ on every run, so no comparison of results looks at them.
WALL = {"wall_time_s", "planning_time_s", "wall_time_per_trial_s", "planning_time_per_trial_s",
        "timing", "planning_cpu_time_s"}


def strip(value, keys=WALL):
    """value without the `keys` at any depth; key order kept."""
    if isinstance(value, dict):
        return {k: strip(v, keys) for k, v in value.items() if k not in keys}
    if isinstance(value, list):
        return [strip(v, keys) for v in value]
    return value


def canon_json(text):
    return json.dumps(strip(json.loads(text)))


def canon_file(path):
    """A comparable form of a run file: .jsonl a list of stripped lines, .json the stripped
    document, anything else (summary.csv) its rows except those naming a WALL key."""
    text = open(path).read()
    if path.endswith(".jsonl"):
        return [canon_json(line) for line in text.splitlines()]
    if path.endswith(".json"):
        return canon_json(text)
    return [row for row in text.splitlines() if not WALL & set(row.replace(".", ",").split(","))]


def write_golden(in_path, out_path, source_dir):
    # Paths into the source tree are written relative to it (SRC/...), so any checkout agrees.
    text = open(in_path).read().replace(source_dir.rstrip("/") + "/", "SRC/")
    try:
        docs = [json.loads(text)]
    except json.JSONDecodeError:
        docs = [json.loads(line) for line in text.splitlines() if line.strip()]
    with open(out_path, "w") as out:
        for doc in docs:
            out.write(json.dumps(strip(doc), sort_keys=True) + "\n")


if __name__ == "__main__":
    write_golden(*sys.argv[1:4])
