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
