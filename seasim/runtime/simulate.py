"""Run a model for a duration with a controller in the loop, diagnosing divergence."""

from __future__ import annotations

import contextlib
import contextvars
from collections.abc import Iterator, Sequence
from typing import Any

import mujoco
import numpy as np
from numpy.typing import ArrayLike

from ..errors import SimulationDiverged, check
from ..trace import Trace
from .channels import SEAChannels, element_id
from .divergence import diagnose, mechanical_energy
from .loop import ControlLoop
from .protocol import Controller

__all__ = ["simulate", "native_default"]

_NATIVE = contextvars.ContextVar("seasim_native", default="auto")


@contextlib.contextmanager
def native_default(mode: str) -> Iterator[None]:
    """Within the block, :func:`simulate` calls that do not name ``native`` use ``mode``
    (how a scenario's ``--native auto|on|off`` reaches every run it makes)."""
    check(mode in ("auto", "on", "off"), "--native", mode, "one of auto, on, off")
    token = _NATIVE.set(mode)
    try:
        yield
    finally:
        _NATIVE.reset(token)


def simulate(
    model: mujoco.MjModel,
    controller: Controller,
    duration: float,
    rate_hz: float,
    references: dict,
    disturbance: ArrayLike | None = None,
    channels: SEAChannels | None = None,
    delay_samples: int = 1,
    data: mujoco.MjData | None = None,
    keyframe: str | None = None,
    meta: dict | None = None,
    check_s: float = 0.05,
    log_states: bool = False,
    observers: Sequence[Any] = (),
    max_power_W: float | None = None,
    energy_slack_J: float = 1.0,
    native: str | None = None,
) -> Trace:
    """Run ``model`` for ``duration`` s with ``controller`` in the control callback.

    Returns the trace sampled at the control rate. Every ``check_s`` of simulated time (between
    ``mj_step`` calls, never inside the control loop's hot path) the state is checked; on
    divergence it raises :class:`~seasim.errors.SimulationDiverged` carrying the partial trace
    (``complete = False``, ``stop_reason``), the time, the SEA and the quantity that diverged,
    and the state at the last check that passed (``mjSTATE_FULLPHYSICS``). Ctrl-C raises
    ``KeyboardInterrupt`` with the partial trace as ``.trace``. Divergence is:

    - a MuJoCo warning (``d.warning``: bad qacc/ctrl, contact or constraint buffers full, ...);
    - a non-finite ``qpos``, ``qvel`` or ``qacc``;
    - with ``max_power_W``: mechanical energy (:func:`mechanical_energy`) growing faster than the
      actuators could supply, ``E(t) - E(t0) > max_power_W * (t - t0) + energy_slack_J``. A physical
      system cannot gain more energy than its sources deliver, so this catches a numerical
      blow-up before it reaches Inf. The bound is the caller's physical choice (the bench uses
      F_max V_max per SEA, four times what a DC motor with the line F = F_max - b_m v can deliver).

    ``observers`` (video writers, live viewers, progress bars) have a ``period_s`` and are
    called as ``observer(model, data, loop)`` at t0 and every ``period_s`` of simulated time,
    between ``mj_step`` calls; they may call ``mj_forward`` (renderers do), which never
    advances the controller. They read the state; they must not change it.

    ``native`` (``"auto"``, ``"on"``, ``"off"``; None: that of :func:`native_default`, else
    ``"auto"``) picks the control callback: the C one of
    :mod:`seasim.native` (auto: when a C compiler is found and the controller has a native law) or
    the Python one; both follow the same semantics, and the trace's ``info["native"]`` says which ran.
    """
    check(duration > 0, "duration", duration, "a positive number of seconds")
    check(check_s > 0, "check_s", check_s, "a check period > 0 s")
    check(max_power_W is None or max_power_W >= 0, "max_power_W", max_power_W, "None or a power >= 0 W")
    channels = channels or SEAChannels.from_model(model)
    data = data if data is not None else mujoco.MjData(model)
    if keyframe is not None:
        mujoco.mj_resetDataKeyframe(model, data, element_id(model, mujoco.mjtObj.mjOBJ_KEY, keyframe))
    h = model.opt.timestep
    n_steps = int(round(duration / h))
    sps = max(1, round(1 / (rate_hz * h)))
    loop = ControlLoop(
        model,
        data,
        controller,
        channels,
        rate_hz,
        references,
        disturbance,
        delay_samples,
        n_log=-(-n_steps // sps),
        log_states=log_states,
        native=_NATIVE.get() if native is None else native,
    )
    # event schedule in whole steps: divergence checks and observers
    periods = [max(1, int(round(check_s / h)))] + [max(1, int(round(o.period_s / h))) for o in observers]
    due = list(periods)
    meta = dict(meta or {})
    spec = mujoco.mjtState.mjSTATE_FULLPHYSICS
    good = np.zeros(mujoco.mj_stateSize(model, spec))  # state at the last check that passed
    mujoco.mj_getState(model, data, good, spec)
    good_t = float(data.time)
    t0 = float(data.time)
    if max_power_W is not None:
        # the positions and mass matrix of the start state (a fresh MjData has none yet); unlike
        # mj_forward this leaves the solver's warm start alone, so the run stays bit-identical
        mujoco.mj_kinematics(model, data)
        mujoco.mj_comPos(model, data)
        mujoco.mj_crb(model, data)
    e0 = mechanical_energy(model, data) if max_power_W is not None else 0.0
    done = 0
    with loop:
        try:
            for o in observers:
                o(model, data, loop)
            while done < n_steps:
                nxt = min(min(due), n_steps)
                loop.step(nxt - done)
                done = nxt
                if done >= due[0] or done == n_steps:
                    why = diagnose(model, data, channels)
                    if why is None and max_power_W is not None:
                        e = mechanical_energy(model, data)
                        bound = max_power_W * (data.time - t0) + energy_slack_J
                        if not (e - e0 <= bound):
                            why = (
                                f"mechanical energy grew by {e - e0:.6g} J since t0, more than the "
                                f"{bound:.6g} J the actuators can supply ({max_power_W:g} W)",
                                "mechanical energy",
                                channels.names[0] if channels.n == 1 else None,
                            )
                    if why:
                        message, quantity, sea = why
                        trace = loop.trace(
                            {
                                **meta,
                                "complete": False,
                                "stop_reason": message,
                                "diverged": {
                                    "time_s": float(data.time),
                                    "sea": sea,
                                    "quantity": quantity,
                                    "last_good_time_s": good_t,
                                },
                            }
                        )
                        raise SimulationDiverged(
                            message,
                            float(data.time),
                            trace,
                            sea=sea,
                            quantity=quantity,
                            last_state=good.copy(),
                            last_good_time=good_t,
                        )
                    mujoco.mj_getState(model, data, good, spec)
                    good_t = float(data.time)
                for i, o in enumerate(observers, start=1):
                    if done >= due[i]:
                        o(model, data, loop)
                for i in range(len(due)):
                    while due[i] <= done:
                        due[i] += periods[i]
        except KeyboardInterrupt as exc:
            exc.trace = loop.trace(  # type: ignore[attr-defined]
                {**meta, "complete": False, "stop_reason": "interrupted", "interrupted_at_s": float(data.time)}
            )
            raise
    return loop.trace({**meta, "complete": True})
