"""The SEA chain as bodies of a :class:`mujoco.MjSpec`, one function for the bench and the exoskeleton.

Kinematic chain (all motion along the housing's x axis, the actuator axis)::

    parent -- housing (fixed to the parent on the bench; hinge "pin" at pin A on the exo)
           |- rotor  (hinge "motor": rotor inertia J, damping b_m c^2)
           `- nut    (slide "nut", x_m = c theta by the "screw" joint equality)
                `- end_effector (slide "spring" q_s, stiffness K_s)  -- site "ee"
                     `- rod_eye (exo only: slide "pin_axial" along pin B) -- site "rod_end"

On the bench the rotor and the nut are bodies beside the housing (``nested=False``), on the exo
inside it. What differs between the two is data (:class:`SEAGeometry`): the parts drawn, where
the bodies sit, the housing's mass and pin, the rod eye. Names come from :mod:`.names`, every
element is called ``<prefix><name>``.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import NamedTuple

import mujoco

from ..params import SEAParams
from .names import (
    END_EFFECTOR,
    HOUSING,
    MOTOR_JOINT,
    NUT,
    NUT_JOINT,
    PIN_AXIAL_JOINT,
    PIN_JOINT,
    ROD_END_SITE,
    ROD_EYE,
    ROTOR,
    SPRING_JOINT,
)
from .spec import GEOM_TYPES, set_inertial, set_zaxis

__all__ = ["Part", "Inertial", "RodEye", "SEAGeometry", "SEABodies", "add_sea", "add_part"]

_EE_INERTIA = 1e-4
"""End-effector (+ rod eye) rotational inertia about each axis, kg m^2."""
_NUT_INERTIA = 1e-4
"""Nut rotational inertia about each axis, kg m^2 (only its slide moves)."""
_ROTOR_MASS = 0.4
"""Rotor mass, kg (only its inertia about the screw axis matters: the hinge turns about x)."""


@dataclass(frozen=True)
class Part:
    """A geom or site of the chain: its name (without prefix), class and what differs from the class."""

    name: str
    cls: str
    size: tuple
    pos: tuple = (0.0, 0.0, 0.0)
    zaxis: tuple | None = None
    type: str | None = None
    """Geom type name (``box``, ``cylinder``...), None: the class's."""
    rgba: tuple | None = None
    group: int | None = None


@dataclass(frozen=True)
class Inertial:
    """An explicit inertial: mass, kg, diagonal inertia, kg m^2, at ``pos``."""

    mass: float
    diag: tuple
    pos: tuple = (0.0, 0.0, 0.0)


@dataclass(frozen=True)
class RodEye:
    """The rod eye on pin B: slides along the pin (``axis``, housing frame); ``fraction`` of the
    end-effector mass at its centre of mass; site ``rod_end`` at ``(rod, 0, 0)``."""

    axis: tuple
    rod: float
    fraction: float = 0.1
    inertia: float = 1e-6


@dataclass(frozen=True)
class SEAGeometry:
    """Where the chain's bodies sit and what is drawn of them (module docstring)."""

    pos: tuple = (0.0, 0.0, 0.0)
    """Housing position in the parent body."""
    quat: tuple | None = None
    """Housing orientation in the parent body (None: the parent's)."""
    pin_axis: tuple | None = None
    """Axis of the housing's hinge at pin A, housing frame (None: the housing is fixed to the parent)."""
    housing_inertial: Inertial | None = None
    housing_geoms: tuple = ()
    housing_sites: tuple = ()
    nested: bool = True
    """Rotor and nut bodies inside the housing (True) or beside it, in the parent (False)."""
    rotor_pos: tuple = (0.0, 0.0, 0.0)
    rotor_geoms: tuple = ()
    nut_pos: tuple = (0.0, 0.0, 0.0)
    nut_geoms: tuple = ()
    nut_sites: tuple = ()
    ee_pos: tuple = (0.0, 0.0, 0.0)
    """End-effector position in the nut body."""
    ee_geoms: tuple = ()
    ee_sites: tuple = ()
    """End-effector sites; one of them is ``ee`` (where the ``ee_force`` sensor measures F_l)."""
    rod_eye: RodEye | None = None
    nut_ref: float = 0.0
    """Nut position at q = 0 (the nut joint's ``ref``; the rotor's is ``nut_ref / c``), m."""


class SEABodies(NamedTuple):
    """The bodies :func:`add_sea` made (``rod_eye`` None without a rod eye)."""

    housing: mujoco.MjsBody
    rotor: mujoco.MjsBody
    nut: mujoco.MjsBody
    end_effector: mujoco.MjsBody
    rod_eye: mujoco.MjsBody | None


def _sized(current: Sequence[float], given: Sequence[float]) -> list[float]:
    out = [float(x) for x in current]
    out[: len(given)] = [float(x) for x in given]
    return out


def add_part(
    spec: mujoco.MjSpec, body: mujoco.MjsBody, part: Part, prefix: str = "", site: bool = False
) -> mujoco.MjsGeom | mujoco.MjsSite:
    """Add geom (or, with ``site``, site) ``part`` to ``body``; returns the element.

    Parameters
    ----------
    spec : mujoco.MjSpec
        Where the part's class is.
    body : mujoco.MjsBody
    part : Part
    prefix : str
        Prefix of the element's name.
    site : bool
        A site instead of a geom.
    """
    default = spec.find_default(part.cls)
    el = body.add_site(default=default) if site else body.add_geom(default=default)
    el.name = prefix + part.name
    if part.type is not None:
        el.type = GEOM_TYPES[part.type]
    el.size = _sized(el.size, part.size)
    el.pos = [float(x) for x in part.pos]
    if part.zaxis is not None:
        set_zaxis(el, part.zaxis)
    if part.rgba is not None:
        el.rgba = part.rgba
    if part.group is not None:
        el.group = part.group
    return el


def _parts(spec: mujoco.MjSpec, body: mujoco.MjsBody, parts: Sequence[Part], prefix: str, site: bool = False) -> None:
    for part in parts:
        add_part(spec, body, part, prefix, site)


def add_sea(
    spec: mujoco.MjSpec, parent: mujoco.MjsBody, p: SEAParams, geometry: SEAGeometry, prefix: str = ""
) -> SEABodies:
    """Add an SEA (housing, rotor, nut, end-effector, rod eye) to ``parent``.

    The equalities, tendon, actuators and sensors that go with it are in :mod:`.sea_elements`;
    the classes it uses in :mod:`.classes` (add them first).

    Parameters
    ----------
    spec : mujoco.MjSpec
    parent : mujoco.MjsBody
        The body that holds the housing (the world on the bench, the proximal link on the exo).
    p : SEAParams
    geometry : SEAGeometry
    prefix : str
        Prefix of every element name (``""`` on the bench, ``"<name>_"`` on the exo).

    Returns
    -------
    SEABodies
    """
    g, c = geometry, p.screw_ratio
    sea = spec.find_default("sea")
    housing = parent.add_body(name=prefix + HOUSING, pos=list(g.pos))
    housing.childclass = "sea"
    if g.quat is not None:
        housing.quat = list(g.quat)
    if g.housing_inertial is not None:
        set_inertial(housing, g.housing_inertial.mass, g.housing_inertial.diag, g.housing_inertial.pos)
    if g.pin_axis is not None:
        housing.add_joint(default=spec.find_default("pin"), name=prefix + PIN_JOINT, axis=list(g.pin_axis))
    _parts(spec, housing, g.housing_geoms, prefix)
    _parts(spec, housing, g.housing_sites, prefix, site=True)
    holder = housing if g.nested else parent

    rotor = holder.add_body(name=prefix + ROTOR, pos=list(g.rotor_pos))
    if not g.nested:
        rotor.childclass = "sea"
    set_inertial(rotor, _ROTOR_MASS, [p.rotor_inertia] * 3)
    motor = rotor.add_joint(default=spec.find_default("rotor"), name=prefix + MOTOR_JOINT, ref=g.nut_ref / c)
    motor.damping = [float(p.rotor_damping), 0.0, 0.0]
    _parts(spec, rotor, g.rotor_geoms, prefix)

    nut = holder.add_body(name=prefix + NUT, pos=list(g.nut_pos))
    if not g.nested:
        nut.childclass = "sea"
    set_inertial(nut, p.nut_mass, [_NUT_INERTIA] * 3)
    nut.add_joint(
        default=spec.find_default("nut"),
        name=prefix + NUT_JOINT,
        ref=g.nut_ref,
        range=[-p.nut_travel, p.nut_travel],
    )
    _parts(spec, nut, g.nut_geoms, prefix)
    _parts(spec, nut, g.nut_sites, prefix, site=True)

    ee = nut.add_body(name=prefix + END_EFFECTOR, pos=list(g.ee_pos))
    eye = g.rod_eye
    m_eye = 0.0 if eye is None else eye.fraction * p.ee_mass
    i_ee = _EE_INERTIA if eye is None else _EE_INERTIA - eye.inertia
    set_inertial(ee, p.ee_mass - m_eye, [i_ee] * 3)
    spring = ee.add_joint(
        default=spec.find_default("spring"), name=prefix + SPRING_JOINT, range=[-p.spring_travel, p.spring_travel]
    )
    spring.stiffness = [float(p.k_s), 0.0, 0.0]
    _parts(spec, ee, g.ee_geoms, prefix)
    _parts(spec, ee, g.ee_sites, prefix, site=True)
    rod_eye = None
    if eye is not None:
        rod_eye = ee.add_body(name=prefix + ROD_EYE)
        set_inertial(rod_eye, m_eye, [eye.inertia] * 3)
        rod_eye.add_joint(default=spec.find_default("rod_eye"), name=prefix + PIN_AXIAL_JOINT, axis=list(eye.axis))
        rod_eye.add_site(default=sea, name=prefix + ROD_END_SITE, pos=[float(eye.rod), 0.0, 0.0])
    return SEABodies(housing, rotor, nut, ee, rod_eye)
