"""Shared test helpers."""

import os
import subprocess
import sys
from pathlib import Path

import pytest

import seasim  # noqa: F401  (first: sets MUJOCO_GL for headless rendering before mujoco is imported)

ROOT = Path(__file__).resolve().parent.parent
"""The repository."""
DATA = ROOT / "tests" / "data"
"""Test data shared by the layers' tests (public URDFs with their licences, model fingerprints)."""


def run_cli(*args, cwd=None, env=None, timeout=300):
    """Run ``python -m seasim.cli ARGS`` in a subprocess; returns CompletedProcess (text)."""
    e = dict(os.environ)
    e.update(env or {})
    return subprocess.run(
        [sys.executable, "-m", "seasim.cli", *map(str, args)],
        capture_output=True,
        text=True,
        cwd=cwd or ROOT,
        env=e,
        timeout=timeout,
    )


@pytest.fixture
def cli():
    return run_cli


SLOW_FILES = (
    "tests/reproduce/test_reproduce.py",
    "tests/commands/test_bad_inputs_battery.py",
    "tests/exo/walking/test_exo_walk_run.py",
    "tests/commands/test_reliability_errors.py",
    "tests/core/test_outputs.py",
    "tests/sweep/test_sweep.py",
)
"""The slowest test files (about a third of the suite's time, the first one a fifth), run first.

Under pytest-xdist (``--dist loadfile --no-loadscope-reorder``, pyproject.toml) files go to the
workers in collection order; starting with the longest ones keeps one of them from running alone at
the end while the other workers idle. A stable sort: the order within a file is untouched.
"""


def pytest_collection_modifyitems(config, items):
    rank = {name: i for i, name in enumerate(SLOW_FILES)}
    items.sort(key=lambda item: rank.get(item.nodeid.split("::", 1)[0], len(rank)))
