"""Shared fixtures: the binpick executable, the source tree and a small compiled cell."""
import os
import pathlib
import subprocess
import sys
import json

import pytest

SOURCE = pathlib.Path(os.environ.get("BINPICK_SOURCE_DIR",
                                     pathlib.Path(__file__).resolve().parents[2]))
sys.path.insert(0, str(SOURCE / "tests" / "support"))
import canonical  # noqa: E402  (the CLI tests' wall-clock keys)
CLI = os.environ.get("BINPICK_CLI", str(SOURCE / "build" / "eval" / "binpick"))
TINY = str(SOURCE / "tests" / "data" / "trials_tiny.json")

# Keys that hold wall-clock times: they differ between any two runs (those of the CLI
# tests' canonical form, and the summary's per-hour rate).
WALL_CLOCK = canonical.WALL | {"wall_time", "trials_per_hour_wall"}


def strip_wall_clock(value):
    return canonical.strip(value, WALL_CLOCK)


def canonical_file(path, folder):
    """A file of the run folder `folder` without its wall-clock values: JSON (or JSON
    lines) with the WALL_CLOCK keys removed and the folder written as DIR, CSV without the
    rows of those keys, anything else as bytes."""
    path = pathlib.Path(path)
    if path.suffix in (".json", ".jsonl"):
        text = path.read_text().replace(json.dumps(str(folder))[1:-1], "DIR")
        try:
            docs = [json.loads(text)]
        except json.JSONDecodeError:
            docs = [json.loads(line) for line in text.splitlines() if line.strip()]
        return [strip_wall_clock(d) for d in docs]
    if path.suffix == ".csv":
        return [row for row in path.read_text().splitlines()
                if not any(key in row for key in WALL_CLOCK)]
    return path.read_bytes()


def assert_same_run_folders(cli_dir, py_dir):
    """The same files in both folders, equal but for wall-clock values."""
    cli_dir, py_dir = pathlib.Path(cli_dir), pathlib.Path(py_dir)
    names = sorted(str(p.relative_to(cli_dir)) for p in cli_dir.rglob("*") if p.is_file())
    assert names == sorted(str(p.relative_to(py_dir)) for p in py_dir.rglob("*") if p.is_file())
    for name in names:
        assert (canonical_file(cli_dir / name, cli_dir) ==
                canonical_file(py_dir / name, py_dir)), name
    return names


def run_cli(*args):
    out = subprocess.run([CLI, *args], check=True, capture_output=True, text=True).stdout
    return out


def cli_json(*args):
    return json.loads(run_cli(*args))


@pytest.fixture(scope="session")
def tiny_cell():
    import binpick
    return binpick.Cell(TINY)
