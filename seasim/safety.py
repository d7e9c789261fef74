"""A hardware-style safety layer: limits checked every control sample, then safe torque off.

:class:`SafeController` wraps any runtime controller. Each sample it checks, for every SEA,

- spring deflection beyond ``spring_deflection_m`` (the springs would bottom out),
- nut position beyond ``nut_travel_m`` (the screw's end stops),
- nut speed beyond ``nut_speed_m_s``,
- motor force saturated too long: the saturated fraction of time, averaged with a time
  constant ``saturation_s`` (an exponential moving average, so that a limit cycle that flips
  between +F_max and -F_max counts like a constant saturation), above ``saturation_duty``,

and on the first violation switches every motor off for good (safe torque off, F_m = 0),
recording when, which SEA and why. The checks read only hardware signals (potentiometer,
encoder, the controller's own command).
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass

import numpy as np

from .errors import check
from .params import SEAParams

__all__ = ["SafetyLimits", "SafeController"]

EXTRA_INPUTS = ("F_l", "x_m", "v_m")


@dataclass(frozen=True)
class SafetyLimits:
    """Trip thresholds; :meth:`for_sea` derives them from an SEA's design."""

    spring_deflection_m: float = 0.027
    """Largest admissible spring deflection, m (default: 90 % of the 30 mm travel)."""

    nut_travel_m: float = 0.09
    """Largest admissible nut excursion from the screw centre, m (90 % of the stroke)."""

    nut_speed_m_s: float = 0.25
    """Largest admissible nut speed, m/s (V_max = 0.2 m/s is the motor's no-load speed)."""

    saturation_s: float = 0.05
    """Time constant of the saturation average, s."""

    saturation_duty: float = 0.5
    """Largest admissible averaged fraction of time in force saturation, in (0, 1)."""

    f_max_N: float = 2600.0
    """Motor force limit at which the command counts as saturated, N."""

    def validate(self) -> "SafetyLimits":
        for name, value in asdict(self).items():
            check(isinstance(value, (int, float)) and value > 0 and not math.isnan(value), f"safety.{name}", value,
                  "a number > 0")
        return self

    @classmethod
    def for_sea(cls, p: SEAParams, margin: float = 0.9) -> "SafetyLimits":
        return cls(spring_deflection_m=margin * p.spring_travel, nut_travel_m=margin * p.nut_travel,
                   nut_speed_m_s=1.25 * p.v_max, f_max_N=p.f_max).validate()

    def __post_init__(self):
        check(0 < self.saturation_duty < 1, "safety.saturation_duty", self.saturation_duty, "a fraction in (0, 1)")


class SafeController:
    """Wrap ``inner`` with the checks of :class:`SafetyLimits` and a latching safe torque off."""

    REASONS = ("spring over-deflection", "nut end stop", "nut over-speed", "motor saturated too long")

    def __init__(self, inner, limits: SafetyLimits, k_s, dt: float, names=None):
        self.inner, self.limits, self.dt = inner, limits.validate(), float(dt)
        self.inputs = tuple(inner.inputs) + tuple(i for i in EXTRA_INPUTS if i not in inner.inputs)
        self.n_inner = len(inner.inputs)
        self.idx = {name: self.inputs.index(name) for name in EXTRA_INPUTS}
        self.n = getattr(inner, "n", np.size(k_s))
        self.names = tuple(names) if names is not None else tuple(f"sea{i}" for i in range(self.n))
        self.k_s = np.broadcast_to(np.asarray(k_s, float), (self.n,)).copy()
        self.v_inner = np.zeros((self.n, self.n_inner))
        self.sat_avg = np.zeros(self.n)
        self.sat_decay = math.exp(-dt / limits.saturation_s)
        self.saturated = np.zeros(self.n)
        self.reset()

    @property
    def n_states(self) -> int:
        return self.inner.n_states

    def reset(self) -> None:
        self.inner.reset()
        self.sat_avg[:] = 0.0
        self.tripped = False
        self.trip = None
        self.k = 0

    def update(self, v: np.ndarray, out: np.ndarray) -> None:
        if self.tripped:
            out[:] = 0.0
            self.k += 1
            return
        lim = self.limits
        defl = np.abs(v[:, self.idx["F_l"]]) / self.k_s
        bad = (defl > lim.spring_deflection_m, np.abs(v[:, self.idx["x_m"]]) > lim.nut_travel_m,
               np.abs(v[:, self.idx["v_m"]]) > lim.nut_speed_m_s, self.sat_avg > lim.saturation_duty)
        for r, mask in enumerate(bad):
            if mask.any():
                i = int(np.flatnonzero(mask)[0])
                self.tripped = True
                self.trip = {"time_s": self.k * self.dt, "sample": self.k, "sea": self.names[i],
                             "reason": self.REASONS[r],
                             "spring_deflection_m": float(defl[i]), "x_m_m": float(v[i, self.idx["x_m"]]),
                             "v_m_m_per_s": float(v[i, self.idx["v_m"]])}
                out[:] = 0.0
                self.k += 1
                return
        self.v_inner[:] = v[:, : self.n_inner]
        self.inner.update(self.v_inner, out)
        np.greater_equal(np.abs(out), lim.f_max_N, out=self.saturated, casting="unsafe")
        self.sat_avg *= self.sat_decay
        self.sat_avg += (1.0 - self.sat_decay) * self.saturated
        self.k += 1

    def state_vector(self, out: np.ndarray) -> None:
        self.inner.state_vector(out)
