"""Helpers more than one layer's tests use (importable from any test folder: pytest puts ``tests/`` on
the path for its ``conftest.py``)."""

from __future__ import annotations

import re
import subprocess

import numpy as np

from seasim.controllers.pid import PIDController
from seasim.rig.model import load_rig
from seasim.runtime import simulate
from seasim.viz.rerun_log import rerun_executable

__all__ = ["NaNAfter", "nan_run_force", "rrd_entities"]


class NaNAfter(PIDController):
    """A controller whose arithmetic breaks after ``k_bad`` samples."""

    k_bad = 200

    def update(self, v, out):
        super().update(v, out)
        if self.k >= self.k_bad:
            out[:] = np.nan
        self.k += 1

    def reset(self):
        super().reset()
        self.k = 0


def nan_run_force(law, p, F_ref, w=None, **kw):
    """``run_force`` stand-in: the real bench with a controller that breaks at 0.1 s."""
    ctrl = NaNAfter(1, 1 / law.rate_hz, 2600.0)
    ctrl.k_bad = int(0.1 * law.rate_hz)
    return simulate(
        load_rig(p),
        ctrl,
        len(F_ref) / law.rate_hz,
        law.rate_hz,
        {"F_ref": F_ref},
        meta={"scenario": "force_disturbance"},
    )


def rrd_entities(path) -> set[str]:
    """The entity paths a rerun recording holds (``rerun rrd stats``)."""
    r = subprocess.run([rerun_executable(), "rrd", "stats", str(path)], capture_output=True, text=True, timeout=120)
    assert r.returncode == 0, r.stderr
    section = r.stdout.split("Num chunks per entity", 1)[1].split("\n\n", 1)[0]
    return set(re.findall(r"^(/\S+): \d+$", section, flags=re.M))
