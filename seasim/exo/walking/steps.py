"""Step timing from the CPG and the planned footholds: which foot is where, and when.

The CPG of :mod:`seasim.exo.control.gait` (two phase oscillators locked half a cycle apart) sets the
timing: a leg is in swing while its phase lies in the last ``swing_fraction`` of the cycle
(phase 0 = heel strike), so each cycle has two single-support and two double-support phases
of ``(0.5 - swing_fraction)`` of a cycle each. The walk starts and ends standing with the feet
side by side. Footholds are the ankle positions x along the walkway: the first step (left
foot) lands one step length ahead, every later one a stride (two step lengths) ahead of where
that foot was, and the last step brings the swing foot beside the other one.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ...errors import check
from ..control.gait import CPG

__all__ = ["GaitParams", "Swing", "step_schedule"]


@dataclass(frozen=True)
class GaitParams:
    """The walking reference's parameters (seasim choices, see docs/walking.md)."""

    period_s: float = 1.6
    """Gait cycle (stride) period, s (1.6 s: a slow gait-trainer cadence, as exo_gait)."""
    step_length: float = 0.20
    """Distance between consecutive footholds of opposite feet, m."""
    steps: int = 12
    """Number of steps (swings), the closing step included."""
    swing_fraction: float = 0.4
    """Fraction of the cycle a leg swings (the rest is stance)."""
    clearance: float = 0.04
    """Peak lift of the swing foot's sole above the floor, m."""
    pelvis_height: float = 0.905
    """Planned hip joint centre height above the floor, m."""
    zmp_offset: float = 0.04
    """Planned ZMP ahead of the stance ankle in single support, m (inside the sole: heel -0.06, toe 0.206)."""
    stand_s: float = 1.0
    """Standing time before the first and after the last step, s."""

    def validate(self) -> "GaitParams":
        check(
            isinstance(self.period_s, (int, float)) and 0.8 <= self.period_s <= 6.0,
            "--period",
            self.period_s,
            "a gait cycle period in [0.8, 6] s",
        )
        check(
            isinstance(self.step_length, (int, float)) and 0.0 <= self.step_length <= 0.45,
            "--step-length",
            self.step_length,
            "metres in [0, 0.45]",
        )
        check(isinstance(self.steps, int) and 1 <= self.steps <= 200, "--steps", self.steps, "an integer in [1, 200]")
        check(
            0.2 <= self.swing_fraction <= 0.48,
            "GaitParams.swing_fraction",
            self.swing_fraction,
            "a fraction of the cycle in [0.2, 0.48]",
        )
        check(0.0 < self.clearance <= 0.15, "--clearance", self.clearance, "metres in (0, 0.15]")
        check(0.6 <= self.pelvis_height <= 1.0, "--pelvis-height", self.pelvis_height, "metres in [0.6, 1.0]")
        check(-0.06 < self.zmp_offset < 0.2, "GaitParams.zmp_offset", self.zmp_offset, "metres in (-0.06, 0.2)")
        check(0.2 <= self.stand_s <= 5.0, "GaitParams.stand_s", self.stand_s, "seconds in [0.2, 5]")
        return self


@dataclass(frozen=True)
class Swing:
    """One planned step."""

    leg: int
    """0 = left, 1 = right."""
    t0: float
    """Toe-off (swing start), s."""
    t1: float
    """Heel strike (swing end), s."""
    x0: float
    """Ankle x where the foot leaves, m."""
    x1: float
    """Planned foothold (ankle x where it lands), m."""


def step_schedule(p: GaitParams, dt: float = 1e-3) -> list:
    """The planned :class:`Swing` list of the walk, timed by the CPG (integrated at ``dt``)."""
    p.validate()
    T, sf = p.period_s, p.swing_fraction
    # the left leg at toe-off (phase 2 pi (1 - sf)) when the walk starts, the right half a cycle on
    phase0 = 2 * math.pi * (0.5 - sf)
    n = int(round((p.stand_s + (p.steps + 2) * 0.5 * T) / dt)) + 2
    phi, _ = CPG(T, phase0=phase0 - math.pi).phases(n, dt)  # the CPG's clock starts at the first toe-off
    t = np.arange(n) * dt
    cyc = (phi / (2 * math.pi)) % 1.0
    swinging = cyc >= 1.0 - sf
    swings, x = [], [0.0, 0.0]
    events = []
    for leg in (0, 1):
        s = swinging[:, leg]
        on = np.flatnonzero(s[1:] & ~s[:-1]) + 1
        off = np.flatnonzero(~s[1:] & s[:-1]) + 1
        if s[0]:
            on = np.r_[0, on]
        for a in on:
            b = off[off > a]
            if len(b):
                events.append((t[a], t[b[0]], leg))
    events.sort()
    for k, (a, b, leg) in enumerate(events[: p.steps]):
        last = k == p.steps - 1
        x_new = x[1 - leg] if last else (p.step_length if k == 0 else x[1 - leg] + p.step_length)
        swings.append(Swing(leg, a + p.stand_s, b + p.stand_s, x[leg], x_new))
        x[leg] = x_new
    check(len(swings) == p.steps, "gait plan", len(swings), f"{p.steps} steps from the CPG")
    return swings
