"""Responses of discrete LTI systems: ``control.forced_response``'s numbers without dlsim's per-sample loop."""

from __future__ import annotations

import control
import numpy as np
from scipy.interpolate import make_interp_spline

__all__ = ["discrete_response"]


def discrete_response(sys: control.LTI, t: np.ndarray, u: np.ndarray) -> np.ndarray:
    """Outputs ``(n_outputs, len(t))`` of a discrete LTI system from rest: ``control.forced_response``'s.

    The same numbers as ``control.forced_response(sys, t, u).outputs`` (which runs
    ``scipy.signal.dlsim``, a Python loop doing four small matrix products per sample), at a
    fraction of the cost: the input is interpolated onto dlsim's time grid as dlsim does, ``B u``
    and the outputs ``C x + D u`` are computed for all samples at once, and only the state
    recursion ``x[k+1] = A x[k] + (B u)[k]`` stays a loop, with dlsim's operations in dlsim's order
    (bit-identical results here; ``tests/design/test_prediction_fast.py`` checks 1e-12 relative). Continuous systems, and time
    grids that are not the system's samples, go to ``control.forced_response``.
    """
    u = np.asarray(u, float)
    t = np.asarray(t, float)
    sys = control.ss(sys)
    dt = sys.dt
    n_steps = len(t)
    if not isinstance(dt, float) or isinstance(dt, bool) or dt <= 0 or n_steps < 2:
        return _forced(sys, t, u)
    U = u.reshape(1, -1) if u.ndim == 1 else u
    if U.shape != (sys.ninputs, n_steps) or not np.allclose(np.diff(t), dt):
        return _forced(sys, t, u)
    # forced_response's and dlsim's time handling (T[0] -> 0; the last instant nudged so that dlsim
    # returns n_steps samples), then dlsim's linear interpolation of the input onto its grid
    sp_t = t - t[0]
    if int(np.floor(sp_t[-1] / dt)) + 1 < n_steps:
        sp_t[-1] = sp_t[-1] * (n_steps / (sp_t[-1] / dt + 1))
    stop = sp_t[-1]
    if int(np.floor(stop / dt)) + 1 != n_steps:
        return _forced(sys, t, u)
    t_out = np.linspace(0.0, stop, num=n_steps)
    u_dt = make_interp_spline(sp_t, U.T, k=1)(t_out)  # (n_steps, n_inputs)
    # the matrices as dlsim gets them: their memory layout picks BLAS's kernel, and so the rounding
    A, B, C, D = (np.asarray(m, dtype=float) for m in (sys.A, sys.B, sys.C, sys.D))
    x = np.zeros((n_steps, A.shape[0]))
    if A.shape[0]:
        bu = _per_sample(B, u_dt)
        dot = np.dot
        for k in range(n_steps - 1):
            row = x[k + 1]
            dot(A, x[k], out=row)
            row += bu[k]
    return (_per_sample(C, x) + _per_sample(D, u_dt)).T


def _per_sample(M: np.ndarray, v: np.ndarray) -> np.ndarray:
    """``np.dot(M, v[k])`` for every row k, as dlsim computes it: a stacked matrix-vector product.

    (``v @ M.T`` is one matrix product, summed in another order: up to an ulp apart, which a
    cancelling ``C x + D u`` turns into 1e-12 of the output.)
    """
    return np.matmul(M, v[..., None])[..., 0]


def _forced(sys: control.StateSpace, t: np.ndarray, u: np.ndarray) -> np.ndarray:
    y = np.asarray(control.forced_response(sys, t, u).outputs, dtype=float)
    return y.reshape(sys.noutputs, len(t))
