"""The control loop's record as a trace: the loop's table turned into named columns, once, after a run."""

from __future__ import annotations

from typing import Any

import mujoco
import numpy as np

from ..trace import Trace
from .channels import MEASUREMENTS, REF_UNITS

__all__ = ["loop_trace"]


def loop_trace(loop: Any, meta: dict | None = None) -> Trace:
    """The samples ``loop`` (a :class:`~seasim.runtime.ControlLoop`) recorded as a :class:`Trace` (only the
    samples reached so far)."""
    k = min(loop.k_next, loop.n_log)
    n, nxz, n_ref, n_sig, T = loop.ch.n, loop.nxz, loop.n_ref, len(loop.sig_names), loop.table
    # one block, a contiguous row per column, each part a transpose of the table in one pass: the
    # signals (signal-major, as the table; measurements as the controller saw them, gain * sensor), u, applied, w
    block = np.empty(((n_sig + 3) * n, k))
    sig, u, applied, w = np.split(block, [n_sig * n, (n_sig + 1) * n, (n_sig + 2) * n])
    if n_ref:
        sig[:n_ref] = loop.ref_table[np.minimum(np.arange(k), len(loop.ref_table) - 1)].T
    np.multiply(T[:k, nxz + loop.meas_col].T, loop.meas_gain[:, None], out=sig[n_ref:])
    u[:] = T[:k, loop.row_len - n :].T
    sat = np.minimum(np.maximum(u, -loop.f_max[:, None]), loop.f_max[:, None])
    if loop.delay and k:
        applied[:, 1:], applied[:, 0] = sat[:, :-1], 0.0
    else:
        applied[:] = sat
    w[:] = loop.w_table[np.minimum(np.arange(k), len(loop.w_table) - 1)].T
    if loop.log_states:
        states = T[1 : k + 1, :nxz].reshape(k, n, -1) if loop.core is not None else loop.log_x[:k]
    cols = {"t_s": loop.log_t[:k].copy()}
    for i, sea in enumerate(loop.ch.names):
        for j, name in enumerate(loop.sig_names):
            unit = REF_UNITS.get(name) or MEASUREMENTS[name][2]
            cols[f"{sea}/{name}_{unit}"] = sig[j * n + i]
        cols[f"{sea}/F_m_cmd_N"] = u[i]
        cols[f"{sea}/F_m_N"] = applied[i]
        cols[f"{sea}/w_N"] = w[i]
        if loop.log_states:
            for s in range(loop.ctrl.n_states):
                cols[f"{sea}/ctrl_x{s}"] = states[:, i, s].copy()
    info = {
        "rate_hz": loop.rate_hz,
        "timestep_s": loop.h,
        "delay_samples": loop.delay,
        "integrator": mujoco.mjtIntegrator(loop.model.opt.integrator).name.removeprefix("mjINT_"),
        "updates": loop.updates,
        "native": loop.native_note,
    }
    info.update(meta or {})
    return Trace(cols, info)
