"""``seasim import-urdf``: any URDF + a list of joints -> MJCF with an SEA on each joint.

Meshes the URDF references are resolved relative to the URDF's folder (``package://NAME/``
prefixes are stripped); resolved STL/OBJ meshes are copied next to the MJCF, the others
are replaced by a small box at the geom's pose, with a warning naming the geom and file.
Everything is checked and compiled in memory first: a bad URDF writes nothing.
"""

from __future__ import annotations

import sys
from dataclasses import dataclass
from pathlib import Path

import mujoco
import numpy as np

from ..atomic import write_bytes, write_text
from ..errors import SeasimError, check
from .builder import ExoOptions, build, scene_xml
from .mount import auto_mounts
from .urdf import load_urdf

__all__ = ["import_urdf", "ImportResult"]

MESH_TYPES = (".stl", ".obj", ".msh")


@dataclass(frozen=True)
class ImportResult:
    files: tuple
    """Paths written."""
    warnings: tuple
    """One line per mesh replaced by a primitive."""
    model: mujoco.MjModel
    """The compiled scene."""


def _resolve(source_dir: str | None, filename: str) -> Path | None:
    if source_dir is None or not filename:
        return None
    name = filename
    if name.startswith("package://"):
        name = name[len("package://"):].split("/", 1)[-1]
    elif name.startswith("file://"):
        name = name[len("file://"):]
    p = Path(name)
    for cand in ([p] if p.is_absolute() else [Path(source_dir) / p, Path(source_dir).parent / p]):
        if cand.is_file():
            return cand
    return None


def import_urdf(urdf_path, joints, out_dir, base_height: float = 1.0, warn=None) -> ImportResult:
    """Build ``urdf_path`` with SEAs on ``joints`` and write ``robot.xml`` + ``scene.xml`` into ``out_dir``."""
    warn = warn or (lambda msg: print(f"seasim: warning: {msg}", file=sys.stderr))
    kin = load_urdf(urdf_path)
    check(len(joints) >= 1, "--sea", joints, "at least one joint name")
    mounts = auto_mounts(kin, joints)
    meshes, primitives, assets, notes = {}, {}, {}, []
    for link in kin.links.values():
        for g in link.geoms:
            if g.kind != "mesh":
                continue
            path = _resolve(kin.source_dir, g.mesh_file)
            if path is not None and path.suffix.lower() in MESH_TYPES:
                rel = f"meshes/{path.name}"
                meshes[g.name] = rel
                assets[rel] = path.read_bytes()
            else:
                cls = "sole" if g.collision else "visual"
                primitives[g.name] = (f'<geom name="{g.name}" class="{cls}" type="box" size="0.025 0.025 0.025" '
                                      f'pos="{" ".join(repr(float(x)) for x in g.pos)}"/>')
                notes.append(f"mesh {g.mesh_file!r} of geom {g.name!r} (link {link.name!r}) not found or not "
                             f"STL/OBJ: replaced by a 5 cm box")
    exo = build(kin, mounts, ExoOptions(base_height=base_height, name=kin.name))
    scene = scene_xml("robot.xml")
    try:
        model = mujoco.MjModel.from_xml_string(scene, {"robot.xml": exo.xml.encode(), **assets})
    except ValueError as exc:
        raise SeasimError("urdf", str(urdf_path), f"a robot MuJoCo compiles ({exc})") from None
    data = mujoco.MjData(model)
    mujoco.mj_step(model, data, 100)
    bad = [mujoco.mjtWarning(i).name for i, w in enumerate(data.warning) if w.number]
    check(not bad and np.all(np.isfinite(data.qacc)), "urdf", str(urdf_path),
          f"a robot that steps without MuJoCo warnings (got {bad})")
    for n in notes:
        warn(n)
    out = Path(out_dir)
    files = [write_text(out / "robot.xml", exo.xml), write_text(out / "scene.xml", scene)]
    for rel, data_bytes in assets.items():
        files.append(write_bytes(out / rel, data_bytes))
    return ImportResult(tuple(files), tuple(notes), model)
