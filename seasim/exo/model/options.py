"""The exo's build options and the built exo: the URDF robot's (:mod:`seasim.urdf.robot`) plus the person and cuffs."""

from __future__ import annotations

import math
from dataclasses import dataclass, field

from ...errors import check
from ...urdf.robot import RobotModel, RobotOptions
from .anthropometry import Anthropometry

__all__ = ["CuffParams", "ExoOptions", "ExoModel"]


@dataclass(frozen=True)
class CuffParams:
    """Compliance of one cuff (strap + soft tissue), the same in both in-plane directions."""

    stiffness: float = 10.0e3
    """Translational stiffness, N/m. seasim assumption (README step 5), not a measured value."""
    damping: float = 100.0
    """Translational damping, N/(m/s). seasim assumption (README step 5)."""
    mass: float = 0.05
    """Strap mass, kg."""
    rot_stiffness: float = 0.0
    """Rotational stiffness of the cuff about each axis, N m/rad. 0: a point attachment (a pin: the
    segment turns freely in the cuff); > 0: the cuff is welded to the segment through three hinge
    springs of this stiffness. seasim assumption, no measured value."""
    rot_damping: float = 0.0
    """Rotational damping of the cuff about each axis, N m s/rad (with ``rot_stiffness`` > 0)."""

    def validate(self) -> "CuffParams":
        for f in ("stiffness", "damping", "mass"):
            v = getattr(self, f)
            check(isinstance(v, (int, float)) and math.isfinite(v) and v > 0, f"CuffParams.{f}", v, "a number > 0")
        for f in ("rot_stiffness", "rot_damping"):
            v = getattr(self, f)
            check(
                isinstance(v, (int, float)) and math.isfinite(v) and 0 <= v <= 1e4,
                f"CuffParams.{f}",
                v,
                "a number in [0, 1e4]",
            )
        check(
            self.rot_stiffness > 0 or self.rot_damping == 0,
            "CuffParams.rot_damping",
            self.rot_damping,
            "0 when rot_stiffness is 0 (a pinned cuff has no rotational spring)",
        )
        return self

    @property
    def welded(self) -> bool:
        """The cuff holds the segment's rotation (rotational stiffness > 0)."""
        return self.rot_stiffness > 0


@dataclass(frozen=True)
class ExoOptions(RobotOptions):
    """How the exo model is built and simulated: the robot's options (:class:`~seasim.urdf.robot.RobotOptions`)
    and the person inside."""

    person: Anthropometry | None = None
    """The person inside (None: exo alone)."""
    cuff: CuffParams = field(default_factory=CuffParams)
    """Cuff compliance."""
    knee_misalignment: tuple = (0.0, 0.0)
    """Offset of the person's knee axis from the exo's, both knees, m, in the thigh frame (x forward, z
    up); the person's shank cuff and ankle keep their places at q = 0 (the cuffs are relaxed there)."""
    human_joint_damping: float = 1.0
    """Passive damping of each human joint, N m s/rad (seasim assumption, README step 4)."""
    human_servo: tuple = (300.0, 15.0)
    """Human joint "muscle" servo (stiffness N m/rad, damping N m s/rad) used by exo_transparency."""

    def validate(self) -> "ExoOptions":
        super().validate()
        if self.person is not None:
            self.person.validate()
        self.cuff.validate()
        km = self.knee_misalignment
        check(
            isinstance(km, tuple)
            and len(km) == 2
            and all(isinstance(v, (int, float)) and math.isfinite(v) and abs(v) <= 0.05 for v in km),
            "knee_misalignment",
            km,
            "two offsets (x, z) in metres, each within +-0.05",
        )
        return self


@dataclass(frozen=True)
class ExoModel(RobotModel):
    """The built exo: the robot (:class:`~seasim.urdf.robot.RobotModel`) with :class:`ExoOptions`."""

    options: ExoOptions
    """Build options (the person among them)."""

    @property
    def has_person(self) -> bool:
        return self.options.person is not None
