"""The drives of the shipped SEA presets, and ``--sea`` resolution (a preset name or an SEA file)."""

from __future__ import annotations

from ..errors import check
from ..params import SEA_PRESETS, SEAParams
from .model import DriveParams
from .motors import MOTORS, PAPER_DRIVE, drive_for
from .params_file import PathLike, load_sea_file

__all__ = ["GAIT_DRIVE", "DRIVE_PRESETS", "resolve_sea", "drive_for_sea"]

GAIT_DRIVE = drive_for(MOTORS["re65_48v"], 0.004, 63.0)
"""The gait preset's drive, the change ``seasim size --sea paper`` proposes: a maxon RE 65 48 V
(353297) on a 4 mm ball screw, the EPOS 70/10 at 63 V (its 70 V supply at 0.9 duty), voltage mode
(docs/drive.md; the spring, 800 kN/m, is :data:`seasim.params.GAIT_SEA`'s)."""

DRIVE_PRESETS = {"paper": PAPER_DRIVE, "gait": GAIT_DRIVE}
"""Drive of each :data:`seasim.params.SEA_PRESETS` entry."""


def resolve_sea(text: str, sea_params: PathLike | None = None) -> tuple[str, SEAParams, DriveParams]:
    """``(label, SEAParams, DriveParams)`` for ``--sea TEXT [--sea-params FILE]``.

    ``TEXT`` is a preset name or a path to an SEA TOML file (:func:`~.params_file.load_sea_file`);
    ``sea_params`` (``--sea-params FILE``), when given, is that file and ``TEXT`` must be the default
    ``paper``. The one path from the command-line options to an SEA in every command.
    """
    if sea_params is not None:
        check(text in (None, "paper"), "--sea", text, "paper (the default) together with --sea-params FILE")
        sea, drive = load_sea_file(sea_params, "--sea-params")
        return str(sea_params), sea, drive
    if text in SEA_PRESETS:
        return text, SEA_PRESETS[text], DRIVE_PRESETS[text]
    check(
        str(text).endswith(".toml"),
        "--sea",
        text,
        "one of " + ", ".join(SEA_PRESETS) + " or an SEA parameter file (.toml)",
    )
    sea, drive = load_sea_file(text, "--sea")
    return str(text), sea, drive


def drive_for_sea(p: SEAParams) -> DriveParams | None:
    """The preset drive that realises ``p`` (None if ``p`` is no preset's SEA)."""
    for name, sea in SEA_PRESETS.items():
        if sea == p:
            return DRIVE_PRESETS[name]
    return None
