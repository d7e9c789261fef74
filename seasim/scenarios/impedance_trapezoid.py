"""``impedance_trapezoid`` (paper Figure 12): H-infinity impedance control of the free-load bench
following a trapezoidal position reference, with the paper's disturbance at the system input.

Desired behaviour (eq. 13): x_l = x_ref + sigma Z(s) F_l, Z(s) = 1/(B_v s + K_v), B_v = 1 N s/mm,
K_v = 60 N/mm; reported: peak and RMS of x_l minus that trajectory (computed from the measured
F_l), H-infinity against a PID force loop on F_ref = sigma Z^-1 (x_l - x_ref).
"""

from __future__ import annotations

from ._impedance import DISTURBANCE_AT_HELP, DISTURBANCES, ImpedanceOptions, run_case
from .base import Scenario, ScenarioResult, prepare
from .cli_options import opt, options_class

__all__ = ["ImpedanceTrapezoidOptions", "run", "SCENARIO"]


@options_class
class ImpedanceTrapezoidOptions(ImpedanceOptions):
    """Options of ``impedance_trapezoid``."""

    disturbance_at: str = opt("input", DISTURBANCE_AT_HELP, choices=DISTURBANCES)


def run(options: ImpedanceTrapezoidOptions | None = None, out=None, observers=()) -> ScenarioResult:
    """The H-infinity and PID runs; writes the figure into ``out``."""
    options, out = prepare(options, ImpedanceTrapezoidOptions, out, "impedance_trapezoid")
    options = options.resolved()  # the rate of a --controller file
    return run_case(options, out, observers, "trapezoid", True, 12, "impedance control, trapezoidal position reference")


SCENARIO = Scenario(
    "impedance_trapezoid",
    "Figure 12: impedance control, trapezoidal position reference, disturbance",
    ImpedanceTrapezoidOptions,
    run,
    headline=(
        "weights",
        "*.rms_error_mm",
        "*.rms_error_pct",
        "*.peak_error_mm",
        "*.peak_motor_force_N",
        "agreement_pct",
    ),
)
