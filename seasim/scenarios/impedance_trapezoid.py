"""``impedance_trapezoid`` (paper Figure 12): H-infinity impedance control of the free-load bench
following a trapezoidal position reference, with the paper's disturbance at the system input.

Desired behaviour (eq. 13): x_l = x_ref + sigma Z(s) F_l, Z(s) = 1/(B_v s + K_v), B_v = 1 N s/mm,
K_v = 60 N/mm; reported: peak and RMS of x_l minus that trajectory (computed from the measured
F_l), H-infinity against a PID force loop on F_ref = sigma Z^-1 (x_l - x_ref).
"""

from __future__ import annotations

from . import Scenario
from ._impedance import add_impedance_options, run_case


def add_arguments(parser) -> None:
    add_impedance_options(parser, at_default="input")


def run(options, out, observers=()):
    return run_case(options, out, observers, "trapezoid", True, 12, "impedance control, trapezoidal position reference")


SCENARIO = Scenario("impedance_trapezoid", "Figure 12: impedance control, trapezoidal position reference, disturbance",
                    add_arguments, run)
