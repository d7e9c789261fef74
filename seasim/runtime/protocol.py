"""The controller contract: what :class:`~seasim.runtime.ControlLoop` and the wrappers may rely on.

:class:`Controller` is the one interface of every runtime controller (the force and impedance laws,
the exo cascade, and the wrappers that compose around a controller: drive, safety layer, sensor
faults). Its required members are the ones the control loop calls per sample (``update``) or at
set-up (``inputs``, ``n``, ``n_states``, ``reset``, ``state_vector``); the optional capabilities
(the loop's input array ``v``, a fusable ``linear_core``, a ``native_update``, the anti-windup laws a
drive may condition, a safe torque off that can trip, trace ``columns`` and ``annotate``) are
members too, with the defaults of :class:`ControllerBase`, so no caller has to probe for them.

:class:`ControllerWrapper` is the base of a controller around an ``inner`` one (in the manner of
mjlab's actuator wrappers): it forwards the state, the trip, the conditioned laws and the trace
members to ``inner``; a wrapper overrides what it changes. The capabilities are resolved once, when
a loop or a wrapper is built, never in the per-sample path.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING, Callable, Protocol, runtime_checkable

import numpy as np

if TYPE_CHECKING:
    from ..native.callback import NativeUpdate
    from ..trace import Trace

__all__ = ["Controller", "ControllerBase", "ControllerWrapper", "ConditionedLaw", "JointControl", "LinearCore"]

ConditionedLaw = tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]
"""``(X, g, sea_idx, a)``: an anti-windup law's conditioned states ``X`` (rows, m, a view), their gains
``g`` (m,) per newton of command change, the SEA of each row (rows,) and the law's own limit ``a`` (rows,), N
(:class:`seasim.controllers.windup.DriveConditioning`)."""


@dataclass(frozen=True)
class LinearCore:
    """The linear part of a controller's update, which :class:`~seasim.runtime.ControlLoop` fuses into its own.

    One sample is ``[x_next; u] = M @ [x; v]`` (``v`` the inputs, SEA-major, as ``update``
    receives them); ``on_saturation(x_next, u)``, if given, corrects ``x_next`` in place in the
    samples where some ``|u|`` exceeds ``limit`` (a PID's anti-windup).
    """

    M: np.ndarray
    """``(n_x + n, n_x + n * n_inputs)``: rows ``[x_next; u]``, columns ``[x; v]``."""

    x: np.ndarray
    """The controller's state vector ``(n_x,)``, written back when the loop ends."""

    limit: float = float("inf")
    """Commands within +-limit need no correction."""

    on_saturation: Callable[[np.ndarray, np.ndarray], None] | None = None
    """``(x_next, u)``: correct the next state in place after a sample with ``|u| > limit``."""

    native_anti_windup: dict | None = None
    """``on_saturation`` as data, for the native loop: ``{"offset", "stride", "gain", "u_max"}`` means
    ``x_next[offset + stride i] += gain (clip(u_i, +-u_max_i) - u_i)`` (None: no native form)."""


@runtime_checkable
class JointControl(Protocol):
    """What a joint-space controller (the exo's cascade) shows of itself: where q is read, its reference
    table, and the force references it logged."""

    q_adr: np.ndarray
    """``sensordata`` address of each SEA's joint angle sensor."""
    q_ref: np.ndarray
    """Joint reference, rad, (n_samples, n)."""
    F_ref: np.ndarray
    """Force reference of the last sample, N, (n,)."""
    log_F_ref: np.ndarray
    """Force reference of each logged sample, N, (n_log, n)."""
    n_log: int
    """Samples logged."""


@runtime_checkable
class Controller(Protocol):
    """A discrete controller for ``n`` SEAs, run by the control loop once per control sample."""

    @property
    def kind(self) -> str:
        """Short name of the controller's type (``"pid"``, ``"linear"``, ``"drive"``, ...)."""
        ...

    @property
    def inputs(self) -> tuple[str, ...]:
        """Names of the input signals per SEA, in order (references and measurements)."""
        ...

    @property
    def n(self) -> int:
        """Number of SEAs."""
        ...

    @property
    def n_states(self) -> int:
        """States per SEA that :meth:`state_vector` writes."""
        ...

    @property
    def dt(self) -> float:
        """Control period the controller was made for, s (NaN: any)."""
        ...

    @property
    def rate_hz(self) -> float:
        """Control rate, Hz (``1 / dt``; NaN: any)."""
        ...

    @property
    def v(self) -> np.ndarray | None:
        """A C-contiguous ``(n, len(inputs))`` array the loop writes the inputs into (no copy), or None."""
        ...

    @property
    def can_trip(self) -> bool:
        """The controller (or one inside it) may switch the motors off (a safe torque off)."""
        ...

    @property
    def tripped(self) -> bool:
        """The safe torque off is latched (always False where ``can_trip`` is False)."""
        ...

    def reset(self) -> None:
        """Forget all state; the next update is sample 0."""
        ...

    def update(self, v: np.ndarray, out: np.ndarray) -> None:
        """One sample: inputs ``v`` (n, len(inputs)) -> motor force commands ``out`` (n,), N."""
        ...

    def state_vector(self, out: np.ndarray) -> None:
        """Write the states ``(n, n_states)`` into ``out``."""
        ...

    def linear_core(self) -> LinearCore | None:
        """The update as a :class:`~seasim.runtime.LinearCore` the loop fuses with its own, or None."""
        ...

    def native_update(self) -> NativeUpdate | str | None:
        """The update as C for the native loop, a one-line reason why not, or None (no native form)."""
        ...

    def conditioned_laws(self, idx: np.ndarray) -> list[ConditionedLaw]:
        """The anti-windup laws inside, for the SEAs ``idx`` (one per row), that a drive may condition."""
        ...

    def columns(self, k: int) -> dict[str, np.ndarray]:
        """The controller's own trace columns of the first ``k`` samples."""
        ...

    def annotate(self, trace: Trace) -> Trace:
        """Add the controller's records (e.g. a trip) to ``trace``; returns it."""
        ...

    def joint_control(self) -> JointControl | None:
        """The joint-space controller inside (what a video panel shows of q and q_ref), or None."""
        ...


class ControllerBase:
    """Defaults of the optional members of :class:`Controller`: a law without any of them.

    A subclass defines ``kind``, ``inputs``, ``n``, ``n_states`` (0 here), ``reset`` and ``update``;
    it overrides what it has of the rest.
    """

    kind: str = "controller"
    v: np.ndarray | None = None
    dt: float = math.nan

    @property
    def n_states(self) -> int:
        """States per SEA: none."""
        return 0

    @property
    def rate_hz(self) -> float:
        """``1 / dt``, Hz (NaN where ``dt`` is not a period)."""
        return 1.0 / self.dt if self.dt > 0 else math.nan

    @property
    def can_trip(self) -> bool:
        """No safe torque off."""
        return False

    @property
    def tripped(self) -> bool:
        """Never tripped."""
        return False

    def state_vector(self, out: np.ndarray) -> None:
        """No states: nothing to write."""

    def linear_core(self) -> LinearCore | None:
        """Not fusable."""
        return None

    def native_update(self) -> NativeUpdate | str | None:
        """No native form."""
        return None

    def conditioned_laws(self, idx: np.ndarray) -> list[ConditionedLaw]:
        """No anti-windup law to condition."""
        return []

    def columns(self, k: int) -> dict[str, np.ndarray]:
        """No trace columns."""
        return {}

    def annotate(self, trace: Trace) -> Trace:
        """Nothing to add."""
        return trace

    def joint_control(self) -> JointControl | None:
        """No joint-space controller."""
        return None


class ControllerWrapper(ControllerBase):
    """A controller around ``inner``: forwards the states, the trip, the conditioned laws and the trace.

    Parameters
    ----------
    inner : Controller
        The wrapped controller.
    """

    kind = "wrapper"

    def __init__(self, inner: Controller):
        self.inner = inner

    @property
    def n_states(self) -> int:
        """The inner controller's."""
        return self.inner.n_states

    @property
    def can_trip(self) -> bool:
        """The inner controller's."""
        return self.inner.can_trip

    @property
    def tripped(self) -> bool:
        """The inner controller's."""
        return self.inner.tripped

    def state_vector(self, out: np.ndarray) -> None:
        """The inner controller's states."""
        self.inner.state_vector(out)

    def conditioned_laws(self, idx: np.ndarray) -> list[ConditionedLaw]:
        """The inner controller's (the command reaching the drive is its output)."""
        return self.inner.conditioned_laws(idx)

    def columns(self, k: int) -> dict[str, np.ndarray]:
        """The inner controller's columns."""
        return self.inner.columns(k)

    def annotate(self, trace: Trace) -> Trace:
        """The inner controller's annotation."""
        return self.inner.annotate(trace)

    def joint_control(self) -> JointControl | None:
        """The inner controller's."""
        return self.inner.joint_control()
