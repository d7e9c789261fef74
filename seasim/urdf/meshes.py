"""URDF meshes -> MJCF mesh assets: resolution, confinement to the robot's package, conversion.

Resolution of a mesh ``filename``:

- ``package://NAME/rest``: NAME is looked up in the declared package paths (``--package-path``),
  ``ROS_PACKAGE_PATH`` (``DIR``, ``DIR/NAME``, ``DIR/*/NAME``), ``AMENT_PREFIX_PATH``
  (``PREFIX/share/NAME``), then the folders above the URDF (an ancestor called NAME, or a sibling
  ``NAME/`` with a ``package.xml``), and last ``rest`` under the URDF's package root (URDFs
  exported with a package name their folder does not have);
- a relative path: from the URDF's folder; ``file://`` and absolute paths as they are.

Confinement: the resolved file (symlinks followed) must lie inside the URDF's folder, its
package root (the nearest folder above it with a ``package.xml``, else the folder above the
URDF's), the package folder it was found through, or a declared package path. A file outside
is refused, naming the mesh and the option that allows it (``allow_outside``), never read.

Conversion: every file (STL, OBJ, DAE and whatever else trimesh reads) is loaded from its bytes
(no referenced files are opened), scaled (a negative scale mirrors; trimesh keeps the faces
outward) and written as one binary STL per (file, scale): the MJCF's ``<mesh>`` assets. A mesh
that is missing or unreadable becomes the promised primitive: a box sized from the link's
inertia (the box of the same mass and principal moments, at the COM) or 5 cm at the geom's
pose, with one summary warning.
"""

from __future__ import annotations

import io
import os
import re
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from ..errors import SeasimError, check
from .kinematics import GeomInfo

__all__ = [
    "MeshOptions",
    "MeshPlan",
    "plan_meshes",
    "resolve_mesh",
    "package_root",
    "MAX_MESH_BYTES",
    "mesh_geom_count",
]

MAX_MESH_BYTES = 64 * 2**20
"""Largest mesh file read, bytes."""
_PACKAGE_NAME = re.compile(r"^[A-Za-z0-9][A-Za-z0-9_.-]*$")
_FALLBACK_BOX = 0.05
"""Edge of the stand-in box when nothing is known about the link's size, m."""


@dataclass(frozen=True)
class MeshOptions:
    """Where meshes may come from."""

    package_paths: tuple = ()
    """Declared package folders (``--package-path``): a package itself or a folder of packages."""
    use_env: bool = True
    """Also search ``ROS_PACKAGE_PATH`` and ``AMENT_PREFIX_PATH``."""
    allow_outside: bool = False
    """Read mesh files outside the robot's package and the declared paths."""


@dataclass
class MeshPlan:
    """What the builder needs: geoms -> assets, assets -> files, stand-ins for missing meshes."""

    meshes: dict = field(default_factory=dict)
    """Geom name -> mesh asset name."""
    assets: dict = field(default_factory=dict)
    """Asset name -> (file name relative to the MJCF, None)."""
    files: dict = field(default_factory=dict)
    """File name relative to the MJCF -> binary STL bytes."""
    primitives: dict = field(default_factory=dict)
    """Geom name -> stand-in box (:class:`~seasim.urdf.kinematics.GeomInfo`)."""
    missing: list = field(default_factory=list)
    """(geom, link, filename, why) of each mesh replaced by a box."""

    def summary(self) -> str | None:
        """One warning line for all the stand-ins (None when every mesh was found)."""
        if not self.missing:
            return None
        first = self.missing[0]
        files = sorted({m[2] for m in self.missing})
        return (
            f"{len(self.missing)} mesh geom(s) ({len(files)} file(s)) not found or unreadable, replaced by "
            f"boxes sized from the link inertia (5 cm when unknown); first: {first[2]!r} of link {first[1]!r} "
            f"({first[3]}); give --package-path DIR or set ROS_PACKAGE_PATH"
        )


def package_root(urdf_dir: Path) -> Path:
    """The nearest folder at or above ``urdf_dir`` (3 levels) with a ``package.xml``, else its parent."""
    for a in [urdf_dir, *list(urdf_dir.parents)[:3]]:
        if (a / "package.xml").is_file():
            return a
    return urdf_dir.parent


def _env_dirs(opts: MeshOptions) -> list:
    out = [Path(p) for p in opts.package_paths]
    if opts.use_env:
        out += [Path(p) for p in os.environ.get("ROS_PACKAGE_PATH", "").split(os.pathsep) if p]
        out += [Path(p) / "share" for p in os.environ.get("AMENT_PREFIX_PATH", "").split(os.pathsep) if p]
    return out


def _find_package(name: str, urdf_dir: Path, opts: MeshOptions) -> Path | None:
    if not _PACKAGE_NAME.match(name):
        return None  # "..", "." and other non-names are no package (and no way up)
    for d in _env_dirs(opts):
        for cand in (d if d.name == name else None, d / name):
            if cand is not None and cand.is_dir():
                return cand
        for cand in sorted(d.glob(f"*/{name}")) if d.is_dir() else []:
            if cand.is_dir():
                return cand
    for a in [urdf_dir, *list(urdf_dir.parents)[:3]]:
        if a.name == name:
            return a
        if (a / name / "package.xml").is_file():
            return a / name
    return None


def _inside(path: Path, roots) -> bool:
    return any(path == r or r in path.parents for r in roots)


def resolve_mesh(filename: str, urdf_dir: Path | None, opts: MeshOptions = MeshOptions()) -> Path | None:
    """The file ``filename`` names (None: not found); :class:`SeasimError` if it leaves the package."""
    if urdf_dir is None or not filename:
        return None
    urdf_dir = Path(urdf_dir).resolve()
    pkg_root = package_root(urdf_dir)
    roots = [urdf_dir, pkg_root] + [Path(p).resolve() for p in opts.package_paths]
    cands = []
    m = re.match(r"^package://([^/]+)/(.*)$", filename)
    if m:
        pkg = _find_package(m.group(1), urdf_dir, opts)
        if pkg is not None:
            roots.append(pkg.resolve())
            cands.append(pkg / m.group(2))
        cands.append(pkg_root / m.group(2))
    elif filename.startswith("file://"):
        cands.append(Path(filename[len("file://") :]))
    else:
        p = Path(filename)
        cands.append(p if p.is_absolute() else urdf_dir / p)
    for cand in cands:
        if cand.is_file():
            real = cand.resolve()
            check(
                opts.allow_outside or _inside(real, roots),
                "urdf mesh",
                filename,
                "a file inside the robot's package (the URDF's folder, the package root above it, declared "
                "--package-path folders); pass --allow-outside-package to read files elsewhere",
            )
            return real
    return None


class _NoFiles:
    """A trimesh resolver that opens nothing: a mesh's textures and referenced files are not read."""

    def get(self, name):
        raise FileNotFoundError(name)

    def namespaced(self, namespace):
        return self


def _load_stl(data: bytes, suffix: str, scale) -> bytes:
    import logging

    import trimesh

    log = logging.getLogger("trimesh")
    level = log.level
    log.setLevel(logging.CRITICAL)  # a texture it may not read is logged with a traceback
    try:
        loaded = trimesh.load(
            io.BytesIO(data), file_type=suffix.lstrip(".").lower(), force="mesh", process=False, resolver=_NoFiles()
        )
    finally:
        log.setLevel(level)
    check(isinstance(loaded, trimesh.Trimesh) and len(loaded.faces) > 0, "mesh", suffix, "a mesh with faces")
    mesh = loaded.copy()
    S = np.eye(4)
    S[:3, :3] = np.diag(np.asarray(scale, float))
    mesh.apply_transform(S)
    return mesh.export(file_type="stl")


def _stand_in(g, link):
    """A box for a missing mesh: the link's inertia box at its COM, or 5 cm at the geom's pose."""
    I = np.asarray(link.inertia, float)
    if link.mass > 0 and I.any():
        ev = np.clip(np.linalg.eigvalsh(0.5 * (I + I.T)), 0.0, None)
        d = np.diag(I) if np.allclose(I, np.diag(np.diag(I))) else np.sort(ev)
        sq = 6.0 / link.mass * np.array([d[1] + d[2] - d[0], d[0] + d[2] - d[1], d[0] + d[1] - d[2]])
        size = tuple(float(x) for x in np.clip(np.sqrt(np.clip(sq, 0.0, None)), 0.01, 2.0))
        return GeomInfo(g.name, "box", size, tuple(link.com), (1.0, 0.0, 0.0, 0.0), g.collision)
    return GeomInfo(g.name, "box", (_FALLBACK_BOX,) * 3, g.pos, g.quat, g.collision)


def _asset_name(path: Path, taken: set) -> str:
    base = re.sub(r"[^A-Za-z0-9_]", "_", path.stem) or "mesh"
    name, k = base, 1
    while name in taken:
        name, k = f"{base}_{k}", k + 1
    return name


def plan_meshes(kin, opts: MeshOptions = MeshOptions()) -> MeshPlan:
    """Resolve, confine and convert every mesh geom of ``kin``; stand-ins for the rest."""
    plan = MeshPlan()
    by_key: dict = {}
    urdf_dir = Path(kin.source_dir) if kin.source_dir else None
    for link in kin.links.values():
        for g in link.geoms:
            if g.kind != "mesh":
                continue
            path = resolve_mesh(g.mesh_file, urdf_dir, opts)
            why = "not found"
            if path is not None:
                key = (str(path), tuple(g.size))
                if key not in by_key:
                    try:
                        size = path.stat().st_size
                        check(
                            size <= MAX_MESH_BYTES,
                            "urdf mesh",
                            g.mesh_file,
                            f"a file of at most {MAX_MESH_BYTES} bytes",
                        )
                        stl = _load_stl(path.read_bytes(), path.suffix or ".stl", g.size)
                        name = _asset_name(path, set(plan.assets))
                        rel = f"meshes/{name}.stl"
                        plan.assets[name], plan.files[rel] = (rel, None), stl
                        by_key[key] = name
                    except SeasimError as exc:
                        if exc.field == "urdf mesh":
                            raise
                        by_key[key] = None
                    except Exception as exc:  # trimesh / pycollada raise many types on a bad file
                        by_key[key] = None
                        why = f"unreadable: {type(exc).__name__}"
                if by_key[key] is not None:
                    plan.meshes[g.name] = by_key[key]
                    continue
                why = why if why != "not found" else "unreadable"
            plan.primitives[g.name] = _stand_in(g, link)
            plan.missing.append((g.name, link.name, g.mesh_file, why))
    return plan


def mesh_geom_count(kin) -> int:
    """Mesh geoms the URDF declares (after frame links were merged)."""
    return sum(1 for link in kin.links.values() for g in link.geoms if g.kind == "mesh")
