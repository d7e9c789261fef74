"""Replay a run's applied commands through :func:`simulate`: the same trajectory and work, no controller.

A cost comparison of "with the controller" and "without it" must hold everything else equal. The
trajectory: a bare ``mj_step`` from the same start follows another motion (the exo falls instead
of walking), and contacts and constraint counts make the step cost depend on the motion. And the
work around the physics: :func:`simulate` checks for divergence every ``check_s`` (and saves the
state), records every sample and assembles the trace; a run without those would credit their cost
to the controller.

:func:`replay` therefore runs the very same :func:`simulate` from the same start state, over the same
span, with the same ``check_s`` and energy bound, but with the controller replaced by
:func:`replay_law`: a feed-through that applies the commands the run applied (``<sea>/F_m_N``, held
over each control period) and the disturbance it applied (``<sea>/w_N``). In the native loop that
is the fused ``u_k = M_f [window_k; r_k]`` with ``M_f = [0 | I]``: one small matrix-vector product,
the clip and the write of ``d.ctrl``, the same sample test, log table and trace as any run. What
the comparison leaves out is exactly the controller: its law, its drive and world models, its
logs. The replayed trace says how far the replayed motion is from the recorded one (zero when
nothing else acted on the model: the replay is then bit for bit the same motion).
"""

from __future__ import annotations

import time
from collections.abc import Sequence
from typing import Any

import control
import mujoco
import numpy as np

from ..errors import check
from ..trace import Trace
from .channels import MEASUREMENTS, SEAChannels
from .linear import LinearController
from .simulate import simulate

__all__ = ["replay", "replay_law"]


def replay_law(n: int, rate_hz: float) -> LinearController:
    """The controller of a replay: ``u = F_ref`` for each of ``n`` SEAs (no state, no feedback), at ``rate_hz`` Hz."""
    ss = control.ss(np.zeros((0, 0)), np.zeros((0, 1)), np.zeros((1, 0)), np.ones((1, 1)), 1.0 / rate_hz)
    return LinearController(ss, ("F_ref",), n)


def replay(
    model: mujoco.MjModel,
    state0: np.ndarray,
    trace: Trace,
    channels: SEAChannels,
    seconds: float,
    check_s: float = 0.05,
    max_power_W: float | None = None,
    energy_slack_J: float = 1.0,
    native: str | None = None,
    observers: Sequence[Any] = (),
) -> dict:
    """Run :func:`simulate` from ``state0`` (``mjSTATE_FULLPHYSICS``) with ``trace``'s applied commands.

    Parameters
    ----------
    model : mujoco.MjModel
        The model the trace was recorded on; no control callback may be installed.
    state0 : ndarray
        The full physics state the recorded run started from.
    trace : Trace
        A :class:`~seasim.runtime.ControlLoop` trace (``t_s``, ``<sea>/F_m_N``, ``<sea>/w_N``,
        ``<sea>/F_l_N``, the measurements; ``rate_hz`` in its meta).
    channels : SEAChannels
        The SEAs of the run (motor and disturbance actuator ids).
    seconds : float
        Simulated time to replay, s (capped at the trace's length).
    check_s, max_power_W, energy_slack_J : float
        Those of the recorded run's :func:`simulate` (the same divergence checks), s, W, J.
    native : str, optional
        The control callback of the replay (``"auto"``, ``"on"``, ``"off"``; None: :func:`simulate`'s default).
    observers : sequence, optional
        :func:`simulate`'s observers for the replay (those of the recorded run that are part of the
        loop's work, so that the two runs' timings compare like with like).

    Returns
    -------
    dict
        ``seconds`` replayed, ``wall_s`` and ``cpu_s`` of the :func:`simulate` call (wall clock and
        this thread's CPU time), ``real_time_factor`` (simulated s per wall s),
        ``real_time_factor_cpu`` (per CPU s), ``native`` (which callback ran, the trace's note),
        ``max_force_deviation_N`` (the largest difference between the replayed and the recorded
        ``<sea>/F_l_N``) and ``max_measurement_deviation`` (the largest over every measured column,
        in its unit; both 0 when the replay is the same motion).
    """
    check(mujoco.get_mjcb_control() is None, "control callback", "installed", "none while replaying")
    h = model.opt.timestep
    rate = float(trace.meta["rate_hz"])
    sps = int(round(1.0 / (rate * h)))
    n_samples = min(len(trace), int(round(seconds * rate)))
    check(n_samples >= 1, "seconds", seconds, f"at least one control period ({1 / rate:g} s)")
    names = channels.names
    applied = np.column_stack([trace[f"{sea}/F_m_N"][:n_samples] for sea in names])
    w = np.column_stack([trace[f"{sea}/w_N"][:n_samples] for sea in names])
    data = mujoco.MjData(model)
    mujoco.mj_setState(model, data, np.asarray(state0, float), mujoco.mjtState.mjSTATE_FULLPHYSICS)
    law = replay_law(channels.n, rate)
    # the applied command goes out at its own sample (delay 0): the recorded run's delayed command
    wall, cpu = time.perf_counter(), time.thread_time()
    again = simulate(
        model,
        law,
        n_samples * sps * h,
        rate,
        {"F_ref": applied},
        disturbance=w if np.any(w) else None,
        channels=channels,
        delay_samples=0,
        data=data,
        check_s=check_s,
        max_power_W=max_power_W,
        energy_slack_J=energy_slack_J,
        native=native,
        observers=observers,
    )
    wall, cpu = time.perf_counter() - wall, time.thread_time() - cpu
    span = n_samples * sps * h
    k = min(len(again), n_samples)
    force = max(float(np.max(np.abs(again[f"{sea}/F_l_N"][:k] - trace[f"{sea}/F_l_N"][:k]))) for sea in names)
    meas = 0.0
    for sea in names:
        for name, (_, _, unit) in MEASUREMENTS.items():
            col = f"{sea}/{name}_{unit}"
            if col in trace.columns:
                meas = max(meas, float(np.max(np.abs(again[col][:k] - trace[col][:k]))))
    return {
        "seconds": span,
        "wall_s": wall,
        "cpu_s": cpu,
        "real_time_factor": span / wall,
        "real_time_factor_cpu": span / cpu if cpu > 0 else None,
        "native": again.meta.get("native"),
        "max_force_deviation_N": force,
        "max_measurement_deviation": meas,
    }
