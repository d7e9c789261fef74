"""A hardware-style safety layer: limits checked every control sample, then safe torque off.

:class:`SafeController` wraps any runtime controller. Each sample it checks, for every SEA,

- spring deflection beyond ``spring_deflection_m`` (the springs would bottom out),
- nut position beyond ``nut_travel_m`` (the screw's end stops),
- nut speed beyond ``nut_speed_m_s``,
- motor force saturated too long: the saturated fraction of time, averaged with a time
  constant ``saturation_s`` (an exponential moving average, so that a limit cycle that flips
  between +F_max and -F_max counts like a constant saturation), above ``saturation_duty``,

and, on the exoskeleton (an :class:`ExoMonitor` passed as ``monitor``),

- a joint past its mechanical range by more than ``joint_margin_rad`` (into the end stop),
- a cuff interaction force (strap deflection and rate through the cuff's stiffness and
  damping, as a strain-gauge cuff reads it) above ``cuff_force_N``,

and on the first violation switches every motor off for good (safe torque off, F_m = 0),
recording when, which SEA (or cuff) and why. The checks read only hardware signals
(potentiometer, encoder, the controller's own command, the cuff and joint sensors).

:meth:`SafeController.annotate` writes the event into a trace: a ``safety/tripped`` column
(0 before the trip, 1 from the sample at which the motors went off) and ``meta["safety_trip"]``.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import asdict, dataclass
from typing import Protocol

import numpy as np
from numpy.typing import ArrayLike

from ..errors import check
from ..params import SEAParams
from ..runtime import Controller, ControllerWrapper
from ..trace import Trace

__all__ = ["SafetyLimits", "SafeController", "REASONS"]

EXTRA_INPUTS = ("F_l", "x_m", "v_m")

REASONS = (
    "spring over-deflection",
    "nut end stop",
    "nut over-speed",
    "motor saturated too long",
    "joint range",
    "cuff interaction force",
)
"""Every reason a trip can give, in the order the checks run."""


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

    joint_margin_rad: float = 0.01
    """Exo only: trip when a joint passes either end of its range by more than this, rad (it is
    pressing into the mechanical end stop; MuJoCo's joint limits are soft)."""

    cuff_force_N: float = 400.0
    """Exo only: largest admissible cuff interaction force, N (seasim's choice: about three times
    the peak of a normal gait cycle, half a body weight of a 80 kg wearer)."""

    def validate(self) -> "SafetyLimits":
        """Check every field (numbers > 0; the duty in (0, 1)); returns ``self``."""
        for name, value in asdict(self).items():
            check(
                isinstance(value, (int, float)) and not isinstance(value, bool) and value > 0 and not math.isnan(value),
                f"safety.{name}",
                value,
                "a number > 0",
            )
        check(0 < self.saturation_duty < 1, "safety.saturation_duty", self.saturation_duty, "a fraction in (0, 1)")
        return self

    @classmethod
    def for_sea(cls, p: SEAParams, margin: float = 0.9, **changes: float) -> "SafetyLimits":
        """Limits at ``margin`` of the SEA's spring and nut travel, 1.25 V_max and its F_max."""
        check(0 < margin <= 1, "safety margin", margin, "a fraction in (0, 1]")
        return cls(
            **{
                **dict(
                    spring_deflection_m=margin * p.spring_travel,
                    nut_travel_m=margin * p.nut_travel,
                    nut_speed_m_s=1.25 * p.v_max,
                    f_max_N=p.f_max,
                ),
                **changes,
            }
        ).validate()

    def __post_init__(self) -> None:
        check(0 < self.saturation_duty < 1, "safety.saturation_duty", self.saturation_duty, "a fraction in (0, 1)")

    def to_dict(self) -> dict:
        return asdict(self)


class Monitor(Protocol):
    """Extra checks a :class:`SafeController` runs every sample (:class:`seasim.exo.control.monitor.ExoMonitor`)."""

    def check(self) -> tuple[str, str, dict] | None:
        """``(reason, who, values)`` of a violation, or None."""
        ...


class SafeController(ControllerWrapper):
    """Wrap ``inner`` with the checks of :class:`SafetyLimits` and a latching safe torque off.

    Parameters
    ----------
    inner : Controller
        The runtime controller the layer guards.
    limits : SafetyLimits
    k_s : array_like
        Calibrated spring stiffness per SEA, N/m (turns F_l back into the potentiometer's deflection).
    dt : float
        Control period, s.
    names : sequence of str, optional
        SEA names, for the trip record.
    f_max : array_like, optional
        Motor force limit per SEA at which the command counts as saturated, N (default
        ``limits.f_max_N`` for all).
    monitor : object, optional
        Extra checks with ``check() -> (reason, who, values) | None`` run every sample after the
        SEA checks (:class:`ExoMonitor`).

    Attributes
    ----------
    tripped : bool
    trip : dict or None
        ``time_s`` (controller time since the start), ``sample``, ``sea``, ``reason`` (one of
        :data:`REASONS`) and the offending values.
    """

    REASONS = REASONS
    kind = "safety"

    def __init__(
        self,
        inner: Controller,
        limits: SafetyLimits,
        k_s: ArrayLike,
        dt: float,
        names: Sequence[str] | None = None,
        monitor: Monitor | None = None,
        f_max: ArrayLike | None = None,
    ) -> None:
        super().__init__(inner)
        self.limits, self.dt = limits.validate(), float(dt)
        check(self.dt > 0, "dt", dt, "a control period > 0 s")
        self.inputs = tuple(inner.inputs) + tuple(i for i in EXTRA_INPUTS if i not in inner.inputs)
        self.n_inner = len(inner.inputs)
        self.idx = {name: self.inputs.index(name) for name in EXTRA_INPUTS}
        self.n = inner.n
        self.names = tuple(names) if names is not None else tuple(f"sea{i}" for i in range(self.n))
        self.k_s = np.broadcast_to(np.asarray(k_s, float), (self.n,)).copy()
        self.monitor = monitor
        self.f_max = np.broadcast_to(np.asarray(limits.f_max_N if f_max is None else f_max, float), (self.n,)).copy()
        self.v_inner = np.zeros((self.n, self.n_inner))
        self.sat_avg = np.zeros(self.n)
        self.sat_decay = math.exp(-self.dt / limits.saturation_s)
        self.saturated = np.zeros(self.n)
        self.reset()

    @property
    def can_trip(self) -> bool:
        """The layer switches the motors off on a violation."""
        return True

    @property
    def tripped(self) -> bool:
        """The safe torque off is latched (until :meth:`reset`)."""
        return self._tripped

    def reset(self) -> None:
        """Forget the inner controller's state and the trip."""
        self.inner.reset()
        self.sat_avg[:] = 0.0
        self._tripped = False
        self.trip: dict | None = None
        self.k = 0

    def _trip(self, reason: str, who: str, values: dict, out: np.ndarray) -> None:
        self._tripped = True
        self.trip = {"time_s": self.k * self.dt, "sample": self.k, "sea": who, "reason": reason, **values}
        out[:] = 0.0
        self.k += 1

    def update(self, v: np.ndarray, out: np.ndarray) -> None:
        """One sample: the checks, then the inner controller's command (0 once tripped)."""
        if self._tripped:
            out[:] = 0.0
            self.k += 1
            return
        lim = self.limits
        defl = np.abs(v[:, self.idx["F_l"]]) / self.k_s
        x_m, v_m = v[:, self.idx["x_m"]], v[:, self.idx["v_m"]]
        bad = (
            defl > lim.spring_deflection_m,
            np.abs(x_m) > lim.nut_travel_m,
            np.abs(v_m) > lim.nut_speed_m_s,
            self.sat_avg > lim.saturation_duty,
        )
        for r, mask in enumerate(bad):
            if mask.any():
                i = int(np.flatnonzero(mask)[0])
                self._trip(
                    REASONS[r],
                    self.names[i],
                    {
                        "spring_deflection_m": float(defl[i]),
                        "x_m_m": float(x_m[i]),
                        "v_m_m_per_s": float(v_m[i]),
                        "saturation_duty": float(self.sat_avg[i]),
                    },
                    out,
                )
                return
        if self.monitor is not None:
            hit = self.monitor.check()
            if hit is not None:
                self._trip(*hit, out)
                return
        self.v_inner[:] = v[:, : self.n_inner]
        self.inner.update(self.v_inner, out)
        np.greater_equal(np.abs(out), self.f_max, out=self.saturated, casting="unsafe")
        self.sat_avg *= self.sat_decay
        self.sat_avg += (1.0 - self.sat_decay) * self.saturated
        self.k += 1

    def columns(self, k: int) -> dict[str, np.ndarray]:
        """The inner controller's own trace columns (e.g. :meth:`seasim.exo.control.cascade.ExoController.columns`),
        ``k`` rows: the samples after a trip, which the inner controller never ran, are NaN."""
        cols = self.inner.columns(k)
        for name, col in cols.items():
            if len(col) < k:
                cols[name] = np.concatenate([np.asarray(col, float), np.full(k - len(col), np.nan)])
        return cols

    def annotate(self, trace: Trace) -> Trace:
        """Log the trip in ``trace``: column ``safety/tripped`` and ``meta["safety_trip"]``; returns it.

        ``trip["time_s"]`` is controller time; the trace's own time of the trip sample is added
        as ``trip["trace_time_s"]``.
        """
        n = len(trace)
        col = np.zeros(n)
        trip = None
        if self.trip is not None:
            trip = dict(self.trip)
            k = int(trip["sample"])
            col[min(k, n) :] = 1.0
            if k < n:
                trip["trace_time_s"] = float(trace.t[k])
        trace.columns["safety/tripped"] = col
        trace.meta["safety_trip"] = trip
        trace.meta["safety_limits"] = self.limits.to_dict()
        return trace
