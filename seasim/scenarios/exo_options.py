"""Options shared by the exo scenarios: control rate, inner force loop, weight set, safety; the joint impedance."""

from __future__ import annotations

from dataclasses import replace

from ..drive.presets import resolve_sea
from ..errors import check
from ..exo.control.loops import INNER_KINDS, WEIGHTS
from ..exo.control.stack import DEFAULT_DAMPING, DEFAULT_STIFFNESS, EXO_RATE_HZ, OUTER_KINDS, ExoControl, per_joint
from .base import ScenarioOptions, check_rate
from .cli_options import opt, options_class
from .force_options import SAFETY_HELP

__all__ = ["ExoOptions", "ExoImpedanceOptions"]


@options_class
class ExoOptions(ScenarioOptions):
    """Options of every exo scenario: the inner SEA force loops and the safety layer."""

    rate: float = opt(
        EXO_RATE_HZ,
        "control rate, Hz, in [100, 100000] (the tuned H-infinity force loop is "
        "within its design tolerance only at 10 kHz)",
    )
    inner: str = opt(
        "hinf",
        "inner SEA force loop: the H-infinity design for each SEA's parameters or the paper's PID",
        choices=INNER_KINDS,
    )
    weights: str = opt(
        "tuned",
        "H-infinity weight set (tuned: Table 1 literally gives a 69 rad/s loop without integral action)",
        choices=WEIGHTS,
    )
    anti_windup: bool = opt(
        True, "condition the H-infinity force law on the saturated command (the PID always has its own anti-windup)"
    )
    safety: bool = opt(False, SAFETY_HELP)
    model: str | None = opt(
        None,
        "run an imported robot (a seasim import-urdf output folder; its seasim.json maps "
        "the SEA joints to the gait roles) instead of the shipped exo with the person; the "
        "robot is held as imported (--clearance and --preload-mm do not apply)",
        metavar="DIR",
    )
    sea: str = opt("paper", "SEA preset (paper, gait) or an SEA parameter file (.toml) for all six SEAs", metavar="SEA")
    drive: bool = opt(
        True, "the motor drive between controller and nut (current and voltage limits, thermal model; docs/drive.md)"
    )

    def validate(self):
        super().validate()
        check_rate(self, 100.0, 1e5)
        check(isinstance(self.drive, bool), "--drive", self.drive, "True or False")
        check(
            self.model is None or (self.sea == "paper" and self.sea_params is None),
            "--sea",
            self.sea,
            "paper with --model (an imported robot brings its own SEAs; no --sea-params)",
        )
        self.sea_setup()
        check(self.inner in INNER_KINDS, "--inner", self.inner, "one of " + ", ".join(INNER_KINDS))
        check(self.weights in WEIGHTS, "--weights", self.weights, "one of " + ", ".join(WEIGHTS))
        for name in ("anti_windup", "safety"):
            check(
                isinstance(getattr(self, name), bool),
                "--" + name.replace("_", "-"),
                getattr(self, name),
                "True or False",
            )
        return self

    def sea_setup(self):
        """``(label, SEAParams, DriveParams)`` of ``--sea`` (a preset or an SEA TOML file) or ``--sea-params FILE``."""
        return resolve_sea(self.sea, self.sea_params)

    def sea_text(self) -> str:
        """The SEA as :class:`~seasim.exo.control.stack.ExoControl` takes it: the preset name or the file path."""
        return str(self.sea_params) if self.sea_params is not None else self.sea

    def control(self) -> ExoControl:
        """The :class:`~seasim.exo.control.stack.ExoControl` these options ask for (no joint impedance)."""
        return ExoControl(
            rate_hz=self.rate,
            inner=self.inner,
            weights=self.weights,
            anti_windup=self.anti_windup,
            safety=self.safety,
            drive=self.drive,
            sea=self.sea_text(),
        ).validate()


@options_class
class ExoImpedanceOptions(ExoOptions):
    """Exo options with the outer joint-impedance loop (``exo_gait``, ``exo_disturbance``)."""

    outer: str = opt(
        "joint_impedance",
        "joint_impedance: joint K, B about q_ref mapped to F_ref by r(q) over the "
        "force loop; impedance_hinf: the paper's H-infinity impedance controller "
        "per SEA on x_ref = L(q_ref) - L(q_mid) (its fixed Z: K_v 60 N/mm, "
        "B_v 1 N s/mm; --stiffness/--damping unused)",
        choices=OUTER_KINDS,
    )
    stiffness: tuple[float, ...] = opt(DEFAULT_STIFFNESS, "desired joint stiffness hip,knee,ankle, N m/rad, each >= 0")
    damping: tuple[float, ...] = opt(DEFAULT_DAMPING, "desired joint damping hip,knee,ankle, N m s/rad, each >= 0")

    def validate(self):
        super().validate()
        check(self.outer in OUTER_KINDS, "--outer", self.outer, "one of " + ", ".join(OUTER_KINDS))
        per_joint(self.stiffness, "--stiffness")
        per_joint(self.damping, "--damping")
        return self

    def control(self) -> ExoControl:
        """The :class:`~seasim.exo.control.stack.ExoControl` these options ask for, with the joint impedance."""
        return replace(
            super().control(), outer=self.outer, stiffness=tuple(self.stiffness), damping=tuple(self.damping)
        ).validate()
