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

import control
import mujoco
import numpy as np
from scipy.linalg import block_diag

from .errors import SeasimError, SimulationDiverged, check
from .trace import Trace

__all__ = ["SEAChannels", "LinearController", "ControlLoop", "ControllerError", "MEASUREMENTS",
           "simulate"]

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
    def from_model(cls, model: mujoco.MjModel, names=("sea",), prefixes=("",)) -> "SEAChannels":
        motors, dists, ks, fmax = [], [], [], []
        for prefix in prefixes:
            motor = _id(model, mujoco.mjtObj.mjOBJ_ACTUATOR, prefix + "motor")
            motors.append(motor)
            dists.append(_id(model, mujoco.mjtObj.mjOBJ_ACTUATOR, prefix + "disturbance"))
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


def _id(model, kind, name: str) -> int:
    i = mujoco.mj_name2id(model, kind, name)
    if i < 0:
        raise SeasimError(f"model {mujoco.mjOBJSTRING[kind] if hasattr(mujoco, 'mjOBJSTRING') else kind}",
                          name, "an element the SEA model defines (is this an SEA model?)")
    return i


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
        self.x[:] = self.w[: self.x.size]
        out[:] = self.w[self.x.size:]

    def state_vector(self, out: np.ndarray) -> None:
        out[:] = self.x.reshape(self.n, self.nx)


class ControlLoop:
    """One controller for all SEAs of ``model``, run in MuJoCo's control callback.

    Parameters
    ----------
    model, data : mujoco.MjModel, mujoco.MjData
    controller : LinearController or PIDController
        Anything with ``inputs``, ``n_states``, ``reset()``, ``update(v, out)``, ``state_vector(out)``.
        If it has an attribute ``v`` (a C-contiguous ``(n, n_inputs)`` array), the loop writes the
        inputs there and passes it as ``v`` (no copy).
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
        Also record the controller states (``state_vector``) at every sample.

    Notes
    -----
    The hot path (see ``docs/performance.md``) is built once, in :meth:`_build_callback`: every
    array it touches is preallocated and bound to a closure variable, the sample test is one
    float comparison of ``d.time`` with the next sample instant, the measurements of all SEAs are
    gathered and calibrated by one matrix-vector product from the window of ``d.sensordata`` they
    occupy (that window is what the log records; the trace computes the signals from it with the
    same calibration), and the saturated command is clipped in place in its log row.
    :meth:`step` (used by :func:`simulate`) installs the callback only for the physics steps that
    start at a sample instant, so the steps in between run without entering Python at all.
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
        self.meas_col = meas_idx - self.sens_lo       # column of each measurement in the logged window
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

        # signal vector sig = [refs..., measurements...] and the controller's input permutation
        self.sig_names = self.ref_names + self.meas_names
        self.n_ref = len(self.ref_names) * n
        for name in controller.inputs:
            check(name in self.sig_names, "controller input", name,
                  "a reference given to the loop or a measurement: " + ", ".join(self.sig_names))
        ni = len(controller.inputs)
        v = getattr(controller, "v", None)
        if not (isinstance(v, np.ndarray) and v.shape == (n, ni) and v.flags.c_contiguous and v.dtype == float):
            v = np.zeros((n, ni))
        self.v = v
        self.v_flat = v.reshape(-1)
        # v = G @ window + ref_part[k]: G picks and calibrates the measurements (one nonzero per
        # row, so the product is exactly gain * sensor), ref_part holds the references' share
        self.G = np.zeros((n * ni, ns))
        self.ref_part = np.zeros((n_ref_rows, n * ni))
        for i in range(n):
            for j, name in enumerate(controller.inputs):
                row = i * ni + j
                s = self.sig_names.index(name)
                if s < len(self.ref_names):
                    self.ref_part[:, row] = self.ref_table[:, s * n + i]
                else:
                    q = (s - len(self.ref_names)) * n + i
                    self.G[row, self.meas_col[q]] = self.meas_gain[q]
        self.uses_refs = any(name in self.ref_names for name in controller.inputs)
        self.f_max = channels.f_max.astype(float)
        self.motor_ids = np.asarray(channels.motor_ids)
        self.dist_ids = np.asarray(channels.disturbance_ids)

        # preallocated log: time, the sensor window, the command and the saturated command
        self.n_log = max(int(n_log), 0)
        self.log_t = np.zeros(self.n_log)
        self.log_s = np.zeros((self.n_log, ns))
        self.log_u = np.zeros((self.n_log, n))
        self.log_sat = np.zeros((self.n_log, n))
        self.log_states = log_states and controller.n_states > 0
        self.log_x = np.zeros((self.n_log if self.log_states else 0, n, max(controller.n_states, 1)))
        self._state = [0.0, 0, 0, False, 0.0, np.zeros(n)]   # see _build_callback
        self._callback = self._build_callback()
        self._installed = False
        self.reset()

    # ------------------------------------------------------------------ state
    def reset(self) -> None:
        """Forget all controller and loop state; the next callback is sample 0."""
        self.ctrl.reset()
        t0 = float(self.data.time)
        # [next sample threshold, k_next, updates, rk4 armed, t0, command applied with the delay]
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

    def __enter__(self) -> "ControlLoop":
        if mujoco.get_mjcb_control() is not None:
            raise RuntimeError("another control callback is installed (one ControlLoop at a time per process)")
        mujoco.set_mjcb_control(self._callback)
        self._installed = True
        return self

    def __exit__(self, *exc) -> None:
        self._installed = False
        mujoco.set_mjcb_control(None)

    def step(self, nstep: int) -> None:
        """Advance ``nstep`` physics steps (inside the ``with`` block); the same result as
        ``mj_step(model, data, nstep)`` with the callback installed throughout.

        The callback is installed only for the steps that start at a sample instant; the steps in
        between, where it would return at once, run in MuJoCo's C loop without entering Python.
        Under RK4 the skipped last stage of the step before a sample instant is accounted for.
        """
        m, d, st = self.model, self.data, self._state
        if not self._installed or self.sps == 1:
            mujoco.mj_step(m, d, nstep)
            return
        cb, h, tol, rk4 = self._callback, self.h, self.tol, self.rk4
        step, set_cb = mujoco.mj_step, mujoco.set_mjcb_control
        while nstep > 0:
            gap = int((st[0] + tol - d.time) / h + 0.5)   # whole steps to the next sample instant
            if gap > 0:
                set_cb(None)
                try:
                    step(m, d, min(gap, nstep))
                finally:
                    set_cb(cb)
                nstep -= min(gap, nstep)
            else:
                if rk4 and st[1] > 0:
                    st[3] = True         # the last RK4 stage at this instant ran without the callback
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
        log_t, log_s, log_u, log_sat, n_log = self.log_t, self.log_s, self.log_u, self.log_sat, self.n_log
        log_states, log_x, state_vector = self.log_states, self.log_x, self.ctrl.state_vector
        n = self.ch.n
        s_scr, u_scr, sat_scr = np.zeros(log_s.shape[1]), np.zeros(n), np.zeros((2, n))
        G, v, v_flat, update = self.G, self.v, self.v_flat, self.ctrl.update
        uses_refs, ref_part, n_ref_rows = self.uses_refs, self.ref_part, len(self.ref_part)
        has_w, w_table, n_w_rows = self.has_disturbance, self.w_table, len(self.w_table)
        lo, hi = -self.f_max, self.f_max
        dot, add, copyto, maximum, minimum = np.dot, np.add, np.copyto, np.maximum, np.minimum

        def callback(m, d):
            t = d.time
            if t < st[0] or d is not data:
                return                                   # between sample instants (or another MjData)
            x = (t - st[4]) / period
            k = int(x + 0.5)
            if abs(x - k) * period > tol or k < st[1]:
                return                                   # not a sample instant (e.g. RK4 half step)
            if rk4 and k > 0 and not st[3]:
                st[3] = True                             # RK4's last stage: intermediate state, skip
                return
            st[3] = False
            try:
                if k < n_log:
                    s_row, u_row, sat_row = log_s[k], log_u[k], log_sat[k]
                    log_t[k] = t
                else:
                    s_row, u_row, sat_row = s_scr, u_scr, sat_scr[k & 1]
                copyto(s_row, window)
                dot(G, s_row, out=v_flat)
                if uses_refs:
                    add(v_flat, ref_part[k if k < n_ref_rows else n_ref_rows - 1], out=v_flat)
                update(v, u_row)
                maximum(u_row, lo, out=sat_row)
                minimum(sat_row, hi, out=sat_row)
                applied = st[5] if delay else sat_row
                if ctrl_view is not None:
                    copyto(ctrl_view, applied)
                else:
                    d.ctrl[ctrl_ids] = applied
                st[5] = sat_row
                if has_w or k == 0:
                    w = w_table[k if k < n_w_rows else n_w_rows - 1]
                    if dist_view is not None:
                        copyto(dist_view, w)
                    else:
                        d.ctrl[dist_ids] = w
                if log_states and k < n_log:
                    state_vector(log_x[k])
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
        n = self.ch.n
        idx = np.minimum(np.arange(k), len(self.ref_table) - 1)
        sig = np.empty((k, len(self.sig_names) * n))
        sig[:, :self.n_ref] = self.ref_table[idx]
        sig[:, self.n_ref:] = self.log_s[:k][:, self.meas_col] * self.meas_gain   # as the controller saw them
        applied = self.log_sat[:k].copy()
        if self.delay and k:
            applied[1:] = self.log_sat[:k - 1]
            applied[0] = 0.0
        w = self.w_table[np.minimum(np.arange(k), len(self.w_table) - 1)]
        cols = {"t_s": self.log_t[:k].copy()}
        for i, sea in enumerate(self.ch.names):
            for j, name in enumerate(self.sig_names):
                unit = REF_UNITS.get(name) or MEASUREMENTS[name][2]
                cols[f"{sea}/{name}_{unit}"] = sig[:, j * n + i].copy()
            cols[f"{sea}/F_m_cmd_N"] = self.log_u[:k, i].copy()
            cols[f"{sea}/F_m_N"] = applied[:, i].copy()
            cols[f"{sea}/w_N"] = w[:, i].copy()
            if self.log_states:
                for s in range(self.ctrl.n_states):
                    cols[f"{sea}/ctrl_x{s}"] = self.log_x[:k, i, s].copy()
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


def _diverged(m, d) -> str | None:
    """A diagnosis if the state is not finite or MuJoCo raised a warning, else None."""
    for i, w in enumerate(d.warning):
        if w.number:
            return f"MuJoCo warning {mujoco.mjtWarning(i).name} (count {w.number}, info {w.lastinfo})"
    for name in ("qpos", "qvel", "qacc"):
        arr = getattr(d, name)
        if not np.all(np.isfinite(arr)):
            j = int(np.flatnonzero(~np.isfinite(arr))[0])
            dof_joint = m.dof_jntid[j] if name != "qpos" else None
            label = mujoco.mj_id2name(m, mujoco.mjtObj.mjOBJ_JOINT, dof_joint) if dof_joint is not None else j
            return f"{name}[{j}] ({label}) is not finite"
    return None


def simulate(model, controller, duration: float, rate_hz: float, references: dict,
             disturbance=None, channels: SEAChannels | None = None, delay_samples: int = 1,
             data=None, keyframe: str | None = None, meta: dict | None = None, check_s: float = 0.05,
             log_states: bool = False, observers=()) -> Trace:
    """Run ``model`` for ``duration`` s with ``controller`` in the control callback.

    Returns the trace sampled at the control rate. Divergence (non-finite state or a MuJoCo
    warning) raises :class:`~seasim.errors.SimulationDiverged` carrying the partial trace,
    marked ``complete = False``; so does Ctrl-C (``KeyboardInterrupt.trace``).

    ``observers`` (video writers, live viewers, progress bars) have a ``period_s`` and are
    called as ``observer(model, data, loop)`` at t0 and every ``period_s`` of simulated time,
    between ``mj_step`` calls; they may call ``mj_forward`` (renderers do), which never
    advances the controller. They read the state; they must not change it.
    """
    check(duration > 0, "duration", duration, "a positive number of seconds")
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
                    why = _diverged(model, data)
                    if why:
                        trace = loop.trace({**meta, "complete": False, "stop_reason": why})
                        raise SimulationDiverged(why, data.time, trace)
                for i, o in enumerate(observers, start=1):
                    if done >= due[i]:
                        o(model, data, loop)
                for i in range(len(due)):
                    while due[i] <= done:
                        due[i] += periods[i]
        except KeyboardInterrupt as exc:
            exc.trace = loop.trace({**meta, "complete": False, "stop_reason": "interrupted"})
            raise
    return loop.trace({**meta, "complete": True})
