"""MJCF text that reaches the exo from outside: the URDF's ``<mujoco>`` block, read by MuJoCo on its own.

A pass-through section (``<equality>``, ``<contact>``, ``<tendon>``, checked by
:func:`seasim.urdf.raw.mujoco_block`) is parsed by :meth:`mujoco.MjSpec.from_string` as a
model of its own, and its elements are copied attribute by attribute into the exo's spec: the
text is never pasted into the exo's text, so it cannot become markup there, and what MuJoCo
cannot parse is a one-line error naming the section.
"""

from __future__ import annotations

import xml.etree.ElementTree as ET

import mujoco

from ..errors import SeasimError
from ..model import mat2quat

__all__ = ["add_passthrough", "mat2quat"]

_EQUALITY = ("name", "type", "objtype", "name1", "name2", "data", "solref", "solimp", "active")
_EXCLUDE = ("name", "bodyname1", "bodyname2")
_PAIR = ("name", "geomname1", "geomname2", "condim", "friction", "solref", "solreffriction", "solimp", "gap", "margin")
_TENDON = (
    "name",
    "stiffness",
    "damping",
    "springlength",
    "frictionloss",
    "armature",
    "limited",
    "range",
    "margin",
    "solref_limit",
    "solimp_limit",
    "solref_friction",
    "solimp_friction",
    "width",
    "rgba",
    "group",
)


def _copy(src, dst, fields) -> None:
    for f in fields:
        setattr(dst, f, getattr(src, f))


def _section(text: str) -> mujoco.MjSpec:
    """``text`` (one section element) parsed as a model of its own."""
    root = ET.Element("mujoco", {"model": "passthrough"})
    root.append(ET.fromstring(text))
    try:
        return mujoco.MjSpec.from_string(ET.tostring(root, encoding="unicode"))
    except ValueError as exc:
        raise SeasimError("urdf <mujoco> block", root[0].tag, f"a section MuJoCo reads ({exc})") from None


def add_passthrough(spec: mujoco.MjSpec, text: str) -> None:
    """Copy the equalities, contact pairs and excludes, and tendons of section ``text`` into ``spec``.

    Parameters
    ----------
    spec : mujoco.MjSpec
    text : str
        One ``<equality>``, ``<contact>`` or ``<tendon>`` element of the URDF's ``<mujoco>`` block.
    """
    src = _section(text)
    for e in src.equalities:
        _copy(e, spec.add_equality(), _EQUALITY)
    for p in src.pairs:
        _copy(p, spec.add_pair(), _PAIR)
    for x in src.excludes:
        _copy(x, spec.add_exclude(), _EXCLUDE)
    for t in src.tendons:
        _copy_tendon(t, spec.add_tendon())


def _copy_tendon(src, dst) -> None:
    _copy(src, dst, _TENDON)
    for w in src.path:
        if w.target is None:  # a parsed, uncompiled spec does not name its wrap targets
            raise SeasimError(
                "urdf <mujoco><tendon>",
                src.name or "tendon",
                "equality and contact sections (tendon pass-through is not supported by the MjSpec builder)",
            )
        if w.type == mujoco.mjtWrap.mjWRAP_JOINT:
            dst.wrap_joint(w.target.name, w.coef)
        else:
            dst.wrap_site(w.target.name)
