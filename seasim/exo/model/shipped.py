"""The shipped exoskeleton: ``models/exo/exo.urdf``, its six SEA mounts, and the one function that builds it.

:func:`shipped_exo` builds it (the default adult inside, any SEA on every mount, any
:class:`~seasim.exo.model.options.ExoOptions`); :func:`load_exo` compiles it, :func:`build_exo`
hangs it at the height where the soles clear the floor, :func:`write_exo_models` writes the
committed MJCF files. The walking runs build it the same way
(:func:`seasim.exo.walking.run.walking_exo`).
"""

from __future__ import annotations

import dataclasses
from pathlib import Path

import mujoco
import numpy as np

from ...atomic import write_text
from ...model.names import GAIT_ROLES
from ...params import SEAParams
from ...rig.model import MODELS_DIR
from ...urdf.mount import SEAMount
from ...urdf.reader import load_urdf
from ...urdf.scene import compile_model, scene_xml
from .anthropometry import DEFAULT_PERSON, Anthropometry
from .build import build
from .options import ExoModel, ExoOptions
from .poses import pose_qpos

__all__ = [
    "EXO_DIR",
    "EXO_URDF",
    "EXO_MOUNTS",
    "EXO_SEA_NAMES",
    "shipped_exo",
    "load_exo",
    "lowest_sole",
    "build_exo",
    "write_exo_models",
    "model_files",
]

EXO_DIR = MODELS_DIR / "exo"
EXO_URDF = EXO_DIR / "exo.urdf"

# Design rule (models/exo/README.md, step 3): the rod pin B sits rho = 6 cm from the joint
# and is perpendicular to the actuator line at mid-range, the housing pin A 0.25-0.3 m away on
# the proximal link, so that |r| stays within 2-6 cm and the stroke within +-0.06 m.
_Y = 0.07  # SEAs run 7 cm lateral of each leg's axis (outside the person's leg)
_HIP_Y = 0.085  # hip joint centre, m from the pelvis midline (exo.urdf)
_PINS = {
    # joint: (housing pin A in the parent link, rod pin B in the child link) of the left leg, m
    "hip": ((-0.02, _HIP_Y + _Y, 0.25), (0.0564, _Y, -0.0206)),
    "knee": ((-0.03, _Y, -0.129), (-0.030, _Y, -0.052)),
    "ankle": ((-0.04, _Y, -0.131), (-0.059, _Y, -0.0104)),
}
_SIDE = {"l": 1.0, "r": -1.0}  # the right leg mirrors the left in y


def _mount(role: str) -> SEAMount:
    joint, side = role.rsplit("_", 1)
    s = _SIDE[side]
    (ax, ay, az), (bx, by, bz) = _PINS[joint]
    return SEAMount(role, (ax, s * ay, az), (bx, s * by, bz))


EXO_MOUNTS = tuple(_mount(role) for role in GAIT_ROLES)
"""The six SEAs of models/exo/exo.urdf (one per gait role), all with the paper's SEA parameters."""

EXO_SEA_NAMES = tuple(m.name for m in EXO_MOUNTS)
"""The shipped exo's SEA names (its joints), in actuator order: :data:`seasim.model.names.GAIT_ROLES`."""


def shipped_exo(person: Anthropometry | bool | None = True, sea: SEAParams | None = None, **options) -> ExoModel:
    """The shipped exo; ``person=True`` puts the default adult inside (None or False: the exo alone).

    ``sea`` replaces the paper's SEA on every mount; ``options`` are further
    :class:`~seasim.exo.model.options.ExoOptions` fields (e.g. ``base_height``, ``human_servo``).
    """
    if person is True:
        person = DEFAULT_PERSON
    wearer = person if isinstance(person, Anthropometry) else None
    mounts = EXO_MOUNTS if sea is None else tuple(dataclasses.replace(m, params=sea) for m in EXO_MOUNTS)
    return build(load_urdf(EXO_URDF), mounts, ExoOptions(person=wearer, **options))


def load_exo(
    person: Anthropometry | bool | None = True, sea: SEAParams | None = None, **options
) -> tuple[mujoco.MjModel, ExoModel]:
    """(MjModel, ExoModel) of the shipped exo (:func:`shipped_exo`'s arguments), compiled with its scene."""
    exo = shipped_exo(person, sea, **options)
    return compile_model(exo), exo


def lowest_sole(model: mujoco.MjModel, exo: ExoModel, q) -> float:
    """Lowest z [m] of the two sole boxes over the poses ``q`` (n, 6)."""
    d = mujoco.MjData(model)
    gids = [model.geom(f"foot_{s}_sole").id for s in _SIDE]
    corners = np.array([[sx, sy, sz] for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)], float)
    low = np.inf
    for qk in np.atleast_2d(q):
        pose_qpos(model, exo, dict(zip(exo.names, qk)), d)
        for g in gids:
            pts = d.geom_xpos[g] + (corners * model.geom_size[g]) @ d.geom_xmat[g].reshape(3, 3).T
            low = min(low, float(pts[:, 2].min()))
    return low


def build_exo(q_poses, clearance: float, sea: SEAParams | None = None, **options) -> tuple[mujoco.MjModel, ExoModel]:
    """(model, exo) with the pelvis at the height where the lowest sole over ``q_poses`` is at ``clearance``, m;
    ``sea`` (:class:`~seasim.params.SEAParams`) replaces the paper's SEA on every mount; ``options`` are
    further :class:`~seasim.exo.model.options.ExoOptions` fields (e.g. ``human_servo``)."""
    m, exo = load_exo(person=True, sea=sea, **options)
    low = lowest_sole(m, exo, q_poses)
    base = exo.options.base_height - low + clearance
    return load_exo(person=True, sea=sea, base_height=float(base), **options)


def model_files() -> dict[str, str]:
    """The committed files of ``models/exo/`` (name -> text): the shipped exo with the default adult."""
    _, exo = load_exo()
    return {"exo.xml": exo.xml, "scene.xml": scene_xml("exo.xml")}


def write_exo_models(directory: Path | str | None = None) -> list:
    """Write the committed ``exo.xml`` (robot with the default adult) and ``scene.xml``."""
    directory = Path(directory) if directory is not None else EXO_DIR
    return [write_text(directory / name, text) for name, text in model_files().items()]
