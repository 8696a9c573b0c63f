"""Shared fixtures: the binpick executable, the source tree and a small compiled cell."""
import os
import pathlib
import subprocess
import json

import pytest

SOURCE = pathlib.Path(os.environ.get("BINPICK_SOURCE_DIR",
                                     pathlib.Path(__file__).resolve().parents[2]))
CLI = os.environ.get("BINPICK_CLI", str(SOURCE / "build" / "eval" / "binpick"))
TINY = str(SOURCE / "tests" / "data" / "trials_tiny.json")

# Keys that hold wall-clock times: they differ between any two runs.
WALL_CLOCK = {"wall_time_s", "planning_time_s", "wall_time", "trials_per_hour_wall"}


def strip_wall_clock(value):
    if isinstance(value, dict):
        return {k: strip_wall_clock(v) for k, v in value.items() if k not in WALL_CLOCK}
    if isinstance(value, list):
        return [strip_wall_clock(v) for v in value]
    return value


def run_cli(*args):
    out = subprocess.run([CLI, *args], check=True, capture_output=True, text=True).stdout
    return out


def cli_json(*args):
    return json.loads(run_cli(*args))


@pytest.fixture(scope="session")
def tiny_cell():
    import binpick
    return binpick.Cell(TINY)
