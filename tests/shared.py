"""Helpers more than one layer's tests use (importable from any test folder: pytest puts ``tests/`` on
the path for its ``conftest.py``)."""

from __future__ import annotations

import re
import subprocess
from pathlib import Path

import numpy as np

from seasim.controllers.pid import PIDController
from seasim.rig.model import load_rig
from seasim.runtime import simulate
from seasim.viz.rerun_log import rerun_executable

__all__ = ["NaNAfter", "nan_run_force", "rrd_entities", "DATA_URDF", "ERD", "PACKAGES", "PUBLIC_URDFS"]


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


DATA_URDF = Path(__file__).resolve().parent / "data" / "urdf"
"""The public URDFs (sources and licences in each folder's README)."""
ERD = DATA_URDF / "example-robot-data" / "robots"
PACKAGES = {"example-robot-data": DATA_URDF / "example-robot-data", "urdf_tutorial": DATA_URDF / "urdf_tutorial"}

PUBLIC_URDFS = {
    # name: (URDF, import options of the cases the tests run: tests/urdf/test_import_real.py, tests/model/model_cases.py)
    "lower_limb_exo": (
        DATA_URDF / "exoskeleton_description/urdf/exoskeleton.urdf",
        dict(sea=("knee_joint", "ankle_joint")),
    ),
    "bolt_biped": (
        ERD / "bolt_description/robots/bolt.urdf",
        dict(sea=("FL_KFE", "FR_KFE"), ranges={"FL_KFE": (-120, 0), "FR_KFE": (-120, 0)}),
    ),
    "solo12_quadruped": (
        ERD / "solo_description/robots/solo12.urdf",
        dict(sea=("FL_KFE",), ranges={"FL_KFE": (-150, -30)}, base="free"),
    ),
    "double_pendulum": (
        ERD / "double_pendulum_description/urdf/double_pendulum_continuous.urdf",
        dict(sea=("joint2",), ranges={"joint2": (-60, 60)}),
    ),
    "panda_mimic": (
        ERD / "panda_description/urdf/panda_collision.urdf",
        dict(sea=("panda_joint4",), ranges={"panda_joint4": (-150, -30)}),
    ),
    "simple_humanoid": (
        ERD / "simple_humanoid_description/urdf/simple_humanoid.urdf",
        dict(
            sea=("LLEG_HIP_P", "LLEG_KNEE", "LLEG_ANKLE_P", "RLEG_HIP_P", "RLEG_KNEE", "RLEG_ANKLE_P"),
            ranges={"LLEG_KNEE": (0, 110), "RLEG_KNEE": (0, 110)},
            roles={
                "hip_l": "LLEG_HIP_P",
                "knee_l": "LLEG_KNEE",
                "ankle_l": "LLEG_ANKLE_P",
                "hip_r": "RLEG_HIP_P",
                "knee_r": "RLEG_KNEE",
                "ankle_r": "RLEG_ANKLE_P",
            },
        ),
    ),
    "a1_quadruped": (ERD / "a1_description/urdf/a1.urdf", dict(sea=("FR_calf_joint",))),
    "trifinger": (
        ERD / "finger_edu_description/robots/finger_edu.urdf",
        dict(sea=("finger_middle_to_lower_joint",), ranges={"finger_middle_to_lower_joint": (-60, 60)}),
    ),
    "r2d2": (
        DATA_URDF / "urdf_tutorial/urdf/07-physics.urdf",
        dict(sea=("head_swivel",), ranges={"head_swivel": (-45, 45)}),
    ),
}
