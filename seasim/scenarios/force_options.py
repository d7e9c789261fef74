"""Options of the force-control scenarios on the SEA test rig: weight set, rate, delay, faults, safety."""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path

from ..controllers.faults import FAULT_PRESETS, SensorFaults, parse_faults
from ..controllers.laws import SCENARIO_RATE_HZ, ForceLaw, ImpedanceLaw
from ..controllers.safety import SafetyLimits
from ..design.weights import WEIGHT_SETS
from ..errors import SeasimError, check
from .base import ScenarioOptions, check_rate
from .cli_options import opt, options_class

__all__ = ["SAFETY_HELP", "ForceOptions", "safety_metrics"]

SAFETY_HELP = (
    "hardware safety layer: safe torque off when a spring, nut, saturation (or, on the exo, joint "
    "range / cuff force) limit trips; logged in the trace"
)


@options_class
class ForceOptions(ScenarioOptions):
    """Options shared by the rig's force and impedance scenarios."""

    weights: str = opt(
        "paper",
        "H-infinity weight set (paper: Table 1 literally; tuned: see docs/design.md)",
        choices=tuple(WEIGHT_SETS),
    )
    rate: float = opt(SCENARIO_RATE_HZ, "control rate, Hz, in [10, 100000] (a whole number of physics steps)")
    delay: int = opt(1, "computation delay, samples", choices=(0, 1))
    faults: str | None = opt(
        None,
        "real-device faults (seeded, off by default): a preset ("
        + ", ".join(FAULT_PRESETS)
        + ") or key=value pairs of seasim.controllers.faults.SensorFaults, "
        "e.g. 'noise_std_m=5e-6,seed=2' or 'adc8,delay_samples=2'",
        metavar="SPEC",
    )
    safety: bool = opt(False, SAFETY_HELP)
    controller: Path | None = opt(
        None,
        "run the H-infinity controller of this file (written by seasim design KIND "
        "--out FILE) instead of designing one; its rate is the run's rate, its kind "
        "and SEA must match the scenario's",
        metavar="FILE.json",
    )

    CONTROLLER_KIND = "force"
    """The ``kind`` a ``--controller`` file must have here (None: this scenario takes no controller file)."""

    def validate(self):
        super().validate()
        check(self.weights in WEIGHT_SETS, "--weights", self.weights, "one of " + ", ".join(WEIGHT_SETS))
        check_rate(self)
        check(self.delay in (0, 1) and not isinstance(self.delay, bool), "--delay", self.delay, "0 or 1 samples")
        check(isinstance(self.safety, bool), "--safety", self.safety, "True or False")
        self.sensor_faults()
        if self.controller is not None:
            self.controller_design()
        return self

    def controller_design(self):
        """The :class:`~seasim.design.controller.ControllerDesign` of ``--controller`` (None: not given),
        checked against this run: kind, rate (``--rate`` default or equal) and SEA (``--sea-params``)."""
        if self.controller is None:
            return None
        from ..design.ctrlfile import load_controller

        flag, path = "--controller", str(self.controller)
        check(self.CONTROLLER_KIND is not None, flag, path, "not given: this scenario runs no H-infinity design file")
        d = load_controller(self.controller)
        check(
            d.kind == self.CONTROLLER_KIND,
            flag,
            path,
            f"{'an' if self.CONTROLLER_KIND[0] in 'aeiou' else 'a'} {self.CONTROLLER_KIND} controller file "
            f"(this one is for {d.kind} control: "
            f"seasim design {self.CONTROLLER_KIND} --out FILE)",
        )
        check(
            self.rate in (SCENARIO_RATE_HZ, d.rate_hz),
            flag,
            path,
            f"a controller designed at --rate {self.rate:g} Hz (this one runs at {d.rate_hz:g} Hz; "
            f"leave --rate out to run it at its own rate)",
        )
        label, sea = self.sea_setup()[:2]
        if d.params != sea:
            diff = [
                f"{k} {v:g} (run: {getattr(sea, k):g})" for k, v in d.params.to_dict().items() if v != getattr(sea, k)
            ]
            raise SeasimError(
                flag,
                path,
                f"a controller designed for the run's SEA ({label}); it differs in "
                + ", ".join(diff)
                + " (design with the same --sea-params)",
            )
        return d

    def run_notes(self) -> dict:
        notes = super().run_notes()
        if self.controller is not None:
            notes.update(controller_file=Path(self.controller).name, rate_hz=self.resolved().rate)
        return notes

    def resolved(self):
        """These options with ``rate`` that of the ``--controller`` file (itself when no file is given)."""
        d = self.controller_design()
        return self if d is None else replace(self, rate=float(d.rate_hz))

    def file_law(self):
        """The :class:`ForceLaw` or :class:`ImpedanceLaw` of ``--controller`` (None when not given)."""
        d = self.controller_design()
        if d is None:
            return None
        from ..design.controller import runtime_ss

        name = f"file {Path(self.controller).name}"
        if d.kind == "force":
            return ForceLaw("hinf", name, float(d.rate_hz), runtime_ss(d))
        return ImpedanceLaw("hinf", name, float(d.rate_hz), runtime_ss(d), d.spec)

    def sensor_faults(self) -> SensorFaults | None:
        """The validated :class:`~seasim.controllers.faults.SensorFaults` of ``faults`` (None when not given)."""
        return None if self.faults is None else parse_faults(self.faults)

    def safety_limits(self, p) -> SafetyLimits | None:
        """:class:`~seasim.controllers.safety.SafetyLimits` for SEA ``p`` when ``safety`` is on, else None."""
        return SafetyLimits.for_sea(p) if self.safety else None


def safety_metrics(traces) -> dict:
    """``{trace name: trip or None}`` of the traces that ran with the safety layer."""
    return {name: tr.meta["safety_trip"] for name, tr in traces.items() if "safety_trip" in tr.meta}
