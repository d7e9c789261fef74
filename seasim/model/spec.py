"""Small helpers around :class:`mujoco.MjSpec`: a new spec with the bench's settings, compiling, text.

Values are handed to MuJoCo as Python floats (no text in between), so a compiled model holds
exactly the numbers computed by the builders; the text of a spec (:func:`spec_text`) is written
as the spec holds it, not as compiled, so that reading it back compiles the same arrays.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import mujoco
import numpy as np
from numpy.typing import ArrayLike

from ..errors import SeasimError

__all__ = [
    "GEOM_TYPES",
    "new_spec",
    "compile_spec",
    "spec_text",
    "set_inertial",
    "set_zaxis",
    "set_xyaxes",
    "mat2quat",
]

GEOM_TYPES = {
    "box": mujoco.mjtGeom.mjGEOM_BOX,
    "cylinder": mujoco.mjtGeom.mjGEOM_CYLINDER,
    "capsule": mujoco.mjtGeom.mjGEOM_CAPSULE,
    "sphere": mujoco.mjtGeom.mjGEOM_SPHERE,
    "plane": mujoco.mjtGeom.mjGEOM_PLANE,
    "mesh": mujoco.mjtGeom.mjGEOM_MESH,
}
"""MJCF geom type name -> :class:`mujoco.mjtGeom`."""

_INTEGRATORS = {
    "Euler": mujoco.mjtIntegrator.mjINT_EULER,
    "implicitfast": mujoco.mjtIntegrator.mjINT_IMPLICITFAST,
    "implicit": mujoco.mjtIntegrator.mjINT_IMPLICIT,
    "RK4": mujoco.mjtIntegrator.mjINT_RK4,
}


def new_spec(name: str, timestep: float | None = None, integrator: str | None = None) -> mujoco.MjSpec:
    """An empty spec in radians with automatic limits; with ``timestep`` the SEA's simulation settings.

    Parameters
    ----------
    name : str
        Model name.
    timestep : float, optional
        Physics timestep, s. When given, the option also gets ``integrator`` and ``diagexact``
        (without which the screw coupling is ~109 dB wrong).
    integrator : str, optional
        ``Euler``, ``implicitfast``, ``implicit`` or ``RK4``.

    Returns
    -------
    mujoco.MjSpec
    """
    spec = mujoco.MjSpec()
    spec.modelname = name
    spec.compiler.degree = False
    spec.compiler.autolimits = True
    spec.compiler.savecompiled = False  # text as authored, full precision: it reads back to the same model
    spec.compiler.savecanonical = False
    if timestep is not None:
        spec.option.timestep = float(timestep)
        spec.option.integrator = _INTEGRATORS[integrator or "implicitfast"]
        spec.option.enableflags |= int(mujoco.mjtEnableBit.mjENBL_DIAGEXACT)
    return spec


def compile_spec(spec: mujoco.MjSpec, label: str, where: str = "model") -> mujoco.MjModel:
    """Compile ``spec``; MuJoCo's compile errors become :class:`~seasim.errors.SeasimError`.

    Parameters
    ----------
    spec : mujoco.MjSpec
    label : str
        What the model is (named in the error).
    where : str
        The error's subject (``model``, ``urdf``, ...).

    Returns
    -------
    mujoco.MjModel
    """
    try:
        return spec.compile()
    except ValueError as exc:  # mujoco raises ValueError on compile errors
        raise SeasimError(where, label, f"a model MuJoCo compiles ({exc})") from None


def spec_text(spec: mujoco.MjSpec) -> str:
    """The spec as MJCF text ending with a newline (``to_xml``; it compiles the spec to check it).

    Parameters
    ----------
    spec : mujoco.MjSpec

    Returns
    -------
    str
    """
    text = spec.to_xml()
    return text if text.endswith("\n") else text + "\n"


def set_inertial(body: mujoco.MjsBody, mass: float, diag: Sequence[float], pos: Sequence[float] = (0, 0, 0)) -> None:
    """An explicit inertial: ``mass`` at ``pos`` with diagonal inertia ``diag``.

    Parameters
    ----------
    body : mujoco.MjsBody
    mass : float
    diag : sequence of 3 floats
    pos : sequence of 3 floats
    """
    body.explicitinertial = True
    body.mass = float(mass)
    body.ipos = [float(x) for x in pos]
    body.inertia = [float(x) for x in diag]


def set_zaxis(element: Any, zaxis: Sequence[float]) -> None:
    """Orient ``element`` (geom, site, body) by its z axis, as MJCF's ``zaxis``.

    Parameters
    ----------
    element : mujoco.MjsGeom or similar
    zaxis : sequence of 3 floats
    """
    element.alt.type = mujoco.mjtOrientation.mjORIENTATION_ZAXIS
    element.alt.zaxis = [float(x) for x in zaxis]


def set_xyaxes(element: Any, xyaxes: Sequence[float]) -> None:
    """Orient ``element`` (camera, ...) by its x and y axes, as MJCF's ``xyaxes``.

    Parameters
    ----------
    element : mujoco.MjsCamera or similar
    xyaxes : sequence of 6 floats
    """
    element.alt.type = mujoco.mjtOrientation.mjORIENTATION_XYAXES
    element.alt.xyaxes = [float(x) for x in xyaxes]


def mat2quat(R: ArrayLike) -> tuple:
    """Rotation matrix -> quaternion (w, x, y, z).

    Parameters
    ----------
    R : array_like, shape (3, 3)

    Returns
    -------
    tuple of 4 floats
    """
    q = np.zeros(4)
    mujoco.mju_mat2Quat(q, np.ascontiguousarray(R, float).ravel())
    return tuple(float(x) for x in q)
