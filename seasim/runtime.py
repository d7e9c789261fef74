"""Discrete controllers in MuJoCo's control callback.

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
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Callable

import control
import mujoco
import numpy as np
from scipy.linalg import block_diag

from .errors import SeasimError, SimulationDiverged, check
from .trace import Trace

__all__ = ["SEAChannels", "element_ids", "LinearController", "LinearCore", "ControlLoop", "ControllerError",
           "MEASUREMENTS", "simulate", "mechanical_energy"]

MEASUREMENTS = {
    # name: (sensor suffix, gain from sensor to signal, unit)
    "F_l": ("spring_pos", None, "N"),       # gain -K_s, filled per model from the calibrated spring
    "x_l": ("ee_pos", 1.0, "m"),
    "v_l": ("ee_vel", 1.0, "m_per_s"),
    "x_m": ("nut_pos", 1.0, "m"),
    "v_m": ("nut_vel", 1.0, "m_per_s"),
    "omega": ("motor_vel", 1.0, "rad_per_s"),
}
"""Signals a controller may read, all computed from named sensors as hardware would."""

REF_UNITS = {"F_ref": "N", "x_ref": "m"}


class ControllerError(RuntimeError):
    """A controller raised inside the control callback; the cause is chained."""

    def __init__(self, time: float, cause: BaseException):
        self.time = time
        super().__init__(f"controller failed at t = {time:.6f} s: {type(cause).__name__}: {cause}")


@dataclass(frozen=True)
class SEAChannels:
    """Where one model's SEAs are: names, sensor addresses, actuators, calibration.

    Sensors and actuators of SEA ``name`` are called ``<prefix><suffix>`` with ``prefix`` =
    ``""`` for the bench and ``"<name>_"`` on the exoskeleton.
    """

    names: tuple[str, ...]
    prefixes: tuple[str, ...]
    motor_ids: np.ndarray
    disturbance_ids: np.ndarray
    spring_stiffness: np.ndarray
    f_max: np.ndarray

    @classmethod
    def from_model(cls, model: mujoco.MjModel, names=("sea",), prefixes=("",),
                   disturbance: str = "disturbance") -> "SEAChannels":
        """Find the SEAs; ``disturbance`` names the actuator the disturbance w drives: ``"disturbance"``
        (a force at the plant input, on the nut) or, on the bench, ``"load_force"`` (on the load)."""
        check(disturbance in ("disturbance", "load_force"), "disturbance", disturbance,
              "'disturbance' (at the plant input) or 'load_force' (on the load)")
        motors, dists, ks, fmax = [], [], [], []
        for prefix in prefixes:
            motor = _id(model, mujoco.mjtObj.mjOBJ_ACTUATOR, prefix + "motor")
            motors.append(motor)
            dists.append(_id(model, mujoco.mjtObj.mjOBJ_ACTUATOR, prefix + disturbance))
            spring = _id(model, mujoco.mjtObj.mjOBJ_JOINT, prefix + "spring")
            ks.append(model.jnt_stiffness[spring])
            fmax.append(model.actuator_ctrlrange[motor, 1])
        return cls(tuple(names), tuple(prefixes), np.array(motors), np.array(dists),
                   np.array(ks), np.array(fmax))

    @property
    def n(self) -> int:
        return len(self.names)

    def sensor_adr(self, model: mujoco.MjModel, suffix: str) -> np.ndarray:
        return np.array([model.sensor_adr[_id(model, mujoco.mjtObj.mjOBJ_SENSOR, p + suffix)]
                         for p in self.prefixes])


def _id(model, kind, name: str, allowed: str = "an element the SEA model defines (is this an SEA model?)") -> int:
    """Id of the element ``name`` of type ``kind``; our error naming it when the model has none."""
    i = mujoco.mj_name2id(model, kind, name)
    if i < 0:
        raise SeasimError(mujoco.mjtObj(kind).name.removeprefix("mjOBJ_").lower(), name, allowed)
    return i


def element_ids(model, kind, names, allowed: str) -> np.ndarray:
    """Ids of the elements ``names`` of type ``kind`` (see :func:`_id`)."""
    return np.array([_id(model, kind, name, allowed) for name in names], dtype=np.intp)


@dataclass(frozen=True)
class LinearCore:
    """The linear part of a controller's update, which :class:`ControlLoop` fuses into its own.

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


class LinearController:
    """A discrete LTI controller, the same for every SEA, run as one block-diagonal update.

    Parameters
    ----------
    ss : control.StateSpace
        Discrete (``ss.dt > 0``) controller from ``inputs`` to the motor force F_m [N].
    inputs : tuple of str
        Names of the input signals in order, e.g. ``("F_ref", "F_l")``.
    n : int
        Number of SEAs.
    """

    def __init__(self, ss: control.StateSpace, inputs: tuple[str, ...], n: int = 1):
        check(ss.dt not in (None, 0) and ss.dt is not True, "controller.dt", ss.dt,
              "a discrete controller with a sample time in seconds")
        check(ss.ninputs == len(inputs), "controller.inputs", inputs,
              f"{ss.ninputs} names, one per controller input")
        check(ss.noutputs == 1, "controller.outputs", ss.noutputs, "exactly 1 (the motor force)")
        self.inputs, self.n, self.dt = tuple(inputs), n, float(ss.dt)
        A, B, C, D = (np.asarray(x, float) for x in (ss.A, ss.B, ss.C, ss.D))
        self.nx, ni = A.shape[0], len(inputs)
        # z = [x (n*nx); v (n*ni), SEA-major] -> w = [x' (n*nx); u (n)]
        top = np.hstack([block_diag(*[A] * n) if self.nx else np.zeros((0, 0)),
                         block_diag(*[B] * n) if self.nx else np.zeros((0, n * ni))])
        bottom = np.hstack([block_diag(*[C] * n) if self.nx else np.zeros((n, 0)), block_diag(*[D] * n)])
        self.M = np.ascontiguousarray(np.vstack([top, bottom]))
        self.z = np.zeros(n * (self.nx + ni))
        self.w = np.zeros(n * self.nx + n)
        self.x = self.z[: n * self.nx]
        self._w_x, self._w_u = self.w[: n * self.nx], self.w[n * self.nx:]
        self.v = self.z[n * self.nx:].reshape(n, ni)   # the runtime writes its inputs here
        self.ss = ss

    @property
    def n_states(self) -> int:
        return self.nx

    def reset(self) -> None:
        self.z[:] = 0.0

    def update(self, v: np.ndarray, out: np.ndarray) -> None:
        """One sample: inputs ``v`` (n, n_inputs) -> command ``out`` (n,)."""
        if v is not self.v:
            self.v[:] = v
        np.dot(self.M, self.z, out=self.w)
        self.x[:] = self._w_x
        out[:] = self._w_u

    def state_vector(self, out: np.ndarray) -> None:
        out[:] = self.x.reshape(self.n, self.nx)

    def linear_core(self) -> LinearCore | None:
        """The update as a :class:`LinearCore` (None for a subclass that redefines ``update``)."""
        if type(self).update is not LinearController.update:
            return None
        return LinearCore(self.M, self.x)


class ControlLoop:
    """One controller for all SEAs of ``model``, run in MuJoCo's control callback.

    Parameters
    ----------
    model, data : mujoco.MjModel, mujoco.MjData
    controller : LinearController or PIDController
        Anything with ``inputs``, ``n_states``, ``reset()``, ``update(v, out)``, ``state_vector(out)``.
        If it has an attribute ``v`` (a C-contiguous ``(n, n_inputs)`` array), the loop writes the
        inputs there and passes it as ``v`` (no copy). A controller whose ``linear_core()``
        returns a :class:`LinearCore` is fused into the loop (see Notes).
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

    Notes
    -----
    The hot path is built once, by :meth:`_build_callback`, as a closure over preallocated
    arrays: the sample test is one float comparison of ``d.time`` with the next sample instant;
    the log is one table whose row k holds ``[x_k | sensor window_k | references_k | u_k]``,
    where the sensor window is the slice of ``d.sensordata`` that holds every SEA's sensors.
    The measurements are gathered and calibrated from the window by a matrix with one nonzero
    per row (so each is exactly ``gain * sensor``, the value the trace shows). For a linear
    controller (:class:`LinearController`, :class:`~seasim.pid.PIDController`) that gather is
    folded into the controller's matrix, and the table's layout makes one sample one
    matrix-vector product: row k's ``[x_k, window_k, r_k]`` in, ``[u_k, x_{k+1}]`` out, which
    is contiguous in memory across rows k and k+1. Commands within the motor limit (the common
    case) are applied as they are; only saturated samples pay for the clip.
    :meth:`step` (used by :func:`simulate`) installs the callback only for the physics steps that
    start at a sample instant, so the steps in between run in MuJoCo's C loop without entering
    Python at all.
    """

    def __init__(self, model, data, controller, channels: SEAChannels, rate_hz: float,
                 references: dict, disturbance=None, delay_samples: int = 1, n_log: int = 0,
                 log_states: bool = False):
        h = model.opt.timestep
        sps = round(1.0 / (rate_hz * h))
        check(rate_hz > 0 and sps >= 1 and abs(sps * h * rate_hz - 1.0) < 1e-9, "rate_hz", rate_hz,
              f"a control rate whose period is a whole number of physics steps ({h:g} s), "
              f"e.g. {', '.join(f'{1 / (k * h):g}' for k in (1, 2, 4, 5, 10, 20))} Hz")
        check(delay_samples in (0, 1), "delay_samples", delay_samples, "0 or 1")
        self.model, self.data, self.ctrl, self.ch = model, data, controller, channels
        self.rate_hz, self.h, self.sps, self.delay = float(rate_hz), h, sps, delay_samples
        self.period = sps * h
        self.tol = 1e-3 * h          # |d.time - t_k| below this is "at the sample instant t_k"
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
        self.meas_col = meas_idx - self.sens_lo       # column of each measurement in the window
        ns = self.sens_hi - self.sens_lo

        # references: a table (n_samples, n_ref * n) in the same signal-major layout
        for name in references:
            check(name in REF_UNITS, "reference", name, "one of " + ", ".join(REF_UNITS))
        self.ref_names = list(references)
        cols = []
        for name in self.ref_names:
            r = np.asarray(references[name], float)
            r = np.repeat(r[:, None], n, axis=1) if r.ndim == 1 else r
            check(r.ndim == 2 and r.shape[1] == n and len(r) >= 1, f"references[{name!r}]", r.shape,
                  f"an array of shape (n_samples,) or (n_samples, {n})")
            cols.append(r)
        n_ref_rows = max([len(r) for r in cols] + [1])
        self.ref_table = np.zeros((n_ref_rows, len(cols) * n))
        for j, r in enumerate(cols):
            self.ref_table[:, j * n:(j + 1) * n] = np.concatenate([r, np.repeat(r[-1:], n_ref_rows - len(r), 0)])
        if disturbance is None:
            self.w_table = np.zeros((1, n))
        else:
            w = np.asarray(disturbance, float)
            self.w_table = np.repeat(w[:, None], n, axis=1) if w.ndim == 1 else w
            check(self.w_table.ndim == 2 and self.w_table.shape[1] == n, "disturbance", w.shape,
                  f"an array of shape (n_samples,) or (n_samples, {n})")
        self.has_disturbance = disturbance is not None

        # controller inputs v (n, n_inputs), SEA-major: v = G @ window + ref_part[k]
        self.sig_names = self.ref_names + self.meas_names
        self.n_ref = len(self.ref_names) * n
        for name in controller.inputs:
            check(name in self.sig_names, "controller input", name,
                  "a reference given to the loop or a measurement: " + ", ".join(self.sig_names))
        ni = len(controller.inputs)
        v = getattr(controller, "v", None)
        if not (isinstance(v, np.ndarray) and v.shape == (n, ni) and v.flags.c_contiguous and v.dtype == float):
            v = np.zeros((n, ni))
        self.v, self.v_flat = v, v.reshape(-1)
        self.G = np.zeros((n * ni, ns))      # one nonzero per row: the product is exactly gain * sensor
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
        core = controller.linear_core() if hasattr(controller, "linear_core") else None
        self.core: LinearCore | None = core
        nr = n * ni if self.uses_refs else 0
        if core is not None:
            nxz = core.x.size
            M_x, M_v = core.M[:, :nxz], core.M[:, nxz:]
            fused = np.hstack([M_x, M_v @ self.G] + ([M_v] if nr else []))
            self.M_f = np.ascontiguousarray(np.vstack([fused[nxz:], fused[:nxz]]))   # rows [u; x']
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
            self.table[:, nxz + ns:nxz + ns + nr] = self.ref_part[k_rows]
        self.log_states = log_states and controller.n_states > 0
        self.log_x = np.zeros((self.n_log if self.log_states and core is None else 0, n,
                               max(controller.n_states, 1)))
        self._state = [0.0, 0, 0, False, 0.0, np.zeros(n)]   # see reset()
        self._callback = self._build_callback()
        self._installed = False
        self.reset()

    # ------------------------------------------------------------------ state
    def reset(self) -> None:
        """Forget all controller and loop state; the next callback is sample 0."""
        self.ctrl.reset()
        if self.core is not None:
            self.table[0, :self.nxz] = self.core.x
        t0 = float(self.data.time)
        # [next sample instant - tol, k_next, updates, rk4 armed, t0, command applied after the delay]
        self._state[:] = [t0 - self.tol, 0, 0, False, t0, np.zeros(self.ch.n)]
        self.error: ControllerError | None = None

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
            self.core.x[:] = self.table[k, :self.nxz] if k <= self.n_log else self._scratch[k & 1, :self.nxz]

    def __enter__(self) -> "ControlLoop":
        if mujoco.get_mjcb_control() is not None:
            raise RuntimeError("another control callback is installed (one ControlLoop at a time per process)")
        mujoco.set_mjcb_control(self._callback)
        self._installed = True
        return self

    def __exit__(self, *exc) -> None:
        self._installed = False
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
        if self.sps == 1:
            mujoco.mj_step(m, d, nstep)
            return
        cb, h, tol, rk4 = self._callback, self.h, self.tol, self.rk4
        step, set_cb = mujoco.mj_step, mujoco.set_mjcb_control
        while nstep > 0:
            gap = int((st[0] + tol - d.time) / h + 0.5)   # whole steps to the next sample instant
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
                    st[3] = True     # RK4's last stage at this instant ran without the callback
                step(m, d, 1)
                nstep -= 1

    # --------------------------------------------------------------- hot path
    def _build_callback(self):
        """The control callback: a closure over preallocated arrays (no attribute look-ups)."""
        st = self._state
        data, tol, period, rk4, delay = self.data, self.tol, self.period, self.rk4, self.delay
        window = data.sensordata[self.sens_lo:self.sens_hi]          # a view, valid while data lives
        ctrl_view, ctrl_ids = _view_or_ids(data.ctrl, self.motor_ids)
        dist_view, dist_ids = _view_or_ids(data.ctrl, self.dist_ids)
        n, nxz, ns, nr, L, n_log = self.ch.n, self.nxz, self.ns, self.nr, self.row_len, self.n_log
        T, log_t = self.table, self.log_t
        W = T[:, nxz:nxz + ns]                               # W[k]: sensor window of sample k
        U = T[:, L - n:]                                     # U[k]: command of sample k
        X = T[:, :nxz]                                       # X[k]: controller state before sample k
        Z = T[:, :nxz + ns + nr]                             # Z[k]: input of sample k (fused)
        flat = T.reshape(-1)
        O = np.lib.stride_tricks.as_strided(flat[L - n:], shape=(n_log, n + nxz),
                                            strides=(L * flat.itemsize, flat.itemsize))   # O[k] = [u_k, x_k+1]
        self._scratch = S = np.zeros((2, L))                 # rows past the log, alternating
        o_scr, w_scr, u_scr = np.zeros(n + nxz), np.zeros(ns), np.zeros((2, n))
        sat_scr = np.zeros((2, n))
        core, G, v, v_flat, update = self.core, self.G, self.v, self.v_flat, self.ctrl.update
        fused = core is not None
        M_f = self.M_f if fused else None
        core_limit = core.limit if fused else np.inf
        on_sat = core.on_saturation if fused else None
        uses_refs, ref_part, n_ref_rows = self.uses_refs, self.ref_part, len(self.ref_part)
        has_w, w_table, n_w_rows = self.has_disturbance, self.w_table, len(self.w_table)
        log_states, log_x, state_vector = self.log_states and not fused, self.log_x, self.ctrl.state_vector
        lo, hi = -self.f_max, self.f_max
        limit = float(self.f_max.min())     # no command beyond it: nothing to clip
        dot, add, copyto, maximum, minimum = np.dot, np.add, np.copyto, np.maximum, np.minimum
        tol2 = 2 * tol

        def past_the_log(k):
            """Fused sample k >= n_log, in the two scratch rows; returns (u_k, x_k+1)."""
            row, nxt = S[k & 1], S[(k + 1) & 1]
            if k == n_log:
                row[:nxz] = X[n_log]
            row[nxz:nxz + ns] = window
            if nr:
                row[nxz + ns:nxz + ns + nr] = ref_part[k if k < n_ref_rows else n_ref_rows - 1]
            dot(M_f, row[:nxz + ns + nr], out=o_scr)
            u = row[L - n:]
            u[:] = o_scr[:n]
            nxt[:nxz] = o_scr[n:]
            return u, nxt[:nxz]

        def callback(m, d):
            t = d.time
            if t < st[0] or d is not data:
                return                                   # between sample instants (or another MjData)
            k = st[1]
            if t > st[0] + tol2:                         # not the expected instant: which one, if any?
                x = (t - st[4]) / period
                k = int(x + 0.5)
                if abs(x - k) * period > tol or k < st[1]:
                    return                               # not a sample instant (e.g. RK4 half step)
            if rk4 and k and not st[3]:
                st[3] = True                             # RK4's last stage: intermediate state, skip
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
                        on_sat(X[k + 1] if k < n_log else x_next, u)     # e.g. the PID's anti-windup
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
                self.error = ControllerError(t, exc)
                self.error.__cause__ = exc
                raise self.error
            st[0] = st[4] + (k + 1) * period - tol
            st[1] = k + 1
            st[2] += 1

        return callback

    # ------------------------------------------------------------------ trace
    def trace(self, meta: dict | None = None) -> Trace:
        """The recorded samples as a :class:`Trace` (only the samples reached so far)."""
        k = min(self.k_next, self.n_log)
        n, nxz, ns = self.ch.n, self.nxz, self.ns
        T = self.table
        sig = np.empty((k, len(self.sig_names) * n))
        sig[:, :self.n_ref] = self.ref_table[np.minimum(np.arange(k), len(self.ref_table) - 1)]
        sig[:, self.n_ref:] = T[:k, nxz:nxz + ns][:, self.meas_col] * self.meas_gain   # as the controller saw them
        u = T[:k, self.row_len - n:]
        sat = np.minimum(np.maximum(u, -self.f_max), self.f_max)
        applied = sat.copy()
        if self.delay and k:
            applied[1:] = sat[:-1]
            applied[0] = 0.0
        w = self.w_table[np.minimum(np.arange(k), len(self.w_table) - 1)]
        if self.log_states:
            states = (T[1:k + 1, :nxz].reshape(k, n, -1) if self.core is not None else self.log_x[:k])
        cols = {"t_s": self.log_t[:k].copy()}
        for i, sea in enumerate(self.ch.names):
            for j, name in enumerate(self.sig_names):
                unit = REF_UNITS.get(name) or MEASUREMENTS[name][2]
                cols[f"{sea}/{name}_{unit}"] = sig[:, j * n + i].copy()
            cols[f"{sea}/F_m_cmd_N"] = u[:, i].copy()
            cols[f"{sea}/F_m_N"] = applied[:, i].copy()
            cols[f"{sea}/w_N"] = w[:, i].copy()
            if self.log_states:
                for s in range(self.ctrl.n_states):
                    cols[f"{sea}/ctrl_x{s}"] = states[:, i, s].copy()
        info = {"rate_hz": self.rate_hz, "timestep_s": self.h, "delay_samples": self.delay,
                "integrator": mujoco.mjtIntegrator(self.model.opt.integrator).name.removeprefix("mjINT_"),
                "updates": self.updates}
        info.update(meta or {})
        return Trace(cols, info)


def _view_or_ids(arr: np.ndarray, ids: np.ndarray):
    """A (strided) view of ``arr`` at ``ids`` if they are evenly spaced, else ``(None, ids)``."""
    ids = np.asarray(ids, int)
    if ids.size == 1 or (ids.size > 1 and np.all(np.diff(ids) == ids[1] - ids[0]) and ids[1] > ids[0]):
        stepv = int(ids[1] - ids[0]) if ids.size > 1 else 1
        return arr[ids[0]:ids[-1] + 1:stepv], None
    return None, ids


_DOF_WARNINGS = ("mjWARN_BADQPOS", "mjWARN_BADQVEL", "mjWARN_BADQACC")
_ACTUATOR_WARNINGS = ("mjWARN_BADCTRL",)


def _sea_of_joint(m, channels: SEAChannels | None, joint: int) -> str | None:
    """The SEA whose joint ``joint`` is (by the SEA's name prefix), or None."""
    if channels is None or joint < 0:
        return None
    name = mujoco.mj_id2name(m, mujoco.mjtObj.mjOBJ_JOINT, int(joint)) or ""
    best = None
    for sea, prefix in zip(channels.names, channels.prefixes):
        if prefix and name.startswith(prefix) and (best is None or len(prefix) > len(best[1])):
            best = (sea, prefix)
    if best is not None:
        return best[0]
    if "" in channels.prefixes and not any(p and name.startswith(p) for p in channels.prefixes):
        # the bench: one SEA with unprefixed names owns every joint
        return channels.names[channels.prefixes.index("")] if len(channels.names) == 1 else None
    return None


def _sea_of_actuator(m, channels: SEAChannels | None, actuator: int) -> str | None:
    if channels is None:
        return None
    for i, sea in enumerate(channels.names):
        if actuator in (int(channels.motor_ids[i]), int(channels.disturbance_ids[i])):
            return sea
    if 0 <= actuator < m.nu:
        return _sea_of_joint(m, channels, int(m.actuator_trnid[actuator, 0]))
    return None


def _diverged(m, d, channels: SEAChannels | None = None) -> tuple[str, str, str | None] | None:
    """A diagnosis ``(message, quantity, sea)`` if the state is not finite or MuJoCo warned, else None.

    ``sea`` is the SEA the offending dof, joint or actuator belongs to (found through the name
    prefixes of ``channels``), None when it belongs to none (a person's joint) or is unknown.
    """
    for i, w in enumerate(d.warning):
        if w.number:
            name = mujoco.mjtWarning(i).name
            sea, where = None, ""
            if name in _DOF_WARNINGS and 0 <= w.lastinfo < m.nv:
                j = int(m.dof_jntid[w.lastinfo])
                sea = _sea_of_joint(m, channels, j)
                where = f", dof {w.lastinfo} = joint {mujoco.mj_id2name(m, mujoco.mjtObj.mjOBJ_JOINT, j)!r}"
            elif name in _ACTUATOR_WARNINGS and 0 <= w.lastinfo < m.nu:
                sea = _sea_of_actuator(m, channels, int(w.lastinfo))
                where = f", actuator {mujoco.mj_id2name(m, mujoco.mjtObj.mjOBJ_ACTUATOR, int(w.lastinfo))!r}"
            return (f"MuJoCo warning {name} (count {w.number}, info {w.lastinfo}{where})",
                    f"mujoco warning {name}", sea)
    for name in ("qpos", "qvel", "qacc"):
        arr = getattr(d, name)
        if not np.all(np.isfinite(arr)):
            j = int(np.flatnonzero(~np.isfinite(arr))[0])
            if name == "qpos":
                joint = next((k for k in range(m.njnt - 1, -1, -1) if m.jnt_qposadr[k] <= j), -1)
            else:
                joint = int(m.dof_jntid[j])
            label = mujoco.mj_id2name(m, mujoco.mjtObj.mjOBJ_JOINT, joint) if joint >= 0 else None
            return (f"{name}[{j}] (joint {label!r}) is {arr[j]}", f"{name}[{j}]", _sea_of_joint(m, channels, joint))
    return None


def mechanical_energy(m, d) -> float:
    """Potential (gravity and joint springs) plus kinetic energy of ``d``, J.

    Computed with ``mj_energyPos`` and ``mj_energyVel`` on demand, so the model needs no
    ``energy`` flag and the physics steps pay nothing for it. The kinetic term uses the mass
    matrix of the last ``mj_forward`` (the start of the last step): exact enough for a bound.
    """
    mujoco.mj_energyPos(m, d)
    mujoco.mj_energyVel(m, d)
    return float(d.energy[0] + d.energy[1])


def simulate(model, controller, duration: float, rate_hz: float, references: dict,
             disturbance=None, channels: SEAChannels | None = None, delay_samples: int = 1,
             data=None, keyframe: str | None = None, meta: dict | None = None, check_s: float = 0.05,
             log_states: bool = False, observers=(), max_power_W: float | None = None,
             energy_slack_J: float = 1.0) -> Trace:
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
    """
    check(duration > 0, "duration", duration, "a positive number of seconds")
    check(check_s > 0, "check_s", check_s, "a check period > 0 s")
    check(max_power_W is None or max_power_W >= 0, "max_power_W", max_power_W, "None or a power >= 0 W")
    channels = channels or SEAChannels.from_model(model)
    data = data if data is not None else mujoco.MjData(model)
    if keyframe is not None:
        mujoco.mj_resetDataKeyframe(model, data, _id(model, mujoco.mjtObj.mjOBJ_KEY, keyframe))
    h = model.opt.timestep
    n_steps = int(round(duration / h))
    sps = max(1, round(1 / (rate_hz * h)))
    loop = ControlLoop(model, data, controller, channels, rate_hz, references, disturbance,
                       delay_samples, n_log=-(-n_steps // sps), log_states=log_states)
    # event schedule in whole steps: divergence checks and observers
    periods = [max(1, int(round(check_s / h)))] + [max(1, int(round(o.period_s / h))) for o in observers]
    due = list(periods)
    meta = dict(meta or {})
    spec = mujoco.mjtState.mjSTATE_FULLPHYSICS
    good = np.zeros(mujoco.mj_stateSize(model, spec))    # state at the last check that passed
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
                    why = _diverged(model, data, channels)
                    if why is None and max_power_W is not None:
                        e = mechanical_energy(model, data)
                        bound = max_power_W * (data.time - t0) + energy_slack_J
                        if not (e - e0 <= bound):
                            why = (f"mechanical energy grew by {e - e0:.6g} J since t0, more than the "
                                   f"{bound:.6g} J the actuators can supply ({max_power_W:g} W)",
                                   "mechanical energy", channels.names[0] if channels.n == 1 else None)
                    if why:
                        message, quantity, sea = why
                        trace = loop.trace({**meta, "complete": False, "stop_reason": message,
                                            "diverged": {"time_s": float(data.time), "sea": sea,
                                                         "quantity": quantity, "last_good_time_s": good_t}})
                        raise SimulationDiverged(message, float(data.time), trace, sea=sea, quantity=quantity,
                                                 last_state=good.copy(), last_good_time=good_t)
                    mujoco.mj_getState(model, data, good, spec)
                    good_t = float(data.time)
                for i, o in enumerate(observers, start=1):
                    if done >= due[i]:
                        o(model, data, loop)
                for i in range(len(due)):
                    while due[i] <= done:
                        due[i] += periods[i]
        except KeyboardInterrupt as exc:
            exc.trace = loop.trace({**meta, "complete": False, "stop_reason": "interrupted",
                                    "interrupted_at_s": float(data.time)})
            raise
    return loop.trace({**meta, "complete": True})
