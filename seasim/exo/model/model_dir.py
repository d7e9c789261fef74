"""An ``import-urdf`` output folder as a model the exo scenarios run (``--model DIR``).

The folder holds ``scene.xml`` / ``robot.xml`` / ``meshes/`` (the compiled model), ``source.urdf``
(the URDF as imported) and ``seasim.json``: the SEA joints, their mounts and parameters, the joint
ranges, the base, and the gait roles (which SEA joint is ``hip_l``, ``knee_r``, ...). The
:class:`~seasim.exo.model.options.ExoModel` (mounts, r(q), nut offsets) is rebuilt from those, the
model is compiled from ``scene.xml``, and its ``qpos0`` is set to the ``home`` keyframe so that
:func:`~seasim.exo.model.poses.pose_qpos` starts from a pose inside every joint range.
"""

from __future__ import annotations

import json
from pathlib import Path

import mujoco

from ...errors import SeasimError, check
from ...model.names import GAIT_ROLES
from ...params import SEAParams
from ...urdf.importer import FORMAT, with_ranges
from ...urdf.mount import SEAMount
from ...urdf.reader import load_urdf
from .build import build
from .options import ExoOptions

__all__ = ["load_model_dir", "gait_seas"]


def _meta(folder: Path) -> dict:
    path = folder / "seasim.json"
    check(
        folder.is_dir() and path.is_file(),
        "--model",
        str(folder),
        "a folder written by seasim import-urdf (with seasim.json)",
    )
    try:
        meta = json.loads(path.read_text())
    except (OSError, UnicodeDecodeError, json.JSONDecodeError) as exc:
        raise SeasimError("--model", str(path), f"a readable seasim.json ({exc})") from None
    check(
        isinstance(meta, dict) and meta.get("format") == FORMAT,
        "--model",
        str(path),
        f"a seasim.json of format {FORMAT!r} (re-run import-urdf)",
    )
    return meta


def load_model_dir(folder, roles_order: bool = False):
    """``(model, exo, meta)`` of the import folder ``folder``.

    ``roles_order``: order the SEAs by gait role (:data:`~seasim.model.names.GAIT_ROLES`) instead
    of the import's ``--sea`` order (every role must then be mapped).
    """
    folder = Path(folder)
    meta = _meta(folder)
    try:
        kin = load_urdf(folder / meta["urdf"])
        kin = with_ranges(kin, {j: tuple(v) for j, v in meta["ranges_deg"].items()})
        mounts = {
            m["joint"]: SEAMount(m["joint"], tuple(m["proximal"]), tuple(m["distal"]), SEAParams.from_dict(m["params"]))
            for m in meta["mounts"]
        }
        order = gait_seas(meta, folder) if roles_order else list(meta["seas"])
        exo = build(
            kin,
            [mounts[j] for j in order],
            ExoOptions(base_height=float(meta["base_height_m"]), base=meta["base"], name=kin.name),
        )
    except (KeyError, TypeError, ValueError) as exc:
        if isinstance(exc, SeasimError):
            raise
        raise SeasimError("--model", str(folder / "seasim.json"), f"a complete seasim.json ({exc!r})") from None
    try:
        model = mujoco.MjModel.from_xml_path(str(folder / meta["scene"]))
    except ValueError as exc:
        raise SeasimError("--model", str(folder / meta["scene"]), f"a scene MuJoCo compiles ({exc})") from None
    if model.nkey:
        model.qpos0[:] = model.key_qpos[0]
    return model, exo, meta


def gait_seas(meta: dict, folder) -> list:
    """The SEA joints in gait-role order; one-line error naming the roles the import did not map."""
    roles = meta.get("roles", {})
    missing = [r for r in GAIT_ROLES if r not in roles]
    check(
        not missing,
        "--model",
        str(folder),
        f"an import whose SEAs cover the gait roles {', '.join(GAIT_ROLES)} (missing: {', '.join(missing)}); "
        "give them with import-urdf --role ROLE=JOINT",
    )
    return [roles[r] for r in GAIT_ROLES]
