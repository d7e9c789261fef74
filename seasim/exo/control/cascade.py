"""Joint-level control of the exo: joint impedance -> r(q) -> SEA force reference -> force loop.

:class:`ExoController` is one controller for all six SEAs, run by
:class:`seasim.runtime.ControlLoop` like the bench's force controllers. Per control sample, in
one vectorised step into preallocated arrays:

1. read the joint encoders and tachometers (the ``<prefix>joint_pos`` / ``joint_vel`` sensors)
   from ``data.sensordata`` at addresses found once at construction (the loop itself gives
   only the SEA measurements, here ``F_l``);
2. the outer loop: the desired joint impedance (stiffness K, damping B about the reference
   angle q_ref(t), with the reference velocity)
   ``tau_ref = K (q_ref - q) + B (qd_ref - qd) + tau_ff``;
3. the force reference through the moment arm, ``F_ref = tau_ref / r(q)``
   (:meth:`~seasim.urdf.moment_arm.MomentArm.r_into`), limited to +-F_max;
4. the inner loop: any force controller with inputs ``(F_ref, F_l)`` (the paper's PID, or the
   H-infinity law built by :func:`seasim.controllers.force_law`), for the six SEAs at once.

Modes: ``"impedance"`` (above), ``"zero_force"`` (F_ref = 0: the exo tries to be transparent),
``"unpowered"`` (F_m = 0: the motors are off and the person back-drives the ball screws) and
``"sea_impedance"``: no joint loop; each SEA runs the paper's impedance controller (inputs
``(x_ref, x_l, F_l)``, :func:`seasim.exo.control.loops.impedance_loops`) on the actuator-space reference
``x_ref = L(q_ref) - L(q_mid)`` (:func:`actuator_reference`: the chain extension ``<prefix>ee_pos``
the SEA would read at the reference angle; x_l is that sensor).

An optional ``world`` object (:mod:`seasim.exo.control.world`) is advanced at
every sample before the controller: it simulates the environment (the person's muscles, an
external push) at the control rate. It is not part of the exo's controller; it rides on the
control callback because the runtime offers no other per-sample hook.
"""

from __future__ import annotations

import numpy as np

from ...errors import check
from ...model import names as N
from ...native.callback import NativeUpdate
from ...runtime import Controller, ControllerWrapper, sensor_addresses
from .world import HumanDriver, JointDisturbance, sample_table

__all__ = [
    "MODES",
    "ExoController",
    "actuator_reference",
]

MODES = ("impedance", "zero_force", "unpowered", "sea_impedance")


def _per_joint(value, n: int, name: str) -> np.ndarray:
    a = np.broadcast_to(np.asarray(value, float), (n,)).copy()
    check(bool(np.all(np.isfinite(a))) and bool(np.all(a >= 0)), name, value, f"numbers >= 0 (one or {n})")
    return a


class ExoController(ControllerWrapper):
    """Cascaded joint impedance / SEA force controller for the ``n`` SEAs of an exo model.

    Parameters
    ----------
    model, data : mujoco.MjModel, mujoco.MjData
        The exo (the controller reads its joint sensors from ``data`` as hardware reads encoders).
    exo : seasim.exo.model.options.ExoModel
        For the SEA order, names and the moment arms r(q).
    inner : Controller
        Force controller for ``n`` SEAs with inputs ``("F_ref", "F_l")`` (e.g.
        ``force_law("pid").runtime(6, f_max)``).
    stiffness, damping : float or array (n,)
        Desired joint impedance K [N m/rad] and B [N m s/rad].
    q_ref : array (n_samples, n) or (n,)
        Reference joint angles at the sample instants, rad; the last row is held after the end.
    qd_ref : array, optional
        Reference joint velocities, rad/s (default 0).
    tau_ff : array, optional
        Feed-forward joint torque, N m, same layout (default 0).
    mode : str
        One of :data:`MODES`.
    f_max : float or array (n,)
        Limit of the force reference, N (the motors' F_max).
    x_ref : array (n_samples, n), optional
        Mode ``"sea_impedance"`` only: the actuator-space reference of each SEA, m
        (:func:`actuator_reference`); ``inner`` then has the inputs ``("x_ref", "x_l", "F_l")``.
    world : object, optional
        ``world.update(k)`` is called at sample k before the controller (see module docstring).
    log_sensors : sequence of str
        Further scalar sensors recorded at every sample (cuff deflections, the person's joints).
    n_log : int
        Samples to record (preallocated).
    """

    kind = "exo"
    inputs = ("F_l",)

    def __init__(
        self,
        model,
        data,
        exo,
        inner,
        stiffness,
        damping,
        q_ref,
        qd_ref=None,
        tau_ff=None,
        mode: str = "impedance",
        f_max=2600.0,
        world=None,
        log_sensors=(),
        n_log: int = 0,
        x_ref=None,
    ):
        check(mode in MODES, "mode", mode, "one of " + ", ".join(MODES))
        check(isinstance(inner, Controller), "inner controller", type(inner).__name__, "a runtime Controller")
        super().__init__(inner)
        n = len(exo.mounts)
        self.n, self.mode, self.exo, self.world, self.data = n, mode, exo, world, data
        self.dt = inner.dt
        sea = mode == "sea_impedance"
        want = ("x_ref", "x_l", "F_l") if sea else ("F_ref", "F_l")
        check(tuple(inner.inputs) == want, "inner controller inputs", inner.inputs, str(want))
        check(not sea or x_ref is not None, "x_ref", None, "an actuator reference table for mode sea_impedance")
        # what the control loop measures for this controller: F_l (and x_l = <prefix>ee_pos)
        self.inputs = ("F_l", "x_l") if sea else ("F_l",)
        self.x_ref = sample_table(x_ref, n, "x_ref") if sea else None
        self.K = _per_joint(stiffness, n, "stiffness")
        self.B = _per_joint(damping, n, "damping")
        self.f_max = np.broadcast_to(np.asarray(f_max, float), (n,)).copy()
        self.q_ref = sample_table(q_ref, n, "q_ref")
        self.qd_ref = sample_table(np.zeros(n) if qd_ref is None else qd_ref, n, "qd_ref")
        self.tau_ff = sample_table(np.zeros(n) if tau_ff is None else tau_ff, n, "tau_ff")
        self.arms = exo.arms
        a = exo.arms
        self._c13, self._c2, self._c3, self._s = (np.array(x, float) for x in (a.c1 - a.c3, a.c2, a.c3, a.s))
        self.q_adr = sensor_addresses(model, [p + N.JOINT_POS for p in exo.prefixes])
        self.qd_adr = sensor_addresses(model, [p + N.JOINT_VEL for p in exo.prefixes])
        self.log_names = tuple(log_sensors)
        self.x_adr = sensor_addresses(model, self.log_names)
        self.sensordata = data.sensordata
        # the loop writes F_l here; the inner controller's inputs are written into its own array
        self.v = np.zeros((n, len(self.inputs)))
        iv = inner.v
        ni = len(want)
        self._iv = iv if isinstance(iv, np.ndarray) and iv.shape == (n, ni) else np.zeros((n, ni))
        self._iv_ref, self._iv_fl, self._v_fl = self._iv[:, 0], self._iv[:, ni - 1], self.v[:, 0]
        if sea:
            self._iv_xl, self._v_xl = self._iv[:, 1], self.v[:, 1]
        self.q, self.qd, self.r = np.zeros(n), np.zeros(n), np.zeros(n)
        self.tau, self.F_ref = np.zeros(n), np.zeros(n)
        self._w1, self._w2 = np.zeros(n), np.zeros(n)
        self.n_log = max(int(n_log), 0)
        self.log_q = np.zeros((self.n_log, n))
        self.log_qd = np.zeros((self.n_log, n))
        self.log_tau = np.zeros((self.n_log, n))
        self.log_F_ref = np.zeros((self.n_log, n))
        self.log_x = np.zeros((self.n_log, len(self.log_names)))
        self._row, self._L = np.zeros(n), np.zeros(n)
        self.k = 0

    def _r_into(self, q: np.ndarray) -> None:
        """r(q) into ``self.r`` (:meth:`MomentArm.r`, with its coefficient differences precomputed)."""
        c, sn, L, r = self._w1, self._w2, self._L, self.r
        np.cos(q, out=c)
        np.sin(q, out=sn)
        np.multiply(self._c13, c, out=L)
        np.multiply(self._c2, sn, out=r)
        L += r
        L += self._c3
        L *= -2.0
        L += self._s
        np.sqrt(L, out=L)  # L(q)
        np.multiply(self._c13, sn, out=r)
        c *= self._c2
        r -= c
        r /= L

    # ------------------------------------------------------------ runtime interface
    def reset(self) -> None:
        """Forget all state (the inner loop's too); the next update is sample 0."""
        self.inner.reset()
        self.k = 0

    def update(self, v: np.ndarray, out: np.ndarray) -> None:
        """One sample: ``v`` (n, 1) = F_l of each SEA -> motor force commands ``out`` (n,)."""
        k = self.k
        if self.world is not None:
            self.world.update(k)
        sd, q, qd, tau, F = self.sensordata, self.q, self.qd, self.tau, self.F_ref
        sd.take(self.q_adr, out=q, mode="clip")
        sd.take(self.qd_adr, out=qd, mode="clip")
        if self.mode == "sea_impedance":
            tau.fill(0.0)
            F.fill(0.0)
            self.x_ref.take(k, axis=0, out=self._iv_ref, mode="clip")
            np.copyto(self._iv_xl, v[:, 1] if v is not self.v else self._v_xl)
            np.copyto(self._iv_fl, v[:, 0] if v is not self.v else self._v_fl)
            self.inner.update(self._iv, out)
        elif self.mode == "impedance":
            w1, row = self._w1, self._row
            self.q_ref.take(k, axis=0, out=row, mode="clip")  # row k (the last one held after the end)
            np.subtract(row, q, out=tau)
            tau *= self.K
            self.qd_ref.take(k, axis=0, out=row, mode="clip")
            np.subtract(row, qd, out=w1)
            w1 *= self.B
            tau += w1
            self.tau_ff.take(k, axis=0, out=row, mode="clip")
            tau += row
            self._r_into(q)
            np.divide(tau, self.r, out=F)
            np.minimum(F, self.f_max, out=F)
            np.negative(self.f_max, out=self._w1)
            np.maximum(F, self._w1, out=F)
        else:
            tau.fill(0.0)
            F.fill(0.0)
        if self.mode == "unpowered":
            out.fill(0.0)
        elif self.mode != "sea_impedance":
            np.copyto(self._iv_ref, F)
            np.copyto(self._iv_fl, v[:, 0] if v is not self.v else self._v_fl)
            self.inner.update(self._iv, out)
        if k < self.n_log:
            self.log_q[k] = q
            self.log_qd[k] = qd
            self.log_tau[k] = tau
            self.log_F_ref[k] = F
            if self.log_names:
                sd.take(self.x_adr, out=self.log_x[k], mode="clip")
        self.k = k + 1

    def native_update(self) -> NativeUpdate | str | None:
        """This cascade as C for the native control loop (:func:`seasim.exo.control.native.exo_update`),
        or a one-line reason why it runs on the Python path."""
        from .native import exo_update

        if type(self).update is not ExoController.update:
            return f"{type(self).__name__} redefines update()"
        worlds = {type(None): None, HumanDriver: "human", JointDisturbance: "disturbance"}
        if type(self.world) not in worlds:
            return f"world object {type(self.world).__name__} has no native form"
        return exo_update(self, worlds[type(self.world)], MODES.index(self.mode))

    # ------------------------------------------------------------ results
    def columns(self, k: int) -> dict[str, np.ndarray]:
        """Trace columns of the first ``k`` samples: joint angles, references, torques, logged sensors."""
        k = min(k, self.n_log, self.k)
        cols = {}
        for i, name in enumerate(self.exo.names):
            cols[f"{name}/q_rad"] = self.log_q[:k, i].copy()
            cols[f"{name}/qd_rad_per_s"] = self.log_qd[:k, i].copy()
            idx = np.minimum(np.arange(k), len(self.q_ref) - 1)
            cols[f"{name}/q_ref_rad"] = self.q_ref[idx, i].copy()
            cols[f"{name}/tau_ref_Nm"] = self.log_tau[:k, i].copy()
            cols[f"{name}/F_ref_N"] = self.log_F_ref[:k, i].copy()
            if self.x_ref is not None:
                cols[f"{name}/x_ref_m"] = self.x_ref[np.minimum(np.arange(k), len(self.x_ref) - 1), i].copy()
        for j, name in enumerate(self.log_names):
            cols[f"sensor/{name}"] = self.log_x[:k, j].copy()
        return cols

    def joint_control(self) -> "ExoController":
        """This cascade: its joint angles, reference table and logged force references (the video panel's)."""
        return self


def actuator_reference(exo, q_ref, tau_ff=None, laws=None) -> np.ndarray:
    """Actuator-space reference x_ref [m] of each SEA for the joint reference ``q_ref`` (n_samples, n).

    ``x_ref = L(q_ref) - L(q_mid)``: the chain extension ``<prefix>ee_pos`` (= x_m + spring
    deflection, the impedance controller's x_l) that the SEA reads at the reference angle (the
    builder puts the nut's zero at the mid-range length L(q_mid)). With a feed-forward joint torque
    ``tau_ff`` and the SEAs' impedance ``laws`` (Z = 1/(B_v s + K_v), sign sigma), the reference is
    shifted so that the rendered spring holds it statically: the controller's target is
    x_l = x_ref + sigma F_l / K_v, hence x_ref -= sigma (tau_ff / r(q_ref)) / K_v.
    """
    q = np.atleast_2d(np.asarray(q_ref, float))
    x = exo.arms.length(q) - exo.arms.length(np.asarray(exo.q_mid, float))[None, :]
    if tau_ff is not None and laws is not None:
        sig = np.array([law.spec.z_sign for law in laws], float)
        kv = np.array([law.spec.k_v for law in laws], float)
        tau = np.broadcast_to(np.asarray(tau_ff, float), q.shape)
        x = x - sig * (tau / exo.arms.r(q)) / kv
    return np.ascontiguousarray(x)
