"""A designed controller: everything the runtime, the reports and the controller files need."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import TYPE_CHECKING

import control
import numpy as np

from ..errors import SeasimError
from ..params import SEAParams
from .weights import Weights

if TYPE_CHECKING:
    from .impedance import ImpedanceSpec

__all__ = ["ControllerDesign", "runtime_ss", "RUNTIME_INPUTS"]

RUNTIME_INPUTS = {"force": ("F_ref", "F_l"), "impedance": ("x_ref", "x_l", "F_l")}
"""Input signals of :func:`runtime_ss` by kind: N, N (force) and m, m, N (impedance)."""


@dataclass(frozen=True, eq=False)
class ControllerDesign:
    """One designed H-infinity (force or impedance) controller with its provenance.

    Controllers named ``k_*`` act on the error (force: e = F_ref - F_l in N; impedance:
    e = x_ref + sigma Z F_l - x_l in ``spec.position_unit``) and output the motor force F_m in N.
    """

    kind: str
    """``"force"`` or ``"impedance"``."""

    params: SEAParams
    """The SEA the controller was designed for."""

    weights: Weights
    """The weights W_e, W_u (and w_d) of the synthesis."""

    rate_hz: float
    """Control rate, Hz (the discrete controllers have dt = 1/rate_hz)."""

    gamma: float
    """Achieved ||T_zw||_inf of the synthesis (dimensionless)."""

    k_full: control.StateSpace
    """Continuous controller from synthesis, full order, on the error."""

    k_reduced: control.StateSpace
    """Continuous controller after balanced reduction (matchdc), on the error."""

    k_discrete: control.StateSpace
    """Discrete (Tustin) reduced controller on the error, dt = 1/rate_hz."""

    runtime: control.StateSpace
    """Discrete controller from the raw signals (see :func:`runtime_ss`) to F_m [N]."""

    spec: ImpedanceSpec | None = None
    """The :class:`~seasim.design.impedance.ImpedanceSpec` (impedance designs), else None."""

    synthesis: dict = field(default_factory=dict)
    """How it was made: plant, method, iterations, discretisation, ..."""

    report: dict | None = None
    """The design report (:mod:`seasim.design.evaluation`), if analysed."""

    @property
    def dt(self) -> float:
        """Sample time, s."""
        return 1.0 / self.rate_hz

    @property
    def order(self) -> int:
        """States of the synthesised controller."""
        return self.k_full.nstates

    @property
    def order_reduced(self) -> int:
        """States of the implemented (reduced) controller."""
        return self.k_reduced.nstates

    @property
    def impedance_spec(self) -> ImpedanceSpec:
        """:attr:`spec` of an impedance design; a force design (no spec) raises :class:`~seasim.errors.SeasimError`."""
        if self.spec is None:
            raise SeasimError("ControllerDesign.spec", None, "an ImpedanceSpec (an impedance design)")
        return self.spec

    @property
    def inputs(self) -> tuple:
        """Runtime input names (:data:`RUNTIME_INPUTS`)."""
        return RUNTIME_INPUTS[self.kind]


def _force_runtime(k_disc: control.StateSpace) -> control.StateSpace:
    k = control.ss(k_disc)
    return control.ss(
        k.A,
        np.hstack([k.B, -k.B]),
        k.C,
        np.hstack([k.D, -k.D]),
        k.dt,
        inputs=list(RUNTIME_INPUTS["force"]),
        outputs=["F_m"],
    )


def runtime_ss(design: ControllerDesign) -> control.StateSpace:
    """The discrete controller the runtime runs, dt = 1/rate_hz.

    Inputs: force ``(F_ref, F_l)`` [N, N]; impedance ``(x_ref, x_l, F_l)`` [m, m, N] with the
    Z(s) reference filter x_ref + sigma Z(s) F_l inside. Output: motor force F_m [N]. The sign
    convention is built in (force: B = [B_e, -B_e] for the controller on e = F_ref - F_l).

    The computation delay is **not** included: the output is a function of the samples at k
    (it has a direct feedthrough D). The runtime applies it at k + ``delay_samples``; the design
    checks (:mod:`seasim.design.implement`) include a one-sample delay.
    """
    return design.runtime
