"""A walking reference from a central pattern generator (synthetic: not measured gait data).

The paper names CPG-generated references as future work; seasim ships no normative gait data
set, so the reference of ``exo_gait`` and ``exo_transparency`` is the output of this CPG:

- two phase oscillators (left, right), ``dphi_i/dt = 2 pi / T + k_c sin(phi_j - phi_i - pi)``,
  coupled so that they lock half a cycle apart (Kuramoto coupling with a pi offset). They are
  integrated with the explicit Euler method at the sample rate; started in anti-phase they stay
  there exactly.
- each joint angle is a fixed waveform of its leg's phase, a constant plus periodic von Mises
  bumps ``a exp(kappa (cos(phi - mu) - 1))`` (smooth and periodic, with analytic derivatives).

The bump parameters (:data:`CPG_WAVEFORMS`) are seasim's design: chosen to give the familiar
*shape* of sagittal walking (hip flexed ~30 deg at heel strike and extended ~10 deg late in
stance; knee with a small stance flexion and a ~55 deg swing peak; ankle plantarflexion at
push-off). They are not a fit to any data set and must not be presented as normative data.
Angles use the exo's signs: positive = flexion (hip, knee) or dorsiflexion (ankle); phase 0 is
heel strike of that leg.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from ...errors import check
from ...model.names import GAIT_ROLES

__all__ = ["Bump", "JointWaveform", "CPG_WAVEFORMS", "CPG", "gait_reference"]


@dataclass(frozen=True)
class Bump:
    """``amplitude * exp(kappa * (cos(phi - 2 pi centre) - 1))``: a periodic bump of the phase."""

    amplitude: float
    """Peak height, rad."""
    centre: float
    """Where the bump peaks, fraction of the gait cycle in [0, 1)."""
    kappa: float
    """Concentration (larger: narrower; the width is about 1 / sqrt(kappa) rad of phase)."""


@dataclass(frozen=True)
class JointWaveform:
    """A joint angle as a function of its leg's phase: ``offset + sum of bumps`` (rad)."""

    offset: float
    bumps: tuple = field(default_factory=tuple)

    def __call__(self, phi: np.ndarray, order: int = 0) -> np.ndarray:
        """The angle (``order=0``) or its first / second phase derivative (1, 2) at phase ``phi``."""
        phi = np.asarray(phi, float)
        out = np.full_like(phi, self.offset if order == 0 else 0.0)
        for b in self.bumps:
            x = phi - 2.0 * math.pi * b.centre
            g = b.amplitude * np.exp(b.kappa * (np.cos(x) - 1.0))
            if order == 0:
                out += g
            elif order == 1:
                out += -b.kappa * np.sin(x) * g
            else:
                out += (b.kappa**2 * np.sin(x) ** 2 - b.kappa * np.cos(x)) * g
        return out


_D = math.radians
CPG_WAVEFORMS = {
    # hip: flexed at heel strike, extends through stance, flexes again in swing
    "hip": JointWaveform(_D(-13.0), (Bump(_D(43.0), 0.92, 1.2),)),
    # knee: loading-response flexion at ~15 %, swing peak at ~72 % of the cycle
    "knee": JointWaveform(_D(5.0), (Bump(_D(12.0), 0.14, 18.0), Bump(_D(50.0), 0.72, 5.0))),
    # ankle: dorsiflexion rising through stance, plantarflexion at push-off (~62 %)
    "ankle": JointWaveform(_D(0.0), (Bump(_D(10.0), 0.42, 6.0), Bump(_D(-18.0), 0.63, 14.0), Bump(_D(3.0), 0.85, 6.0))),
}
"""seasim's synthetic joint waveforms (design choices, see the module docstring)."""


@dataclass(frozen=True)
class CPG:
    """Two coupled phase oscillators driving :data:`CPG_WAVEFORMS` for both legs."""

    period_s: float = 1.6
    """Gait cycle period T, s (1.6 s: a slow, gait-trainer cadence; see models/exo/README.md)."""
    coupling: float = 5.0
    """Phase coupling gain k_c, 1/s, pulling the legs to half a cycle apart."""
    phase0: float = 0.0
    """Initial phase of the left leg, rad (the right starts at phase0 + pi)."""

    def validate(self) -> "CPG":
        check(
            isinstance(self.period_s, (int, float)) and 0.4 <= self.period_s <= 10.0,
            "--period",
            self.period_s,
            "a gait cycle period in [0.4, 10] s",
        )
        check(self.coupling >= 0, "CPG.coupling", self.coupling, "a gain >= 0 1/s")
        return self

    def phases(self, n: int, dt: float, phase0_right: float | None = None) -> np.ndarray:
        """(n, 2) left/right phases at t_k = k dt and their rates ((n, 2), rad/s) as a tuple."""
        self.validate()
        w = 2.0 * math.pi / self.period_s
        phi = np.zeros((n, 2))
        rate = np.zeros((n, 2))
        p = np.array([self.phase0, self.phase0 + math.pi if phase0_right is None else phase0_right])
        for k in range(n):
            phi[k] = p
            d = p[::-1] - p - math.pi
            rate[k] = w + self.coupling * np.sin(d)
            p = p + dt * rate[k]
        return phi, rate


def gait_reference(n: int, rate_hz: float, cpg: CPG = CPG(), joints=None, ramp_s: float = 0.5):
    """Joint reference (q, qd), each (n, 6), for the SEAs ``joints`` at ``rate_hz``.

    ``joints`` are names ``<hip|knee|ankle>_<l|r>`` (default: :data:`~seasim.model.names.GAIT_ROLES`, the
    exo's order, left leg first).
    The first ``ramp_s`` blend smoothly (raised cosine) from the phase-0 posture of each leg,
    held still, into the gait, so the run does not start with a velocity step.
    """
    joints = tuple(joints or GAIT_ROLES)
    dt = 1.0 / rate_hz
    phi, rate = cpg.phases(n, dt)
    t = np.arange(n) * dt
    q = np.zeros((n, len(joints)))
    qd = np.zeros_like(q)
    for j, name in enumerate(joints):
        kind, side = name.rsplit("_", 1)
        check(kind in CPG_WAVEFORMS and side in "lr", "joint", name, "hip|knee|ankle _l|_r")
        wf, leg = CPG_WAVEFORMS[kind], 0 if side == "l" else 1
        q[:, j] = wf(phi[:, leg])
        qd[:, j] = wf(phi[:, leg], 1) * rate[:, leg]
    if ramp_s > 0:
        # blend from the initial posture: q = q0 + s(t) (q_gait - q0), s a raised cosine
        s = np.where(t < ramp_s, 0.5 - 0.5 * np.cos(np.pi * np.minimum(t, ramp_s) / ramp_s), 1.0)
        sd = np.where(t < ramp_s, 0.5 * np.pi / ramp_s * np.sin(np.pi * np.minimum(t, ramp_s) / ramp_s), 0.0)
        q0 = q[0].copy()
        qd = s[:, None] * qd + sd[:, None] * (q - q0)
        q = q0 + s[:, None] * (q - q0)
    return q, qd
