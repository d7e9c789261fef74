"""The motor drive of each exo SEA, and what a run's drives report."""

from __future__ import annotations

from ...controllers.drive import DriveController, drive_metrics
from ...drive.presets import drive_for_sea, resolve_sea
from ...errors import check
from ..model.options import ExoModel

__all__ = ["mount_drives", "drive_of", "drive_summary"]


def mount_drives(sea: str, exo: ExoModel) -> list:
    """The drive of every mount: the drive of ``sea`` (a preset or SEA file) where the mount has its SEA,
    else the preset drive that realises the mount's SEAParams."""
    _, params, drive = resolve_sea(sea)
    out = []
    for m in exo.mounts:
        d = drive if m.params == params else drive_for_sea(m.params)
        check(d is not None, f"mount {m.name!r} drive", m.params, "an SEA with a drive (a preset or an SEA file)")
        out.append(d)
    return out


def drive_of(ctrl):
    """The :class:`~seasim.controllers.drive.DriveController` of ``ctrl`` (None: no drive)."""
    return ctrl if isinstance(ctrl, DriveController) else None


def drive_summary(ctrl, trace, names) -> dict | None:
    """Per-SEA drive metrics (:func:`~seasim.controllers.drive.drive_metrics`) of a run, None without a drive."""
    d = drive_of(ctrl)
    return None if d is None else drive_metrics(trace, names, d.drives)
