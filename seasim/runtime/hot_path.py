"""The control loop's hot path: the callback MuJoCo calls, a closure over the loop's preallocated arrays.

:func:`build_callback` is made once per :class:`~seasim.runtime.ControlLoop`: the sample test is one
float comparison of ``d.time`` with the next sample instant; a fused (linear) controller is one
matrix-vector product per sample on a row of the loop's table, any other controller one ``update`` on
the gathered inputs; the clip to +-F_max, the computation delay and the disturbance follow.
"""

from __future__ import annotations

from typing import Any, Callable

import mujoco
import numpy as np

from .controller_error import ControllerError

__all__ = ["build_callback", "view_or_ids"]


def build_callback(loop: Any) -> Callable[[mujoco.MjModel, mujoco.MjData], None]:
    """The control callback of ``loop`` (a :class:`~seasim.runtime.ControlLoop`): a closure over its
    preallocated arrays (no attribute look-ups)."""
    st = loop._state
    data, tol, period, rk4, delay = loop.data, loop.tol, loop.period, loop.rk4, loop.delay
    window = data.sensordata[loop.sens_lo : loop.sens_hi]  # a view, valid while data lives
    ctrl_view, ctrl_ids = view_or_ids(data.ctrl, loop.motor_ids)
    dist_view, dist_ids = view_or_ids(data.ctrl, loop.dist_ids)
    n, nxz, ns, nr, L, n_log = loop.ch.n, loop.nxz, loop.ns, loop.nr, loop.row_len, loop.n_log
    T, log_t = loop.table, loop.log_t
    W = T[:, nxz : nxz + ns]  # W[k]: sensor window of sample k
    U = T[:, L - n :]  # U[k]: command of sample k
    X = T[:, :nxz]  # X[k]: controller state before sample k
    Z = T[:, : nxz + ns + nr]  # Z[k]: input of sample k (fused)
    flat = T.reshape(-1)
    O = np.lib.stride_tricks.as_strided(
        flat[L - n :], shape=(n_log, n + nxz), strides=(L * flat.itemsize, flat.itemsize)
    )  # O[k] = [u_k, x_k+1]
    loop._scratch = S = np.zeros((2, L))  # rows past the log, alternating
    o_scr, w_scr, u_scr = np.zeros(n + nxz), np.zeros(ns), np.zeros((2, n))
    sat_scr = np.zeros((2, n))
    core, G, v, v_flat, update = loop.core, loop.G, loop.v, loop.v_flat, loop.ctrl.update
    fused = core is not None
    M_f: np.ndarray = loop.M_f if fused else np.zeros((0, 0))
    core_limit = core.limit if fused else np.inf
    on_sat = core.on_saturation if fused and core.on_saturation is not None else _no_correction
    uses_refs, ref_part, n_ref_rows = loop.uses_refs, loop.ref_part, len(loop.ref_part)
    has_w, w_table, n_w_rows = loop.has_disturbance, loop.w_table, len(loop.w_table)
    log_states, log_x, state_vector = loop.log_states and not fused, loop.log_x, loop.ctrl.state_vector
    lo, hi = -loop.f_max, loop.f_max
    limit = float(loop.f_max.min())  # no command beyond it: nothing to clip
    dot, add, copyto, maximum, minimum = np.dot, np.add, np.copyto, np.maximum, np.minimum
    tol2 = 2 * tol

    def past_the_log(k: int) -> tuple[np.ndarray, np.ndarray]:
        """Fused sample k >= n_log, in the two scratch rows; returns (u_k, x_k+1)."""
        row, nxt = S[k & 1], S[(k + 1) & 1]
        if k == n_log:
            row[:nxz] = X[n_log]
        row[nxz : nxz + ns] = window
        if nr:
            row[nxz + ns : nxz + ns + nr] = ref_part[k if k < n_ref_rows else n_ref_rows - 1]
        dot(M_f, row[: nxz + ns + nr], out=o_scr)
        u = row[L - n :]
        u[:] = o_scr[:n]
        nxt[:nxz] = o_scr[n:]
        return u, nxt[:nxz]

    def callback(m: mujoco.MjModel, d: mujoco.MjData) -> None:
        t = d.time
        if t < st[0] or d is not data:
            return  # between sample instants (or another MjData)
        k = st[1]
        if t > st[0] + tol2:  # not the expected instant: which one, if any?
            x = (t - st[4]) / period
            k = int(x + 0.5)
            if abs(x - k) * period > tol or k < st[1]:
                return  # not a sample instant (e.g. RK4 half step)
        if rk4 and k and not st[3]:
            st[3] = True  # RK4's last stage: intermediate state, skip
            return
        st[3] = False
        try:
            if fused:
                if k < n_log:
                    copyto(W[k], window)
                    dot(M_f, Z[k], out=O[k])
                    u = U[k]
                    log_t[k] = t
                else:
                    u, x_next = past_the_log(k)
                us = u.tolist()
                u_hi, u_lo = max(us), min(us)
                if u_hi > core_limit or u_lo < -core_limit:
                    on_sat(X[k + 1] if k < n_log else x_next, u)  # e.g. the PID's anti-windup
            else:
                if k < n_log:
                    w_row, u = W[k], U[k]
                    log_t[k] = t
                else:
                    w_row, u = w_scr, u_scr[k & 1]
                copyto(w_row, window)
                dot(G, w_row, out=v_flat)
                if uses_refs:
                    add(v_flat, ref_part[k if k < n_ref_rows else n_ref_rows - 1], out=v_flat)
                update(v, u)
                if log_states and k < n_log:
                    state_vector(log_x[k])
                us = u.tolist()
                u_hi, u_lo = max(us), min(us)
            if u_hi > limit or u_lo < -limit:
                sat = sat_scr[k & 1]
                maximum(u, lo, out=sat)
                minimum(sat, hi, out=sat)
            else:
                sat = u
            applied = st[5] if delay else sat
            if ctrl_view is not None:
                copyto(ctrl_view, applied)
            else:
                d.ctrl[ctrl_ids] = applied
            st[5] = sat
            if has_w or not k:
                w = w_table[k if k < n_w_rows else n_w_rows - 1]
                if dist_view is not None:
                    copyto(dist_view, w)
                else:
                    d.ctrl[dist_ids] = w
        except Exception as exc:
            loop.error = ControllerError(t, exc)
            loop.error.__cause__ = exc
            raise loop.error from exc
        st[0] = st[4] + (k + 1) * period - tol
        st[1] = k + 1
        st[2] += 1

    return callback


def _no_correction(x_next: np.ndarray, u: np.ndarray) -> None:
    """A fused law without a saturation correction (never called: its limit is inf)."""


def view_or_ids(arr: np.ndarray, ids: np.ndarray) -> tuple[np.ndarray | None, np.ndarray | None]:
    """A (strided) view of ``arr`` at ``ids`` if they are evenly spaced, else ``(None, ids)``."""
    ids = np.asarray(ids, int)
    if ids.size == 1 or (ids.size > 1 and np.all(np.diff(ids) == ids[1] - ids[0]) and ids[1] > ids[0]):
        stepv = int(ids[1] - ids[0]) if ids.size > 1 else 1
        return arr[ids[0] : ids[-1] + 1 : stepv], None
    return None, ids
