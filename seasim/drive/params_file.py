"""SEA parameter files: one TOML file holds an SEA (``[sea]``: :class:`~seasim.params.SEAParams`) and
its drive (``[drive]`` and ``[drive.thermal]``: :class:`~seasim.drive.DriveParams`).

::

    [sea]
    m_m = 70.0
    k_s = 78900.0
    ...
    [drive]
    mode = "voltage"
    torque_constant_Nm_per_A = 0.0603
    ...
    [drive.thermal]
    winding_temp_max_C = 155.0

Missing ``[sea]`` fields keep the paper's values, missing ``[drive]`` fields :class:`DriveParams`'
defaults (the paper's drive). ``seasim import-urdf`` also reads ``[joint.NAME]`` tables: SEA fields of
one joint's SEA only. ``examples/sea/paper.toml`` lists every field with its unit. This is the one
loader of ``--sea-params FILE`` (and of ``--sea FILE``) in every command; every problem is one line
naming the file and the key. :func:`write_sea_file` writes such a file atomically.
"""

from __future__ import annotations

import dataclasses
import os
import sys
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from ..atomic import write_text
from ..errors import SeasimError, check
from ..params import PAPER_SEA, SEAParams
from .model import DriveParams

__all__ = ["TABLES", "load_sea_file", "load_sea_joints", "dumps_sea_file", "write_sea_file"]

TABLES = ("sea", "drive", "joint")
"""The top-level tables of an SEA file."""


PathLike = str | os.PathLike[str]
"""A file path: a string or a :class:`pathlib.Path`."""


def _toml(path: PathLike, option: str) -> dict[str, Any]:
    if sys.version_info >= (3, 11):
        import tomllib
    else:  # pragma: no cover - Python 3.10
        import tomli as tomllib
    p = Path(path)
    check(p.is_file(), option, str(path), "an existing SEA parameter file (.toml; see examples/sea/paper.toml)")
    try:
        return tomllib.loads(p.read_text())
    except (OSError, UnicodeDecodeError) as exc:
        raise SeasimError(option, str(path), f"a readable UTF-8 TOML file ({exc})") from None
    except tomllib.TOMLDecodeError as exc:
        raise SeasimError(option, str(path), f"valid TOML ({exc})") from None


def _sea(base: SEAParams, table: Any, where: str) -> SEAParams:
    """``base`` with the fields of ``table`` (every value a number); one-line errors naming ``where.key``."""
    check(isinstance(table, dict), where, table, "a table of SEAParams fields")
    known = {f.name for f in dataclasses.fields(SEAParams)}
    for key, val in table.items():
        check(key in known, f"{where}.{key}", val, "a SEAParams field: " + ", ".join(sorted(known)))
        check(
            isinstance(val, (int, float)) and not isinstance(val, bool),
            f"{where}.{key}",
            val,
            "a number (SI units, see examples/sea/paper.toml)",
        )
    try:
        return base.replace(**{k: float(v) for k, v in table.items()}).validate()
    except SeasimError as exc:
        raise SeasimError(f"{where}: {exc.field}", exc.value, exc.allowed) from None


TEXT_FIELDS = ("motor", "controller", "mode", "terminal")
"""The ``[drive]`` fields that are text (names for reports and figures, and the two choices)."""

MAX_TEXT_CHARS = 120
"""Longest text field of an SEA file (a data-sheet name with its order number fits many times)."""


def _check_texts(table: dict[str, Any], name: str) -> None:
    """Text fields must be strings of printable characters (no list, number, newline or terminal escape)."""
    for key in TEXT_FIELDS:
        if key not in table:
            continue
        val = table[key]
        check(
            isinstance(val, str) and val.isprintable() and 0 < len(val) <= MAX_TEXT_CHARS,
            f"{name}: drive.{key}",
            val,
            f"a string of 1 to {MAX_TEXT_CHARS} printable characters (a name, as examples/sea/paper.toml)",
        )


def _parse(path: PathLike, option: str) -> tuple[SEAParams, DriveParams, dict[str, Any]]:
    data = _toml(path, option)
    name = Path(path).name
    for key in data:
        check(
            key in TABLES, f"{name}: [{key}]", key, "the tables [sea], [drive] (with [drive.thermal]) and [joint.NAME]"
        )
    sea = _sea(PAPER_SEA, data.get("sea", {}), f"{name}: sea")
    table = data.get("drive", {})
    check(isinstance(table, dict), f"{name}: [drive]", table, "a table of DriveParams fields")
    _check_texts(table, name)
    try:
        drive = DriveParams.from_dict({"lead_m": sea.lead_m, **table})
    except SeasimError as exc:
        raise SeasimError(f"{name}: {exc.field}", exc.value, exc.allowed) from None
    except TypeError as exc:
        raise SeasimError(f"{name}: [drive]", "fields", str(exc)) from None
    check(
        abs(drive.lead_m - sea.lead_m) < 1e-12,
        f"{name}: drive.lead_m",
        drive.lead_m,
        f"the SEA's lead_m = {sea.lead_m} m",
    )
    joints = data.get("joint", {})
    check(isinstance(joints, dict), f"{name}: joint", joints, "tables [joint.NAME]")
    return sea, drive, joints


def load_sea_file(path: PathLike, option: str = "--sea-params") -> tuple[SEAParams, DriveParams]:
    """``(SEAParams, DriveParams)`` of the SEA file ``path``; bad content raises a one-line error.

    Fields missing from ``[sea]`` keep the paper's values (:data:`seasim.params.PAPER_SEA`), fields
    missing from ``[drive]`` those of :class:`DriveParams` (the paper's drive, its lead that of the SEA).
    ``option`` names the command-line option in the errors.
    """
    sea, drive, _ = _parse(path, option)
    return sea, drive


def load_sea_joints(path: PathLike, joints: Sequence[str], option: str = "--sea-params") -> dict[str, SEAParams]:
    """Joint name -> :class:`SEAParams` for ``joints`` (``seasim import-urdf``): ``[sea]`` for every SEA,
    then the fields of a ``[joint.NAME]`` table for that joint's SEA only."""
    sea, _, per_joint = _parse(path, option)
    name = Path(path).name
    for joint in per_joint:
        check(joint in joints, f"{name}: [joint.{joint}]", joint, "one of the --sea joints: " + ", ".join(joints))
    return {j: _sea(sea, per_joint[j], f"{name}: joint.{j}") if j in per_joint else sea for j in joints}


def _value(v: bool | str | float) -> str:
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, str):
        return '"' + v.replace("\\", "\\\\").replace('"', '\\"') + '"'
    return repr(float(v))


def dumps_sea_file(sea: SEAParams, drive: DriveParams, comment: str = "") -> str:
    """The TOML text of an SEA file (flat tables, floats written with ``repr``: exact round trip)."""
    lines = [f"# {line}" for line in comment.splitlines()] + ["[sea]"]
    lines += [f"{k} = {_value(v)}" for k, v in sea.to_dict().items()]
    d = drive.to_dict()
    th = d.pop("thermal")
    lines += ["", "[drive]"] + [f"{k} = {_value(v)}" for k, v in d.items()]
    lines += ["", "[drive.thermal]"] + [f"{k} = {_value(v)}" for k, v in th.items()]
    return "\n".join(lines) + "\n"


def write_sea_file(path: PathLike, sea: SEAParams, drive: DriveParams, comment: str = "") -> Path:
    """Write :func:`dumps_sea_file` to ``path`` atomically; returns the path."""
    return write_text(Path(path), dumps_sea_file(sea, drive, comment))
