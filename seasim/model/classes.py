"""The ``sea`` default-class tree, defined once for the bench and the exoskeleton.

One class per part of the chain; an element of class ``X`` starts from these values and the
builders set only what depends on the SEA (damping, ranges, stiffness, sizes):

- ``sea``: exact constraints (solref 2 x timestep, solimp 0.9999: facts measured, within 0.003 dB
  of a constraint-free model), geoms visual only (no contact, no mass: every body has an explicit
  inertial), marker sites;
- ``pin`` (housing hinge at pin A), ``rod_eye`` (the rod eye's slide along pin B): frictionless;
- ``housing``, ``screw``, ``end_effector``, ``load``: geom shape and colour;
- ``rotor``: hinge about the actuator axis x; ``nut``: slide along x;
- ``spring``: slide along x; the spring ends (sites) and the spring pair (tendons) as drawn;
  with ``hard_spring_stop`` the spring travel ends on an exact-constraint stop;
- ``motor``: the motor force actuator.
"""

from __future__ import annotations

from collections.abc import Sequence

import mujoco

__all__ = ["EXACT_SOLIMP", "exact_solref", "add_sea_classes"]

EXACT_SOLIMP = (0.9999, 0.9999, 0.001, 0.5, 2.0)
"""solimp of the exact constraints (impedance 0.9999)."""

_HINGE = mujoco.mjtJoint.mjJNT_HINGE
_SLIDE = mujoco.mjtJoint.mjJNT_SLIDE
_BOX = mujoco.mjtGeom.mjGEOM_BOX
_CYLINDER = mujoco.mjtGeom.mjGEOM_CYLINDER
_X = (1.0, 0.0, 0.0)


def exact_solref(timestep: float) -> list[float]:
    """solref of the exact constraints: time constant 2 x timestep (the smallest the safety clamp allows).

    Parameters
    ----------
    timestep : float
        Physics timestep, s.

    Returns
    -------
    list of 2 floats
    """
    return [2 * float(timestep), 1.0]


def _geom(d: mujoco.MjsDefault, kind: mujoco.mjtGeom, rgba: Sequence[float]) -> None:
    d.geom.type = kind
    d.geom.rgba = rgba
    d.geom.mass = 0.0


def add_sea_classes(spec: mujoco.MjSpec, timestep: float, hard_spring_stop: bool) -> mujoco.MjsDefault:
    """Add the ``sea`` class and its children (module docstring) to ``spec``.

    Parameters
    ----------
    spec : mujoco.MjSpec
    timestep : float
        Physics timestep, s (the exact constraints' time constant is twice it).
    hard_spring_stop : bool
        The spring travel ends on an exact-constraint stop (the exoskeleton: the springs bottom
        out at K_s x travel) instead of MuJoCo's soft default limit (the bench).

    Returns
    -------
    mujoco.MjsDefault
        The ``sea`` class.
    """
    sea = spec.add_default("sea", spec.default)  # children copy their parent: set it first
    sea.equality.solref = exact_solref(timestep)
    sea.equality.solimp = EXACT_SOLIMP
    sea.geom.contype, sea.geom.conaffinity, sea.geom.group, sea.geom.mass = 0, 0, 1, 0.0
    sea.site.size = [0.004, 0.005, 0.005]
    sea.site.rgba = [0.9, 0.9, 0.2, 1.0]
    sea.site.group = 4
    pin = spec.add_default("pin", sea)
    pin.joint.type = _HINGE
    _geom(spec.add_default("housing", sea), _BOX, [0.35, 0.37, 0.40, 1.0])
    rotor = spec.add_default("rotor", sea)
    rotor.joint.type, rotor.joint.axis = _HINGE, _X
    _geom(rotor, _CYLINDER, [0.80, 0.45, 0.10, 1.0])
    _geom(spec.add_default("screw", sea), _CYLINDER, [0.75, 0.75, 0.78, 1.0])
    nut = spec.add_default("nut", sea)
    nut.joint.type, nut.joint.axis = _SLIDE, _X
    _geom(nut, _BOX, [0.20, 0.45, 0.80, 1.0])
    spring = spec.add_default("spring", sea)
    spring.joint.type, spring.joint.axis = _SLIDE, _X
    if hard_spring_stop:
        spring.joint.limited = mujoco.mjtLimited.mjLIMITED_TRUE
        spring.joint.solref_limit = exact_solref(timestep)
        spring.joint.solimp_limit = EXACT_SOLIMP
    spring.site.type = mujoco.mjtGeom.mjGEOM_SPHERE
    spring.site.group = 0
    spring.tendon.width = 0.006
    spring.tendon.rgba = [0.95, 0.80, 0.15, 1.0]
    _geom(spec.add_default("end_effector", sea), _BOX, [0.20, 0.65, 0.35, 1.0])
    _geom(spec.add_default("load", sea), _BOX, [0.55, 0.25, 0.55, 1.0])
    rod_eye = spec.add_default("rod_eye", sea)
    rod_eye.joint.type = _SLIDE
    spec.add_default("motor", sea)
    return sea
