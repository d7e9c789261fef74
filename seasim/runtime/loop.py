"""The control loop: one discrete controller for all SEAs, in MuJoCo's control callback.

:class:`ControlLoop` installs itself with :func:`mujoco.set_mjcb_control` for the length
of a ``with`` block (always uninstalled on exit) and runs one controller for all SEAs of
a model at a fixed control rate, independent of the physics timestep:

- the controller advances exactly once per control period, at the first callback whose
  ``d.time`` is a sample instant and whose state is a true (committed) state. Under
  Euler/implicit(fast) that is the first call at that time; under RK4, whose callback
  fires four times per step at t, t+h/2, t+h/2, t+h with intermediate states, the first
  call at a sample instant T > t0 is RK4's last stage and is skipped, the next one (the
  next step's first stage, or a renderer's ``mj_forward``, both at the committed state)
  fires. A renderer's extra ``mj_forward`` calls never advance the controller;
- between updates the command is held (zero-order hold); with ``delay_samples=1`` (the
  default) the command computed from the samples at t_k is applied from t_{k+1}, like a
  real controller that needs a sample period to compute;
- controllers see only what the hardware sees: the spring deflection turned into
  F_l = K_s * (x_m - x_l) with the spring's calibrated stiffness, and the encoder and
  tachometer sensors; never the simulator's internal forces;
- all SEAs are updated in one vectorised step, into preallocated arrays.

An exception raised by a controller is re-raised as :class:`ControllerError` naming the
scenario time, and no callback is left installed.

The loop is three modules: this one (set-up, state, installing, stepping), :mod:`.hot_path` (the
callback) and :mod:`.loop_trace` (the record as a trace); :mod:`.controller_error` holds the error.
"""

from __future__ import annotations

from typing import Any, Callable

import mujoco
import numpy as np
from numpy.typing import ArrayLike

from ..errors import check
from ..native.callback import NativeLoop, attach
from ..trace import Trace
from .channels import MEASUREMENTS, REF_UNITS, SEAChannels
from .controller_error import ControllerError
from .hot_path import build_callback
from .linear import LinearCore
from .loop_trace import loop_trace
from .protocol import Controller

__all__ = ["ControlLoop", "ControllerError"]


class ControlLoop:
    """One controller for all SEAs of ``model``, run in MuJoCo's control callback.

    Parameters
    ----------
    model, data : mujoco.MjModel, mujoco.MjData
    controller : Controller
        The :class:`~seasim.runtime.Controller` of all SEAs. If its ``v`` is a C-contiguous
        ``(n, n_inputs)`` array, the loop writes the inputs there and passes it as ``v`` (no copy).
        A controller whose ``linear_core()`` returns a :class:`LinearCore` is fused into the loop
        (see Notes); else ``native_update()`` gives the native loop its C form.
    channels : SEAChannels
    rate_hz : float
        Control rate; the control period must be a whole number of physics steps.
    references : dict of str to array
        ``name -> (n_samples, n_sea)`` (or ``(n_samples,)`` for all SEAs) values at the sample
        instants t_k = k / rate_hz; the last value is held after the end.
    disturbance : array, optional
        ``(n_samples, n_sea)`` force w [N] applied at each SEA's plant input (the nut).
    delay_samples : int
        0 or 1: computation delay between sampling and applying the command.
    n_log : int
        Samples to record (preallocated); updates past it still run but are not recorded.
    log_states : bool
        Also record the controller states (``state_vector``) after every sample.
    native : str
        ``"auto"`` (the C callback of :mod:`seasim.native` when a C compiler is found), ``"on"``
        (an error without a compiler) or ``"off"`` (the Python callback). A controller the native
        loop does not cover runs on the Python path; :attr:`native_note` says which path runs and why.

    Notes
    -----
    The hot path is built once, by :meth:`_build_callback`, as a closure over preallocated arrays:
    the sample test is one float comparison of ``d.time`` with the next sample instant; the log is
    one table whose row k holds ``[x_k | sensor window_k | references_k | u_k]`` (the window: the
    slice of ``d.sensordata`` with every SEA's sensors). The measurements are gathered and calibrated
    from the window by a matrix with one nonzero per row (each is exactly ``gain * sensor``, the value
    the trace shows). For a linear controller (:class:`LinearController`,
    :class:`~seasim.controllers.pid.PIDController`) that gather is folded into the controller's matrix,
    and one sample is one matrix-vector product: row k's ``[x_k, window_k, r_k]`` in, ``[u_k, x_{k+1}]``
    out, contiguous across rows k and k+1. Only saturated samples pay for the clip. :meth:`step`
    (used by :func:`simulate`) installs the callback only for the physics steps that start at a
    sample instant: the steps in between run in MuJoCo's C loop without entering Python.
    """

    def __init__(
        self,
        model: mujoco.MjModel,
        data: mujoco.MjData,
        controller: Controller,
        channels: SEAChannels,
        rate_hz: float,
        references: dict[str, ArrayLike],
        disturbance: ArrayLike | None = None,
        delay_samples: int = 1,
        n_log: int = 0,
        log_states: bool = False,
        native: str = "off",
    ) -> None:
        h = model.opt.timestep
        sps = round(1.0 / (rate_hz * h))
        check(
            rate_hz > 0 and sps >= 1 and abs(sps * h * rate_hz - 1.0) < 1e-9,
            "rate_hz",
            rate_hz,
            f"a control rate whose period is a whole number of physics steps ({h:g} s), "
            f"e.g. {', '.join(f'{1 / (k * h):g}' for k in (1, 2, 4, 5, 10, 20))} Hz",
        )
        check(delay_samples in (0, 1), "delay_samples", delay_samples, "0 or 1")
        self.model, self.data, self.ctrl, self.ch = model, data, controller, channels
        self.rate_hz, self.h, self.sps, self.delay = float(rate_hz), h, sps, delay_samples
        self.period = sps * h
        self.tol = 1e-3 * h  # |d.time - t_k| below this is "at the sample instant t_k"
        self.rk4 = model.opt.integrator == mujoco.mjtIntegrator.mjINT_RK4
        n = channels.n

        # measurements: addresses in sensordata (signal-major: F_l of all SEAs, x_l of all, ...)
        self.meas_names = [m for m in MEASUREMENTS]
        adr, gain = [], []
        for name in self.meas_names:
            suffix, g, _ = MEASUREMENTS[name]
            adr.append(channels.sensor_adr(model, suffix))
            gain.append(-channels.spring_stiffness if g is None else np.full(n, g))
        meas_idx = np.concatenate(adr)
        self.meas_gain = np.concatenate(gain).astype(float)
        self.sens_lo, self.sens_hi = int(meas_idx.min()), int(meas_idx.max()) + 1
        self.meas_col = meas_idx - self.sens_lo  # column of each measurement in the window
        ns = self.sens_hi - self.sens_lo

        # references: a table (n_samples, n_ref * n) in the same signal-major layout
        for name in references:
            check(name in REF_UNITS, "reference", name, "one of " + ", ".join(REF_UNITS))
        self.ref_names = list(references)
        cols = []
        for name in self.ref_names:
            r = np.asarray(references[name], float)
            r = np.repeat(r[:, None], n, axis=1) if r.ndim == 1 else r
            check(
                r.ndim == 2 and r.shape[1] == n and len(r) >= 1,
                f"references[{name!r}]",
                r.shape,
                f"an array of shape (n_samples,) or (n_samples, {n})",
            )
            cols.append(r)
        n_ref_rows = max([len(r) for r in cols] + [1])
        self.ref_table = np.zeros((n_ref_rows, len(cols) * n))
        for j, r in enumerate(cols):
            self.ref_table[:, j * n : (j + 1) * n] = np.concatenate([r, np.repeat(r[-1:], n_ref_rows - len(r), 0)])
        if disturbance is None:
            self.w_table = np.zeros((1, n))
        else:
            w = np.asarray(disturbance, float)
            self.w_table = np.repeat(w[:, None], n, axis=1) if w.ndim == 1 else w
            check(
                self.w_table.ndim == 2 and self.w_table.shape[1] == n,
                "disturbance",
                w.shape,
                f"an array of shape (n_samples,) or (n_samples, {n})",
            )
        self.has_disturbance = disturbance is not None

        # controller inputs v (n, n_inputs), SEA-major: v = G @ window + ref_part[k]
        self.sig_names = self.ref_names + self.meas_names
        self.n_ref = len(self.ref_names) * n
        for name in controller.inputs:
            check(
                name in self.sig_names,
                "controller input",
                name,
                "a reference given to the loop or a measurement: " + ", ".join(self.sig_names),
            )
        ni = len(controller.inputs)
        v = controller.v
        if not (isinstance(v, np.ndarray) and v.shape == (n, ni) and v.flags.c_contiguous and v.dtype == float):
            v = np.zeros((n, ni))
        self.v, self.v_flat = v, v.reshape(-1)
        self.G = np.zeros((n * ni, ns))  # one nonzero per row: the product is exactly gain * sensor
        self.ref_part = np.zeros((n_ref_rows, n * ni))
        for i in range(n):
            for j, name in enumerate(controller.inputs):
                row, s = i * ni + j, self.sig_names.index(name)
                if s < len(self.ref_names):
                    self.ref_part[:, row] = self.ref_table[:, s * n + i]
                else:
                    q = (s - len(self.ref_names)) * n + i
                    self.G[row, self.meas_col[q]] = self.meas_gain[q]
        self.uses_refs = any(name in self.ref_names for name in controller.inputs)
        self.f_max = channels.f_max.astype(float)
        self.motor_ids = np.asarray(channels.motor_ids)
        self.dist_ids = np.asarray(channels.disturbance_ids)

        # a linear controller is fused: [u_k; x_{k+1}] = M_f @ [x_k; window_k; r_k]
        core = controller.linear_core()
        self.core: LinearCore | None = core
        nr = n * ni if self.uses_refs else 0
        if core is not None:
            nxz = core.x.size
            M_x, M_v = core.M[:, :nxz], core.M[:, nxz:]
            fused = np.hstack([M_x, M_v @ self.G] + ([M_v] if nr else []))
            self.M_f = np.ascontiguousarray(np.vstack([fused[nxz:], fused[:nxz]]))  # rows [u; x']
        else:
            nxz = 0
        self.nxz, self.ns, self.nr = nxz, ns, nr
        self.row_len = L = nxz + ns + nr + n

        # preallocated log: the table (one spare row holds the state after the last logged sample)
        self.n_log = max(int(n_log), 0)
        self.log_t = np.zeros(self.n_log)
        self.table = np.zeros((self.n_log + 1, L))
        if nr:
            k_rows = np.minimum(np.arange(self.n_log + 1), n_ref_rows - 1)
            self.table[:, nxz + ns : nxz + ns + nr] = self.ref_part[k_rows]
        self.log_states = log_states and controller.n_states > 0
        self.log_x = np.zeros((self.n_log if self.log_states and core is None else 0, n, max(controller.n_states, 1)))
        self._state: list[Any] = [0.0, 0, 0, False, 0.0, np.zeros(n)]  # see reset()
        self._scratch = np.zeros((2, 0))  # the callback's two rows past the log (made with it)
        self._callback = self._build_callback()
        self._installed = False
        self.native: NativeLoop | None = None
        self.native, self.native_note = attach(self, native)  # the C callback, or None
        self.reset()

    # ------------------------------------------------------------------ state
    def reset(self) -> None:
        """Forget all controller and loop state; the next callback is sample 0."""
        self.ctrl.reset()
        if self.core is not None:
            self.table[0, : self.nxz] = self.core.x
        t0 = float(self.data.time)
        # [next sample instant - tol, k_next, updates, rk4 armed, t0, command applied after the delay]
        self._state[:] = [t0 - self.tol, 0, 0, False, t0, np.zeros(self.ch.n)]
        self.error: ControllerError | None = None
        if self.native is not None:
            self.native.push()

    @property
    def t0(self) -> float:
        """Time of sample 0, s (``data.time`` at the last :meth:`reset`)."""
        return self._state[4]

    @property
    def k_next(self) -> int:
        """Index of the next sample to run."""
        return self._state[1]

    @property
    def updates(self) -> int:
        """Controller updates since the last :meth:`reset`."""
        return self._state[2]

    def _sync_controller(self) -> None:
        """Write the fused loop's controller state back into the controller object."""
        if self.core is not None:
            k = self.k_next
            self.core.x[:] = self.table[k, : self.nxz] if k <= self.n_log else self._scratch[k & 1, : self.nxz]

    def __enter__(self) -> "ControlLoop":
        if mujoco.get_mjcb_control() is not None:
            raise RuntimeError("another control callback is installed (one ControlLoop at a time per process)")
        if self.native is not None:
            self.native.install()
        else:
            mujoco.set_mjcb_control(self._callback)
        self._installed = True
        return self

    def __exit__(self, *exc: object) -> None:
        self._installed = False
        if self.native is not None:
            self.native.uninstall()
        else:
            mujoco.set_mjcb_control(None)
        self._sync_controller()

    def step(self, nstep: int) -> None:
        """Advance ``nstep`` physics steps inside the ``with`` block.

        The result equals ``mj_step(model, data, nstep)`` with the callback installed
        throughout, but the callback is installed only for the steps that start at a sample
        instant: the steps in between, where it would return at once, run in MuJoCo's C loop
        without entering Python. Under RK4 the callback of the last stage before a sample
        instant (which the loop skips, as an intermediate state) is accounted for.
        """
        m, d, st = self.model, self.data, self._state
        if not self._installed:
            raise RuntimeError("ControlLoop.step() runs inside the loop's with block")
        if self.native is not None:
            return self.native.step(nstep)  # C callback: it returns at once between samples
        if self.sps == 1:
            return mujoco.mj_step(m, d, nstep)
        cb, h, tol, rk4 = self._callback, self.h, self.tol, self.rk4
        step, set_cb = mujoco.mj_step, mujoco.set_mjcb_control
        while nstep > 0:
            gap = int((st[0] + tol - d.time) / h + 0.5)  # whole steps to the next sample instant
            if gap > 0:
                gap = gap if gap < nstep else nstep
                set_cb(None)
                try:
                    step(m, d, gap)
                finally:
                    set_cb(cb)
                nstep -= gap
            else:
                if rk4 and st[1]:
                    st[3] = True  # RK4's last stage at this instant ran without the callback
                step(m, d, 1)
                nstep -= 1

    # ---------------------------------------------------- hot path and trace (own modules)
    def _build_callback(self) -> Callable[[mujoco.MjModel, mujoco.MjData], None]:
        """The control callback (:func:`seasim.runtime.hot_path.build_callback`)."""
        return build_callback(self)

    def trace(self, meta: dict | None = None) -> Trace:
        """The recorded samples as a :class:`Trace` (only the samples reached so far)."""
        return loop_trace(self, meta)
