"""MJCF text that reaches the exo from outside: the URDF's ``<mujoco>`` block, read by MuJoCo on its own.

A pass-through section (``<equality>``, ``<contact>``, ``<tendon>``, checked by
:func:`seasim.urdf.raw.mujoco_block`) is parsed by :meth:`mujoco.MjSpec.from_string` as a
model of its own, and its elements are copied attribute by attribute into the exo's spec: the
text is never pasted into the exo's text, so it cannot become markup there, and what MuJoCo
cannot parse is a one-line error naming the section. A tendon's wrap targets, which an uncompiled
spec does not resolve, are read from the section's own XML element (ElementTree, reading only)
and given to ``wrap_joint``/``wrap_site``/``wrap_geom``/``wrap_pulley`` as names.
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
        why = " ".join(str(exc).split())  # MuJoCo's message spans lines: one line
        raise SeasimError("urdf <mujoco> block", root[0].tag, f"a section MuJoCo reads ({why})") from None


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
    elements = [el for el in ET.fromstring(text) if el.tag in _TENDON_TAGS]
    if len(elements) != len(src.tendons):
        raise SeasimError("urdf <mujoco><tendon>", len(elements), "fixed and spatial tendons only")
    for t, el in zip(src.tendons, elements):
        _copy_tendon(t, el, spec.add_tendon())


_TENDON_TAGS = ("fixed", "spatial")
_WRAPS = {
    "joint": mujoco.mjtWrap.mjWRAP_JOINT,
    "site": mujoco.mjtWrap.mjWRAP_SITE,
    "geom": (mujoco.mjtWrap.mjWRAP_SPHERE, mujoco.mjtWrap.mjWRAP_CYLINDER),
    "pulley": mujoco.mjtWrap.mjWRAP_PULLEY,
}


def _target(el, attr: str, tendon: str) -> str:
    """The wrap target named by ``el``'s attribute ``attr`` (a name, never markup)."""
    name = el.get(attr)
    if not name:
        raise SeasimError(f"urdf <mujoco><tendon> {tendon!r} <{el.tag}>", attr, f"a {attr} attribute naming the target")
    return name


def _copy_tendon(src, el, dst) -> None:
    """Tendon ``src`` (parsed by MuJoCo: attributes, wrap kinds, coefficients) with the wrap targets of its
    XML element ``el``, rebuilt through the spec's ``wrap_*`` calls.

    An uncompiled :class:`mujoco.MjSpec` parsed from text does not resolve its wrap targets
    (``target`` is None), so their names are read from the element itself, in the same order.
    """
    _copy(src, dst, _TENDON)
    label = src.name or "tendon"
    wraps = [w for w in el if isinstance(w.tag, str)]
    if len(wraps) != len(src.path):
        raise SeasimError(
            f"urdf <mujoco><tendon> {label!r}", [w.tag for w in wraps], "joint, site, geom and pulley wraps"
        )
    for w, x in zip(src.path, wraps):
        kind = _WRAPS.get(x.tag)
        if kind is None or (w.type not in kind if isinstance(kind, tuple) else w.type != kind):
            raise SeasimError(f"urdf <mujoco><tendon> {label!r} wrap", f"<{x.tag}>", "joint, site, geom or pulley")
        if x.tag == "joint":
            dst.wrap_joint(_target(x, "joint", label), float(w.coef))
        elif x.tag == "site":
            dst.wrap_site(_target(x, "site", label))
        elif x.tag == "geom":
            dst.wrap_geom(_target(x, "geom", label), x.get("sidesite") or "")
        else:
            dst.wrap_pulley(float(w.divisor))
