"""``seasim import-urdf ROBOT.urdf --sea JOINT[,JOINT...] --out DIR``: URDF -> MJCF with SEAs."""

from __future__ import annotations

from pathlib import Path

__all__ = ["register"]


def register(sub) -> None:
    p = sub.add_parser("import-urdf", help="build an MJCF with SEAs on the named joints of a URDF",
                       description="Load a URDF (yourdfpy), put the bench's SEA chain across each named "
                                   "hinge and write robot.xml and scene.xml. Writes nothing on a bad URDF.")
    p.add_argument("urdf", type=Path, help="the URDF file")
    p.add_argument("--sea", required=True, help="comma-separated joints to actuate with SEAs")
    p.add_argument("--out", required=True, type=Path, help="output folder")
    p.add_argument("--base-height", type=float, default=1.0, help="root link height above the floor, m")
    p.set_defaults(func=_run)


def _run(args) -> int:
    from ..exo.importer import import_urdf

    joints = [j.strip() for j in args.sea.split(",") if j.strip()]
    result = import_urdf(args.urdf, joints, args.out, args.base_height)
    print(f"import-urdf: {len(joints)} SEA(s); wrote {', '.join(str(f) for f in result.files)}")
    return 0
