"""The motor drive behind each SEA: the drive as data, real motors, SEA parameter files, presets.

:mod:`.model` (:class:`DriveParams`, :class:`ThermalParams`, the voltage / current modes and the
unpowered terminal conditions), :mod:`.motors` (a small table of real motors and the paper's
EPOS 70/10 drive), :mod:`.params_file` (TOML files holding an SEA and its drive), :mod:`.presets`
(the drives of ``--sea paper|gait``). The runtime part, the drive between controller and nut,
is :class:`seasim.controllers.drive.DriveController`.
"""

from .model import MODES, TERMINALS, DriveParams, ThermalParams
from .motors import EPOS_70_10, MOTORS, PAPER_DRIVE, MotorSpec, drive_for
from .params_file import dumps_sea_file, load_sea_file, write_sea_file
from .presets import DRIVE_PRESETS, GAIT_DRIVE, drive_for_sea, resolve_sea

__all__ = [
    "MODES",
    "TERMINALS",
    "DriveParams",
    "ThermalParams",
    "EPOS_70_10",
    "MOTORS",
    "PAPER_DRIVE",
    "MotorSpec",
    "drive_for",
    "dumps_sea_file",
    "load_sea_file",
    "write_sea_file",
    "DRIVE_PRESETS",
    "GAIT_DRIVE",
    "drive_for_sea",
    "resolve_sea",
]
