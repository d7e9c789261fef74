"""``impedance_zero_ref`` (paper Figure 13): zero position reference, the disturbance kept; the
end-effector should follow the trajectory x_d = sigma Z(s) F_l that the desired impedance generates
from the measured force (about F/K_v).

By default the disturbance acts on the load (an external force on the end-effector): only then is
the measured force the disturbance force, as the paper's "proportional to the disturbance force by a
factor of K_v" implies. With ``--disturbance-at input`` (on the nut, as section 5 prints it) a free
load feels almost no force (F_l = m_L x_l''), the desired trajectory is ~0, and the test measures
disturbance rejection instead.
"""

from __future__ import annotations

from ._impedance import DISTURBANCE_AT_HELP, DISTURBANCES, ImpedanceOptions, run_case
from .base import Scenario, ScenarioResult, prepare
from .cli_options import opt, options_class

__all__ = ["ImpedanceZeroRefOptions", "run", "SCENARIO"]


@options_class
class ImpedanceZeroRefOptions(ImpedanceOptions):
    """Options of ``impedance_zero_ref``."""

    disturbance_at: str = opt("load", DISTURBANCE_AT_HELP, choices=DISTURBANCES)


def run(options: ImpedanceZeroRefOptions | None = None, out=None, observers=()) -> ScenarioResult:
    """The H-infinity and PID runs; writes the figure into ``out``."""
    options, out = prepare(options, ImpedanceZeroRefOptions, out, "impedance_zero_ref")
    options = options.resolved()  # the rate of a --controller file
    return run_case(options, out, observers, "zero_ref", False, 13, "impedance control, zero position reference")


SCENARIO = Scenario(
    "impedance_zero_ref",
    "Figure 13: impedance control, zero reference, end-effector follows Z(s) F_l",
    ImpedanceZeroRefOptions,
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
