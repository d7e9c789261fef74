"""Performance weights W_e(s) and W_u(s) of the H-infinity designs (paper section 3, Table 1).

The paper shapes the sensitivity S and the control sensitivity KS with

    W_e(s) = (s + w_b) / (M_s (s + w_b eps))            (bound on S:  |S|  <= |W_e^-1|)
    W_u(s) = (s + w_bc) / (M_u (eps_1 s + w_bc))         (bound on KS: |KS| <= |W_u^-1|)

so that |W_e^-1| rises from ``M_s eps`` at low frequency to ``M_s`` above ``w_b`` and
|W_u^-1| falls from ``M_u`` to ``M_u eps_1`` above ``w_bc / eps_1``. Note what the paper's
form means: ``M_s`` is the *high-frequency* bound on |S| and the 0 dB crossing of
|W_e^-1| (the bandwidth the weight asks for) is near ``w_b / M_s``; with Table 1's
``M_s = 50 dB`` that is only about 2 rad/s (see ``docs/design.md``).

One field is seasim's addition: ``w_d``, the gain of the input-disturbance channel w_1 of
the paper's eq. 7 plant. The paper's eq. 6 has ``B_2p = B_1p`` (w enters exactly like the
motor force), i.e. ``w_d = 1``; the ``tuned`` set raises it to penalise the response to
input disturbances (see :data:`TUNED_WEIGHTS`).
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass
from typing import Any

import control

from ..errors import check

__all__ = [
    "Weights",
    "PAPER_WEIGHTS",
    "TUNED_WEIGHTS",
    "ROBUST_WEIGHTS",
    "ROBUST_IMPEDANCE_WEIGHTS",
    "WEIGHT_SETS",
    "TUNED_IMPEDANCE_WEIGHTS",
    "IMPEDANCE_WEIGHT_SETS",
    "weight_set",
]


@dataclass(frozen=True)
class Weights:
    """Parameters of W_e(s) and W_u(s) (paper Table 1), plus the eq. 7 disturbance gain."""

    ms_db: float = 50.0
    """M_s, the high-frequency bound on |S| (|W_e^-1| for s -> inf), dB. Table 1: 50 dB."""

    wb: float = 600.0
    """w_b, corner frequency of W_e, rad/s. Table 1: 600 rad/s."""

    eps: float = 0.0015
    """eps, low-frequency bound on |S| relative to M_s (|W_e^-1(0)| = M_s eps), dimensionless. Table 1: 0.0015."""

    mu_db: float = 50.0
    """M_u, the low-frequency bound on |KS| (|W_u^-1(0)|), dB of the controller's gain unit (N/N for force,
    N/mm for impedance). Table 1: 50 dB."""

    wbc: float = 1e5
    """w_bc, controller bandwidth corner of W_u, rad/s. Table 1: 1e5 rad/s."""

    eps1: float = 0.01
    """eps_1, high-frequency bound on |KS| relative to M_u (|W_u^-1(inf)| = M_u eps_1), dimensionless. Table 1: 0.01."""

    w_d: float = 1.0
    """Gain of the input-disturbance channel w_1 of eq. 7 (B_1p = w_d B_2p), dimensionless. Paper: 1."""

    name: str = "custom"
    """Label used in reports and controller files (``paper``, ``tuned``, ...)."""

    # ------------------------------------------------------------------ derived
    @property
    def ms(self) -> float:
        """M_s as a gain: 10**(ms_db/20)."""
        return 10.0 ** (self.ms_db / 20.0)

    @property
    def mu(self) -> float:
        """M_u as a gain: 10**(mu_db/20)."""
        return 10.0 ** (self.mu_db / 20.0)

    def we(self) -> control.TransferFunction:
        """W_e(s) = (s + w_b) / (M_s (s + w_b eps))."""
        self.validate()
        return control.tf([1.0, self.wb], [self.ms, self.ms * self.wb * self.eps])

    def wu(self) -> control.TransferFunction:
        """W_u(s) = (s + w_bc) / (M_u (eps_1 s + w_bc))."""
        self.validate()
        return control.tf([1.0, self.wbc], [self.mu * self.eps1, self.mu * self.wbc])

    def we_inv(self) -> control.TransferFunction:
        """The bound on |S|: W_e^-1(s) = M_s (s + w_b eps) / (s + w_b) (paper Figure 5)."""
        self.validate()
        return control.tf([self.ms, self.ms * self.wb * self.eps], [1.0, self.wb])

    def wu_inv(self) -> control.TransferFunction:
        """The bound on |KS|: W_u^-1(s) = M_u (eps_1 s + w_bc) / (s + w_bc) (paper Figure 5)."""
        self.validate()
        return control.tf([self.mu * self.eps1, self.mu * self.wbc], [1.0, self.wbc])

    # --------------------------------------------------------------- behaviour
    def validate(self) -> "Weights":
        """Check every field; raise :class:`~seasim.errors.SeasimError` naming the first bad one."""
        for f in dataclasses.fields(self):
            if f.name == "name":
                continue
            value = getattr(self, f.name)
            check(
                isinstance(value, (int, float)) and not isinstance(value, bool) and math.isfinite(value),
                f"Weights.{f.name}",
                value,
                "a finite number",
            )
        check(isinstance(self.name, str) and self.name != "", "Weights.name", self.name, "a non-empty string")
        check(self.wb > 0, "Weights.wb", self.wb, "a frequency > 0 rad/s")
        check(self.wbc > 0, "Weights.wbc", self.wbc, "a frequency > 0 rad/s")
        check(0 < self.eps < 1, "Weights.eps", self.eps, "a number with 0 < eps < 1")
        check(0 < self.eps1 < 1, "Weights.eps1", self.eps1, "a number with 0 < eps1 < 1")
        check(-40 <= self.ms_db <= 120, "Weights.ms_db", self.ms_db, "a bound in dB, -40 <= M_s <= 120")
        check(-40 <= self.mu_db <= 160, "Weights.mu_db", self.mu_db, "a bound in dB, -40 <= M_u <= 160")
        check(0 <= self.w_d <= 1e6, "Weights.w_d", self.w_d, "a disturbance gain 0 <= w_d <= 1e6")
        return self

    def replace(self, **changes: Any) -> "Weights":
        """A validated copy with ``changes`` applied."""
        return dataclasses.replace(self, **changes).validate()

    def to_dict(self) -> dict:
        """Plain dict of the fields (for JSON files and reports)."""
        return dataclasses.asdict(self)

    @classmethod
    def from_dict(cls, data: dict) -> "Weights":
        """Inverse of :meth:`to_dict`; unknown keys raise our error naming them."""
        check(isinstance(data, dict), "weights", data, "a JSON object of Weights fields")
        known = {f.name for f in dataclasses.fields(cls)}
        for key in data:
            check(key in known, f"Weights.{key}", data[key], "one of " + ", ".join(sorted(known)))
        return cls(**data).validate()


PAPER_WEIGHTS = Weights(name="paper").validate()
"""Table 1 of the paper, literally (M_s = M_u = 50 dB, w_b = 600, eps = 0.0015, w_bc = 1e5, eps_1 = 0.01)."""

TUNED_WEIGHTS = Weights(ms_db=6.0, wb=300.0, eps=1e-4, mu_db=50.0, wbc=1e4, eps1=0.01, w_d=6.0, name="tuned").validate()
"""seasim's force-control weights, NOT the paper's (reasoning and numbers in ``docs/design.md``).

- ``M_s = 6 dB``: |S| may peak at 2 (Table 1's 50 dB lets |S| reach 316 above w_b, and puts
  the 0 dB crossing of W_e^-1 near w_b / M_s = 1.9 rad/s); now the crossing is near 150 rad/s;
- ``eps = 1e-4``: near-integral action (|W_e^-1(0)| = 2e-4), as the PID's integrator;
- ``w_bc = 1e4`` with ``M_u = 50 dB``: |KS| <= 316 N/N, so a 10 N step asks for about the
  motor's 2600 N at most, and the controller rolls off well below the 10 kHz rate's Nyquist band;
- ``w_d = 6``: weights eq. 7's input disturbance w_1 so that the controller does not cancel the
  slow plant pole (6.3 rad/s), which is what makes it reject input disturbances better than the PID.
"""

TUNED_IMPEDANCE_WEIGHTS = Weights(
    ms_db=6.0, wb=30.0, eps=1e-4, mu_db=60.0, wbc=1e4, eps1=0.01, w_d=1.0, name="tuned"
).validate()
"""seasim's impedance-control weights (position error in mm, force in N), NOT the paper's.

Rendering K_v = 60 N/mm through a 78.9 N/mm spring needs a position loop of several hundred N/mm
well past Z's corner (60 rad/s): ``M_u = 60 dB`` (|KS| <= 1000 N/mm), |S| <= 2 above
``w_b / M_s = 15 rad/s``, near-integral action (``eps = 1e-4``). Table 1's 50 dB / 600 rad/s form
asks for ~2 rad/s and leaves |K(0)| far below the ~3.4 K_v that a 3 dB fit needs.
"""

ROBUST_WEIGHTS = TUNED_WEIGHTS.replace(name="robust")
"""Performance weights of the ``robust`` force set: the ``tuned`` W_e, W_u, w_d (they define the
robust-performance block of the mu analysis and gamma); the ``robust`` controller itself is a
multi-model fixed-structure 2-DOF law (:mod:`seasim.design.robust.synthesis`), not an S/KS synthesis."""

ROBUST_IMPEDANCE_WEIGHTS = TUNED_IMPEDANCE_WEIGHTS.replace(name="robust")
"""Performance weights of the ``robust`` impedance set (the ``tuned`` ones; the controller is the
multi-model cascade of :mod:`seasim.design.robust.synthesis`)."""

WEIGHT_SETS = {w.name: w for w in (PAPER_WEIGHTS, TUNED_WEIGHTS, ROBUST_WEIGHTS)}
"""Force-control weight sets by name."""

IMPEDANCE_WEIGHT_SETS = {w.name: w for w in (PAPER_WEIGHTS, TUNED_IMPEDANCE_WEIGHTS, ROBUST_IMPEDANCE_WEIGHTS)}
"""Impedance-control weight sets by name (the paper reuses Table 1 for the impedance design)."""


def weight_set(name: str | Weights, kind: str = "force") -> Weights:
    """The weight set ``name`` (``"paper"``/``"tuned"``/``"robust"``) for ``kind`` (``"force"``/``"impedance"``).

    A :class:`Weights` instance is validated and returned unchanged.
    """
    if isinstance(name, Weights):
        return name.validate()
    check(kind in ("force", "impedance"), "kind", kind, "one of force, impedance")
    sets = WEIGHT_SETS if kind == "force" else IMPEDANCE_WEIGHT_SETS
    check(name in sets, "weights", name, "one of " + ", ".join(sets))
    return sets[name]
