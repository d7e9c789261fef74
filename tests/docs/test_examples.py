"""Every examples/*.py runs (reduced: short durations through its arguments), as CI runs them."""

import subprocess
import sys

import pytest
from conftest import ROOT

QUICK = {
    "rig_design_run_plot.py": ["--duration", "2.5"],
    "exo_gait.py": ["--cycles", "0.25"],
    "own_sea_validate.py": ["--k-s", "150000"],
    "rl_sea_force.py": ["--iterations", "2"],
}
"""Arguments that make each example short; a new example must be listed here."""

EXAMPLES = sorted(p.name for p in (ROOT / "examples").glob("*.py"))


def test_every_example_has_a_reduced_form():
    assert EXAMPLES and set(EXAMPLES) == set(QUICK)


@pytest.mark.parametrize("name", EXAMPLES)
def test_example_runs(name, tmp_path):
    args = QUICK[name] + (["--out", str(tmp_path / "out")] if name != "own_sea_validate.py" else [])
    proc = subprocess.run(
        [sys.executable, str(ROOT / "examples" / name), *args],
        cwd=tmp_path,
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert proc.returncode == 0, proc.stderr[-3000:]
    assert proc.stdout.strip()
    if name == "rig_design_run_plot.py":
        assert (tmp_path / "out" / "example_rig.png").stat().st_size > 10_000
        assert (tmp_path / "out" / "force.json").exists()
