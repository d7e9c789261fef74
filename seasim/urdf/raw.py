"""Checks on the raw URDF XML, before yourdfpy reads it, so every message names the element.

- unexpanded xacro (``${...}``, ``$(...)``, ``<xacro:...>``) is recognised and named, and expanded
  when the ``xacro`` package is installed and asked for;
- names: any non-empty name without control characters (MuJoCo accepts ``/``, spaces, ...);
  unique link and joint names; joint types seasim builds; links that exist;
- numbers: every numeric attribute seasim reads is finite and within a physical bound (a limit
  of ``inf`` or an inertia of ``1e308`` is refused, not passed to numpy or MuJoCo);
- the ``<mujoco>`` extension block: ``<compiler>`` (read by MuJoCo's own URDF importer: seasim
  resolves meshes itself, so it is noted and not needed), and ``<equality>``, ``<contact>``,
  ``<tendon>`` sections passed through to the MJCF; anything else is refused with a message.
"""

from __future__ import annotations

import math
import re
import xml.etree.ElementTree as ET

from ..errors import SeasimError, check

__all__ = ["JOINT_TYPES", "xacro_marker", "expand_xacro", "check_raw", "mujoco_block", "ignored_tags", "PASSTHROUGH"]

JOINT_TYPES = ("revolute", "continuous", "prismatic", "fixed", "floating")
"""URDF joint types seasim builds (``floating`` only from a ``world`` root; ``planar`` is refused)."""

PASSTHROUGH = ("equality", "contact", "tendon")
"""``<mujoco>`` children copied into the MJCF as they are."""

_BOUNDS = {  # attribute -> (lowest, highest, what) ; checked on every element that carries it
    "xyz": (-1e3, 1e3, "finite numbers within +-1000 m"),
    "rpy": (-1e3, 1e3, "finite angles within +-1000 rad"),
    "value": (0.0, 1e5, "a finite mass in [0, 1e5] kg"),
    "lower": (-1e3, 1e3, "a finite limit within +-1000 (rad or m)"),
    "upper": (-1e3, 1e3, "a finite limit within +-1000 (rad or m)"),
    "size": (1e-9, 1e3, "finite sizes in (0, 1000] m"),
    "radius": (1e-9, 1e3, "a finite radius in (0, 1000] m"),
    "length": (1e-9, 1e3, "a finite length in (0, 1000] m"),
    "scale": (-1e3, 1e3, "finite non-zero scale factors within +-1000"),
    "multiplier": (-1e3, 1e3, "a finite multiplier within +-1000"),
    "offset": (-1e3, 1e3, "a finite offset within +-1000 (rad or m)"),
}
for _k in ("ixx", "ixy", "ixz", "iyy", "iyz", "izz"):
    _BOUNDS[_k] = (-1e5, 1e5, "a finite inertia within +-1e5 kg m^2")
URDF_TAGS = ("link", "joint", "material", "mujoco")
"""``<robot>`` children seasim reads; any other (``<gazebo>``, ``<transmission>``, ``<ros2_control>``, ...) is noted."""
_COMMENT = re.compile(r"<!--.*?-->", re.S)
_XACRO = re.compile(r"\$\{[^}]*\}|\$\([^)]*\)|<xacro:[A-Za-z_]+")


def xacro_marker(text: str) -> str | None:
    """The first unexpanded xacro construct in ``text`` outside comments (None: plain URDF)."""
    m = _XACRO.search(_COMMENT.sub("", text))
    return m.group(0) if m else None


def expand_xacro(path) -> str:
    """Expand a xacro file with the ``xacro`` package (``pip install xacro``)."""
    try:
        import xacro
    except ImportError:
        raise SeasimError(
            "--xacro",
            str(path),
            "the xacro package installed (pip install xacro), or a URDF expanded beforehand: xacro FILE > robot.urdf",
        ) from None
    try:
        return xacro.process_file(str(path)).toprettyxml(indent="  ")
    except Exception as exc:  # xacro raises its own XacroException and others
        raise SeasimError("--xacro", str(path), f"a xacro file the xacro package expands ({exc})") from None


def _name_ok(name) -> bool:
    return isinstance(name, str) and name.strip() != "" and all(c.isprintable() for c in name)


def _owner(parents: dict, el) -> str:
    """'joint 'knee'' / 'link 'thigh'': the nearest named link or joint above ``el``."""
    while el is not None:
        if el.tag in ("link", "joint") and el.get("name"):
            return f"{el.tag} {el.get('name')!r}"
        el = parents.get(el)
    return "robot"


def _check_numbers(root) -> None:
    parents = {c: p for p in root.iter() for c in p}
    for el in root.iter():
        if el.tag in ("mujoco", "gazebo", "transmission") or any(
            a.tag in ("mujoco", "gazebo", "transmission") for a in _ancestors(parents, el)
        ):
            continue
        for attr, (lo, hi, what) in _BOUNDS.items():
            text = el.get(attr)
            if text is None or (attr == "value" and el.tag != "mass") or (attr == "length" and el.tag != "cylinder"):
                continue
            try:
                vals = [float(x) for x in text.split()]
            except ValueError:
                raise SeasimError(f"urdf {_owner(parents, el)} <{el.tag} {attr}>", text, what) from None
            ok = bool(vals) and all(math.isfinite(v) and lo <= v <= hi for v in vals)
            if attr == "scale":
                ok = ok and all(v != 0 for v in vals)
            check(ok, f"urdf {_owner(parents, el)} <{el.tag} {attr}>", text, what)


def _ancestors(parents, el):
    el = parents.get(el)
    while el is not None:
        yield el
        el = parents.get(el)


def check_raw(root, label: str) -> None:
    """Names, references, joint types and numbers of the parsed URDF ``root``."""
    check(root.tag == "robot", "urdf root element", root.tag, "<robot>")
    link_names = [e.get("name") for e in root.findall("link")]
    for n in link_names:
        check(_name_ok(n), "urdf link name", n, "a non-empty name without control characters")
    check(
        len(set(link_names)) == len(link_names),
        "urdf links",
        sorted({n for n in link_names if link_names.count(n) > 1}),
        "unique link names",
    )
    check(len(link_names) >= 1, "urdf links", link_names, "at least one <link>")
    joint_names = [e.get("name") for e in root.findall("joint")]
    check(
        len(set(joint_names)) == len(joint_names),
        "urdf joints",
        sorted({n for n in joint_names if joint_names.count(n) > 1}),
        "unique joint names",
    )
    names = set(link_names)
    for e in root.findall("joint"):
        jn = e.get("name")
        check(_name_ok(jn), "urdf joint name", jn, "a non-empty name without control characters")
        jt = e.get("type")
        check(jt in JOINT_TYPES, f"urdf joint {jn!r} type", jt, "one of " + ", ".join(JOINT_TYPES))
        for tag in ("parent", "child"):
            el = e.find(tag)
            ref = el.get("link") if el is not None else None
            check(ref in names, f"urdf joint {jn!r} {tag}", ref, "the name of a <link> in the file")
        mimic = e.find("mimic")
        if mimic is not None:
            check(
                mimic.get("joint") in joint_names,
                f"urdf joint {jn!r} mimic",
                mimic.get("joint"),
                "the name of a <joint> in the file",
            )
    _check_numbers(root)


def mujoco_block(root) -> tuple[tuple, tuple]:
    """(sections to pass through as XML text, notes) from the URDF's ``<mujoco>`` elements."""
    extra, notes = [], []
    for block in root.findall("mujoco"):
        for child in block:
            if not isinstance(child.tag, str):
                continue  # a comment
            if child.tag == "compiler":
                notes.append(
                    f"<mujoco><compiler {' '.join(sorted(child.attrib))}> is for MuJoCo's own URDF "
                    "importer; seasim resolves meshes and inertias itself and does not need it"
                )
                continue
            check(
                child.tag in PASSTHROUGH,
                "urdf <mujoco> child",
                f"<{child.tag}>",
                "compiler (not needed), or " + ", ".join(PASSTHROUGH) + " sections (copied into the MJCF)",
            )
            files = [el.tag for el in child.iter() if "file" in el.attrib]
            check(not files, f"urdf <mujoco><{child.tag}>", files, "elements without a file attribute")
            extra.append(ET.tostring(child, encoding="unicode"))
    return tuple(extra), tuple(notes)


def ignored_tags(root) -> str | None:
    """One note naming the ``<robot>`` children seasim does not simulate (Gazebo, ROS control, ...), or None."""
    counts: dict = {}
    for child in root:
        if isinstance(child.tag, str) and child.tag not in URDF_TAGS:
            counts[child.tag] = counts.get(child.tag, 0) + 1
    if not counts:
        return None
    found = ", ".join(f"<{t}> x{n}" for t, n in sorted(counts.items()))
    return f"ignored (not simulated; Gazebo, ROS control and other tool tags): {found}"
