"""``seasim import-urdf ROBOT.urdf --sea JOINT[,JOINT...] --out DIR``: URDF -> MJCF with SEAs."""

from __future__ import annotations

import math
from pathlib import Path

from ..errors import SeasimError
from ..model.names import GAIT_ROLES

__all__ = ["register", "parse_range", "parse_mount", "parse_role", "parse_base_height"]


def register(sub) -> None:
    p = sub.add_parser(
        "import-urdf",
        help="build an MJCF with SEAs on the named joints of a URDF",
        description="Load a URDF (yourdfpy), put the bench's SEA chain across each named "
        "hinge and write robot.xml, scene.xml, meshes/ and seasim.json (read by the exo "
        "scenarios' --model DIR). Writes nothing on a bad URDF.",
    )
    p.add_argument("urdf", type=Path, help="the URDF file")
    p.add_argument("--sea", required=True, help="comma-separated joints to actuate with SEAs")
    p.add_argument("--out", required=True, type=Path, help="output folder")
    p.add_argument(
        "--range",
        action="append",
        default=[],
        metavar="JOINT=LO:HI",
        help="range the SEA must cover, deg (overrides the URDF limit; needed for a continuous joint "
        "without one); repeatable",
    )
    p.add_argument(
        "--mount",
        action="append",
        default=[],
        metavar="JOINT=RHO,HOUSING,LATERAL|auto",
        help="SEA geometry, m: rod pin RHO and housing pin HOUSING from the joint, both offset LATERAL "
        "along its axis; auto (the default, also JOINT=auto): pins searched within the links' geometry for a "
        "moment arm of one sign >= 5 mm over the joint range, printed; repeatable",
    )
    p.add_argument(
        "--sea-params",
        default=None,
        metavar="FILE",
        help="SEA parameter file (.toml, as examples/sea/paper.toml; [sea]: every SEA, [joint.NAME]: one SEA)",
    )
    p.add_argument(
        "--base",
        choices=("bws", "fixed", "free"),
        default=None,
        help="root link held by the body-weight-support frame (bws), welded to the world (fixed) or "
        "free (a floating base); default: what a 'world' root link says, else bws",
    )
    p.add_argument(
        "--base-height",
        default="auto",
        metavar="METRES|auto",
        help="root height added to its URDF pose, m; auto (default): the lowest geom starts --clearance above "
        "the floor (0 when a 'world' root link places the robot above it)",
    )
    p.add_argument("--clearance", type=float, default=0.001, help="gap below the lowest geom, m (default 0.001)")
    p.add_argument(
        "--package-path",
        action="append",
        default=[],
        metavar="DIR",
        help="folder of a ROS package (or of packages) for package:// meshes; repeatable "
        "(ROS_PACKAGE_PATH and AMENT_PREFIX_PATH are searched too)",
    )
    p.add_argument(
        "--allow-outside-package",
        action="store_true",
        help="read mesh files outside the robot's package and the declared package paths",
    )
    p.add_argument("--xacro", action="store_true", help="expand a .xacro file first (needs the xacro package)")
    p.add_argument(
        "--role",
        action="append",
        default=[],
        metavar="ROLE=JOINT",
        help=f"gait role ({', '.join(GAIT_ROLES)}) of an SEA joint, for "
        "exo_gait --model; default: SEA joints named by role",
    )
    p.set_defaults(func=_run)


def _split(text: str, option: str, form: str):
    name, sep, rest = str(text).partition("=")
    if not sep or not name.strip():
        raise SeasimError(option, text, form)
    return name.strip(), rest


def _floats(text: str, sep: str, n: int, option: str, form: str) -> tuple:
    try:
        vals = tuple(float(x) for x in text.split(sep))
    except ValueError:
        vals = ()
    if len(vals) != n or not all(math.isfinite(v) for v in vals):
        raise SeasimError(option, text, form)
    return vals


def parse_range(text: str) -> tuple:
    """``JOINT=LO:HI`` (deg) -> (joint, (lo, hi))."""
    name, rest = _split(text, "--range", "JOINT=LO:HI in degrees, e.g. knee=-120:0")
    return name, _floats(rest, ":", 2, f"--range {name}", "LO:HI in degrees, e.g. -120:0")


def parse_mount(text: str) -> tuple:
    """``JOINT=RHO,HOUSING,LATERAL`` (m) -> (joint, (rho, housing, lateral)); ``JOINT=auto`` -> (joint, "auto")."""
    name, rest = _split(text, "--mount", "JOINT=RHO,HOUSING,LATERAL in metres, e.g. knee=0.05,0.2,0.07")
    if rest.strip() == "auto":
        return name, "auto"
    return name, _floats(rest, ",", 3, f"--mount {name}", "RHO,HOUSING,LATERAL in metres, e.g. 0.05,0.2,0.07")


def parse_base_height(text: str) -> float | str:
    """``auto`` or metres."""
    if str(text).strip() == "auto":
        return "auto"
    return _floats(str(text), ",", 1, "--base-height", "metres, or auto")[0]


def parse_role(text: str) -> tuple:
    """``ROLE=JOINT`` -> (role, joint)."""
    role, joint = _split(text, "--role", "ROLE=JOINT, e.g. knee_l=left_knee_joint")
    if not joint.strip():
        raise SeasimError("--role", text, "ROLE=JOINT, e.g. knee_l=left_knee_joint")
    return role, joint.strip()


def _run(args) -> int:
    from ..urdf.importer import ImportOptions, import_urdf

    joints = tuple(j.strip() for j in args.sea.split(",") if j.strip())
    opts = ImportOptions(
        sea=joints,
        ranges=dict(parse_range(t) for t in args.range),
        mounts=dict(parse_mount(t) for t in args.mount if t.strip() != "auto"),
        sea_params=args.sea_params,
        base=args.base,
        base_height=parse_base_height(args.base_height),
        clearance=args.clearance,
        package_paths=tuple(args.package_path),
        allow_outside_package=args.allow_outside_package,
        xacro=args.xacro,
        roles=dict(parse_role(t) for t in args.role),
    )
    result = import_urdf(args.urdf, opts, args.out)
    print(
        f"import-urdf: {len(joints)} SEA(s), {result.mesh_geoms} of {result.urdf_mesh_geoms} mesh geom(s); "
        f"wrote {', '.join(str(f) for f in result.files if f.parent == Path(args.out))}"
    )
    return 0
