"""The compiled models whose arrays must not change when the model layer is rebuilt.

Each case returns an ``MjModel``; :func:`fingerprint` hashes every numeric array of it (and the
option struct) so that ``tests/data/model_fingerprints.json`` holds what today's builders compile.
``python tests/model/model_cases.py`` rewrites that file (only when a change of the models is intended).
"""

from __future__ import annotations

import hashlib
import json
import sys
import tempfile
from pathlib import Path

import mujoco
import numpy as np
from shared import PUBLIC_URDFS

REFERENCE = Path(__file__).resolve().parents[1] / "data" / "model_fingerprints.json"

SKIP = {"paths"}
"""Arrays that hold where the files were (temporary folders), not what the model is."""


def fingerprint(model: mujoco.MjModel) -> dict:
    out = {}
    for name in sorted(dir(model)):
        if name.startswith("_") or name in SKIP:
            continue
        try:
            val = getattr(model, name)
        except Exception:  # noqa: BLE001 - a property MuJoCo cannot read for this model
            continue
        if isinstance(val, np.ndarray):
            a = np.ascontiguousarray(val)
            out[name] = [list(a.shape), str(a.dtype), hashlib.sha256(a.tobytes()).hexdigest()[:16]]
    for name in sorted(dir(model.opt)):
        if name.startswith("_"):
            continue
        val = getattr(model.opt, name)
        if isinstance(val, (int, float, np.ndarray)):
            a = np.ascontiguousarray(np.asarray(val, dtype=float))
            out[f"opt.{name}"] = [list(a.shape), "float64", hashlib.sha256(a.tobytes()).hexdigest()[:16]]
    return out


def _rig(load: str, sea: str = "paper") -> mujoco.MjModel:
    from seasim.drive.presets import resolve_sea
    from seasim.rig.model import RigOptions, load_rig

    return load_rig(resolve_sea(sea)[1], RigOptions(load=load))


def _exo(person: bool, sea: str = "paper") -> mujoco.MjModel:
    from seasim.drive.presets import resolve_sea
    from seasim.exo import load_exo

    return load_exo(person=person, sea=None if sea == "paper" else resolve_sea(sea)[1])[0]


def _walk(sea: str) -> mujoco.MjModel:
    from seasim.drive.presets import resolve_sea
    from seasim.exo.walking.model import walking_model
    from seasim.exo.walking.run import walking_exo
    from seasim.exo.walking.steps import GaitParams

    exo = walking_exo(resolve_sea(sea)[1] if sea != "paper" else None, GaitParams().pelvis_height)
    return walking_model(exo)[0]


IMPORTS = PUBLIC_URDFS
"""The nine public URDFs, with the options of tests/urdf/test_import_real.py (roles do not reach the arrays)."""


_OLD_MOUNTS: dict = {  # (rho, housing, lateral), m: what the scaled rule gave each joint before --mount auto
    "knee_joint": (0.06, 0.25, 0.0),
    "ankle_joint": (0.06, 0.25, 0.0),
    "FR_KFE": (0.039065635648738654, 0.16277348186974439, 0.0),
    "joint2": (0.019701295794947095, 0.08208873247894623, 0.0),
    "panda_joint4": (0.0192, 0.08, 0.0),
    "LLEG_HIP_P": (0.019200000000000002, 0.08000000000000002, 0.0),
    "RLEG_HIP_P": (0.019200000000000002, 0.08000000000000002, 0.0),
    "LLEG_KNEE": (0.0192, 0.08, 0.0),
    "RLEG_KNEE": (0.0192, 0.08, 0.0),
    "LLEG_ANKLE_P": (0.0576, 0.24, 0.0),
    "RLEG_ANKLE_P": (0.0576, 0.24, 0.0),
    "FR_calf_joint": (0.038400000000000004, 0.16000000000000003, 0.0),
    "finger_middle_to_lower_joint": (0.031550281332501616, 0.13145950555209007, 0.0),
    "head_swivel": (0.0576, 0.24, 0.0),
    "FL_KFE": {  # the same joint name in two robots
        "bolt_biped": (0.039065635648738654, 0.16277348186974439, 0.0),
        "solo12_quadruped": (0.031550281332501616, 0.13145950555209007, 0.0),
    },
}


def _pinned(name: str, kw: dict) -> dict:
    """``kw`` with the options whose defaults changed given explicitly, as they were (issue 25: --mount auto,
    --clearance 1 mm): these fingerprints are of the models built with the old choices."""
    mounts = {}
    for j in kw["sea"]:
        old = _OLD_MOUNTS[j]
        mounts[j] = old[name] if isinstance(old, dict) else old
    return {**kw, "mounts": mounts, "clearance": 0.02}


def _import(name: str) -> mujoco.MjModel:
    from seasim.urdf.importer import ImportOptions, import_urdf

    urdf, kw = IMPORTS[name]
    kw = _pinned(name, kw)
    with tempfile.TemporaryDirectory() as d:
        import_urdf(urdf, ImportOptions(**kw), Path(d) / "model", warn=lambda m: None)
        return mujoco.MjModel.from_xml_path(str(Path(d) / "model" / "scene.xml"))


CASES = {
    "rig_fixed": lambda: _rig("fixed"),
    "rig_free": lambda: _rig("free"),
    "rig_free_gait": lambda: _rig("free", "gait"),
    "exo_person": lambda: _exo(True),
    "exo_alone": lambda: _exo(False),
    "exo_person_gait": lambda: _exo(True, "gait"),
    "exo_walk_paper": lambda: _walk("paper"),
    "exo_walk_gait": lambda: _walk("gait"),
    **{f"import_{n}": (lambda n=n: _import(n)) for n in IMPORTS},
}


def main() -> int:
    ref = {"mujoco": mujoco.__version__, "models": {name: fingerprint(make()) for name, make in CASES.items()}}
    REFERENCE.write_text(json.dumps(ref, indent=0, sort_keys=True) + "\n")
    print(f"wrote {REFERENCE.name}: {len(ref['models'])} models")
    return 0


if __name__ == "__main__":
    sys.exit(main())
