"""``seasim import-urdf``: any URDF + a list of joints -> an MJCF with an SEA on each joint.

The steps, each with a one-line error naming the field at fault:

1. load the URDF (:mod:`.reader`: xacro, names, numbers, ``world`` root, frame links, mimic,
   ``<mujoco>`` block);
2. joint ranges: the URDF's (a continuous joint's own limit when present), or ``--range``;
3. mounts scaled to the robot (:func:`~seasim.urdf.mount.auto_mounts`), or ``--mount``, the SEA
   from ``--sea-params``; both pins checked to lie on their links;
4. meshes resolved inside the robot's package and converted (:mod:`.meshes`), stand-in boxes for
   the missing ones (one summary warning);
5. the base (``--base bws|fixed|free``) at the height where the lowest geom clears the floor by
   ``clearance`` (:mod:`.floor`), checked at the start pose;
6. compiled and stepped 0.1 s unpowered in memory: no MuJoCo warning, no energy gain.

Only then are ``robot.xml``, ``scene.xml``, ``meshes/*.stl``, ``source.urdf`` and ``seasim.json``
(what the exo scenarios' ``--model DIR`` reads, :mod:`seasim.exo.model.model_dir`) written, atomically.
"""

from __future__ import annotations

import dataclasses
import math
import sys
from dataclasses import dataclass, field
from pathlib import Path

import mujoco
import numpy as np

from ..atomic import write_bytes, write_json, write_text
from ..drive.params_file import load_sea_joints
from ..errors import SeasimError, check
from ..model import add_home_key, spec_text
from ..model.names import GAIT_ROLES
from .floor import auto_height, check_above_floor, lowest_point
from .meshes import MeshOptions, mesh_geom_count, plan_meshes
from .mount import auto_mounts, check_on_links
from .mount_search import place_all
from .raw import expand_xacro, xacro_marker
from .reader import load_urdf
from .robot import RobotModel, RobotOptions, build_robot
from .scene import pose_qpos, scene_spec, scene_xml
from .tree import BASES

__all__ = [
    "import_urdf",
    "ImportResult",
    "ImportOptions",
    "prepare",
    "base_of",
    "home_qpos",
    "with_ranges",
    "FORMAT",
]

FORMAT = "seasim-import/1"
"""``seasim.json`` format tag."""
AUTO = "auto"
"""``--mount`` / ``--base-height`` value asking for the computed choice (the default)."""
_CHECK_S = 0.1
"""Unpowered settling run of the import check, s."""


@dataclass(frozen=True)
class ImportOptions:
    """What ``seasim import-urdf`` does with a URDF."""

    sea: tuple
    """Joints (revolute or continuous) that get an SEA."""
    ranges: dict = field(default_factory=dict)
    """Joint -> (lo, hi), deg: the range the SEA must cover (overrides the URDF limit)."""
    mounts: dict = field(default_factory=dict)
    """Joint -> (rho, housing, lateral), m: rod-pin and housing-pin distances from the joint, offset along it
    (the scaled rule, :func:`~seasim.urdf.mount.auto_mounts`); a joint not named (or ``"auto"``): pins searched
    on the links (:mod:`~seasim.urdf.mount_search`)."""
    sea_params: str | None = None
    """SEA parameter file (:mod:`seasim.drive.params_file`: ``[sea]``, ``[joint.NAME]``); None: the paper's SEA."""
    base: str | None = None
    """``bws``, ``fixed`` or ``free``; None: ``fixed``/``free`` as a ``world`` root says, else ``bws``."""
    base_height: float | str | None = None
    """Root height added to the URDF's root pose, m; None or ``"auto"``: computed so the lowest geom clears
    the floor by ``clearance`` at the start pose (0 when a ``world`` root link placed the robot above it)."""
    clearance: float = 0.001
    """Gap between the lowest geom and the floor when the height is computed, m."""
    package_paths: tuple = ()
    """Declared package folders for ``package://`` meshes."""
    allow_outside_package: bool = False
    """Read mesh files outside the robot's package and the declared paths."""
    xacro: bool = False
    """Expand an unexpanded xacro file (needs the ``xacro`` package)."""
    roles: dict = field(default_factory=dict)
    """Gait role (:data:`seasim.model.names.GAIT_ROLES`) -> SEA joint, for exo_gait ``--model``; default: SEAs named by role."""

    def validate(self) -> "ImportOptions":
        check(len(self.sea) >= 1, "--sea", list(self.sea), "at least one joint name")
        check(len(set(self.sea)) == len(self.sea), "--sea", list(self.sea), "each joint once")
        for j, (lo, hi) in self.ranges.items():
            check(
                all(isinstance(v, (int, float)) and math.isfinite(v) for v in (lo, hi)) and -360 <= lo < hi <= 360,
                f"--range {j}",
                f"{lo}:{hi}",
                "LO:HI in degrees, -360 <= LO < HI <= 360",
            )
        for j, geo in self.mounts.items():
            check(
                geo == AUTO
                or len(geo) == 3
                and all(isinstance(v, (int, float)) and math.isfinite(v) for v in geo)
                and 0.005 <= geo[0] <= 1.0
                and 0.05 <= geo[1] <= 2.0
                and abs(geo[2]) <= 1.0,
                f"--mount {j}",
                geo,
                "auto, or rho,housing,lateral in m: rho in [0.005, 1], housing in [0.05, 2], |lateral| <= 1",
            )
        check(self.base is None or self.base in BASES, "--base", self.base, "one of " + ", ".join(BASES))
        check(
            self.base_height is None
            or self.base_height == AUTO
            or (
                isinstance(self.base_height, (int, float))
                and math.isfinite(self.base_height)
                and -3 <= self.base_height <= 3
            ),
            "--base-height",
            self.base_height,
            "auto, or metres in [-3, 3]",
        )
        check(
            isinstance(self.clearance, (int, float)) and 0 <= self.clearance <= 0.5,
            "--clearance",
            self.clearance,
            "metres in [0, 0.5]",
        )
        for role, j in self.roles.items():
            check(role in GAIT_ROLES, "--role", role, "one of " + ", ".join(GAIT_ROLES))
            check(j in self.sea, f"--role {role}", j, "one of the --sea joints: " + ", ".join(self.sea))
        return self


@dataclass(frozen=True)
class ImportResult:
    files: tuple
    """Paths written."""
    warnings: tuple
    """What the user should know (stand-in boxes, merged links, ...), one line each."""
    model: mujoco.MjModel
    """The compiled scene."""
    mesh_geoms: int = 0
    """Mesh geoms in the MJCF."""
    urdf_mesh_geoms: int = 0
    """Mesh geoms the URDF declares (after frame links were merged)."""
    notes: tuple = ()
    """What the defaults chose (the pins of ``--mount auto``), one line each."""


def with_ranges(kin, ranges: dict):
    joints = dict(kin.joints)
    for name, (lo, hi) in ranges.items():
        check(name in joints, "--range joint", name, "a joint of the URDF: " + ", ".join(kin.movable()))
        check(
            joints[name].type in ("revolute", "continuous"),
            f"--range {name} type",
            joints[name].type,
            "a revolute or continuous joint",
        )
        joints[name] = dataclasses.replace(joints[name], lower=math.radians(lo), upper=math.radians(hi))
    return dataclasses.replace(kin, joints=joints)


def base_of(kin, opts: ImportOptions) -> str:
    """The base: the option, else what a ``world`` root said, else ``bws``."""
    return opts.base or kin.base_hint or "bws"


def prepare(urdf_path, opts: ImportOptions, text: str | None = None, notes: list | None = None):
    """(kin, mounts, mesh plan) of ``urdf_path`` under ``opts`` (steps 1-4).

    Joints in ``opts.mounts`` (with numbers) get the scaled rule with that geometry; every other SEA
    joint gets ``--mount auto`` (:func:`~seasim.urdf.mount_search.place_or_explain`), its pins
    noted in ``notes``.
    """
    opts.validate()
    kin = load_urdf(urdf_path, text=text, xacro=opts.xacro)
    free = base_of(kin, opts) == "free"
    kin = with_ranges(kin, opts.ranges)
    plan = plan_meshes(kin, MeshOptions(tuple(opts.package_paths), True, opts.allow_outside_package))
    params = load_sea_joints(opts.sea_params, list(opts.sea)) if opts.sea_params else {}
    given = {j: g for j, g in opts.mounts.items() if g != AUTO}
    mounts = list(auto_mounts(kin, list(opts.sea), params, geometry=given))
    auto = [i for i, m in enumerate(mounts) if m.joint not in given]
    for i, p in zip(auto, place_all(kin, [mounts[i] for i in auto], plan)):
        mounts[i] = dataclasses.replace(mounts[i], proximal=p.proximal, distal=p.distal)
        if notes is not None:
            notes.append(_pin_note(kin, mounts[i].joint, p))
    for m in mounts:
        m.validate(kin)
        if m.joint in given:  # auto pins lie on their links by construction
            check_on_links(kin, m, world_holds_root=not free)
    return kin, tuple(mounts), plan


def _pin_note(kin, joint: str, p) -> str:
    """The pins ``--mount auto`` chose for ``joint``, in mm, one line."""
    j = kin.joints[joint]
    mm = [round(1e3 * v, 1) for v in (*p.proximal, *p.distal)]
    return (
        f"--mount auto {joint}: housing pin {mm[:3]} mm on {j.parent!r} ({p.sources[0]} geometry), "
        f"rod pin {mm[3:]} mm on {j.child!r} ({p.sources[1]}); |r| {1e3 * p.r_min:.1f}..{1e3 * p.r_max:.1f} mm "
        f"over the joint range, stroke +-{1e3 * p.stroke:.0f} mm"
    )


def _roles(opts: ImportOptions) -> dict:
    if opts.roles:
        return dict(opts.roles)
    return {r: r for r in GAIT_ROLES if r in opts.sea}


def _compile(exo: RobotModel, files: dict, label: str, home=None) -> mujoco.MjModel:
    try:
        return scene_spec(exo, 1280, 720, home_qpos=home, assets=files).compile()
    except ValueError as exc:
        raise SeasimError("urdf", label, f"a robot MuJoCo compiles ({exc})") from None


def _robot_text(exo: RobotModel, home) -> str:
    """``robot.xml``: the robot with its ``home`` keyframe (the scene file includes it)."""
    spec = exo.spec.copy()
    add_home_key(spec, home)
    return spec_text(spec)


def home_qpos(model: mujoco.MjModel, exo: RobotModel) -> np.ndarray:
    """The start pose (keyframe ``home``): every joint at 0, or just inside its range when 0 is outside it.

    Mimic joints follow their targets, the SEA chains follow their joints (:func:`pose_qpos`).
    """
    q = {}
    for jn, j in exo.kin.joints.items():
        if j.type != "fixed" and j.lower is not None and not j.lower <= 0.0 <= j.upper:
            margin = 0.02 * (j.upper - j.lower)
            q[jn] = float(np.clip(0.0, j.lower + margin, j.upper - margin))
    for mj in exo.kin.mimics:
        q[mj.joint] = mj.offset + mj.multiplier * q.get(mj.target, 0.0)
    return pose_qpos(model, exo, q)


def _settle_check(model, label: str) -> None:
    """0.1 s unpowered from the start pose: no MuJoCo warning, finite, no mechanical energy gain."""
    flags = int(model.opt.enableflags)
    model.opt.enableflags = flags | int(mujoco.mjtEnableBit.mjENBL_ENERGY)
    data = mujoco.MjData(model)
    mujoco.mj_resetDataKeyframe(model, data, 0)
    mujoco.mj_forward(model, data)
    e0 = float(data.energy.sum())
    mujoco.mj_step(model, data, int(round(_CHECK_S / model.opt.timestep)))
    mujoco.mj_forward(model, data)
    bad = [mujoco.mjtWarning(i).name for i, w in enumerate(data.warning) if w.number]
    check(
        not bad and np.all(np.isfinite(data.qacc)),
        "urdf",
        label,
        f"a robot that steps without MuJoCo warnings (got {bad})",
    )
    gain = float(data.energy.sum()) - e0
    scale = float(model.body_mass.sum()) * 9.81 * 0.01  # 1 cm of the whole robot's weight
    check(
        gain <= 0.01 * scale + 1e-3,
        "urdf",
        label,
        f"a robot that does not gain energy unpowered (gained {gain:.4g} J in {_CHECK_S} s)",
    )
    model.opt.enableflags = flags


def import_urdf(urdf_path, options, out_dir, base_height: float | None = None, warn=None, note=None) -> ImportResult:
    """Build ``urdf_path`` with SEAs and write the import folder ``out_dir``.

    ``options``: an :class:`ImportOptions`, or the list of SEA joints (then ``base_height`` may
    be given). ``warn``: what the user should know (stand-in boxes, merged links, ...); ``note``: what
    the defaults chose (the ``--mount auto`` pins); both one line per call, on stderr by default.
    Nothing is written unless every step passes.
    """
    warn = warn or (lambda msg: print(f"seasim: warning: {msg}", file=sys.stderr))
    note = note or (lambda msg: print(f"seasim: note: {msg}", file=sys.stderr))
    if not isinstance(options, ImportOptions):
        options = ImportOptions(sea=tuple(options), base_height=base_height)
    label = str(urdf_path)
    mount_notes: list = []
    kin, mounts, plan = prepare(urdf_path, options, notes=mount_notes)
    base = base_of(kin, options)
    check(
        base != "free" or kin.links[kin.root].mass > 0,
        "--base",
        base,
        f"bws or fixed: the root link {kin.root!r} has no mass to float",
    )

    def make(height: float):
        exo = build_robot(
            kin,
            mounts,
            RobotOptions(base_height=height, base=base, name=kin.name),
            plan.meshes,
            plan.assets,
            plan.primitives,
            plan.files,
        )
        home = home_qpos(_compile(exo, plan.files, label), exo)
        model = _compile(exo, plan.files, label, home)
        data = mujoco.MjData(model)
        mujoco.mj_resetDataKeyframe(model, data, 0)
        mujoco.mj_forward(model, data)
        return exo, model, data, home

    given = options.base_height
    height, lifted = (float(given) if isinstance(given, (int, float)) else None), None
    if height is None:
        _, model, data, _ = make(0.0)
        low, _ = lowest_point(model, data)
        height = auto_height(low, options.clearance, kin.base_hint is not None)
        if kin.base_hint is not None and height:
            lifted = f"the 'world' root link's pose puts a geom {-low:.4f} m under the floor: lifted {height:.4f} m"
    exo, model, data, home = make(height)
    check_above_floor(model, data)
    _settle_check(model, label)
    notes = list(kin.notes) + ([lifted] if lifted else [])
    if plan.summary():
        notes.append(plan.summary())
    for n in notes:
        warn(n)
    for n in mount_notes:
        note(n)
    urdf_text = Path(urdf_path).read_text()
    if options.xacro and xacro_marker(urdf_text):
        urdf_text = expand_xacro(urdf_path)
    meta = {
        "format": FORMAT,
        "name": kin.name,
        "urdf": "source.urdf",
        "robot": "robot.xml",
        "scene": "scene.xml",
        "seas": list(options.sea),
        "ranges_deg": {j: list(v) for j, v in options.ranges.items()},
        "mounts": [
            {"joint": m.joint, "proximal": list(m.proximal), "distal": list(m.distal), "params": m.params.to_dict()}
            for m in mounts
        ],
        "base": base,
        "base_height_m": height,
        "roles": _roles(options),
        "mesh_geoms": len(plan.meshes),
        "stand_in_boxes": len(plan.missing),
    }
    out = Path(out_dir)
    files = []
    for rel, data_bytes in sorted(plan.files.items()):
        files.append(write_bytes(out / rel, data_bytes))
    files += [
        write_text(out / "source.urdf", urdf_text),
        write_text(out / "robot.xml", _robot_text(exo, home)),
        write_text(out / "scene.xml", scene_xml("robot.xml")),
        write_json(out / "seasim.json", meta),
    ]
    return ImportResult(tuple(files), tuple(notes), model, len(plan.meshes), mesh_geom_count(kin), tuple(mount_notes))
