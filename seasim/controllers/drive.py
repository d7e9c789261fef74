"""The motor drive between the controller and the nut, as a wrapper around any runtime controller.

:class:`DriveController` composes like :class:`~seasim.controllers.safety.SafeController`: the
inner controller computes the force command F_m; per control sample and per SEA the drive
(:class:`seasim.drive.DriveParams`) then

- limits it to what the power stage can make at the measured nut speed v_m (tachometer):

  * ``voltage`` mode (the paper's): the command is the terminal voltage as a force,
    F_m = F_stall u / U, clipped to +-F_max (the actuator's ctrlrange); the plant carries the
    electrical damping b_el in b_m. The current ``i = (F_m - b_el v_m) / (eta k_t / c)`` is held
    within +-I_peak by narrowing the command to ``b_el v_m +- F(I_peak)``. With the drive's
    ``winding_lag`` the current follows through the winding's L / R: the command is the voltage
    held over the sample, the force the one the sample's mean current makes;
  * ``current`` mode: the command is the current demand (F_m / (eta k_t / c)), clipped to
    +-I_peak, optionally lagged by the current loop, and held within the voltage the supply can
    drive at the speed, ``|R i + k_e v_m / c| <= U`` (the force-speed line); the plant has only
    mechanical friction in b_m;

- with ``condition=True``, conditions the anti-windup of the force laws inside the inner
  controller (the PID's back-calculation, the H-infinity law's Hanus conditioning) on the command
  it delivers rather than on +-F_max alone (:class:`~seasim.controllers.windup.DriveConditioning`).
  Off by default: measured in the exo it starts a limit cycle (docs/drive.md, "Anti-windup behind
  the drive");
- when unpowered (``powered=False``, or the inner controller reports ``tripped``: safe torque
  off) applies the terminal condition (:data:`seasim.drive.TERMINALS`);
- subtracts the Coulomb friction ``F_c sign(v_m)``;
- integrates the copper loss ``R(T_w) i**2`` and the two-node thermal model.

Per sample it records the current, terminal voltage, winding and housing temperature, and
whether the drive limited the command (``drive_limited``: the command the inner controller asked
for was not achievable). With the paper's SEA in voltage mode and no active limit the command
passes unchanged (bit for bit): the physics is the MJCF's, as before.

:meth:`DriveController.native_update` gives the native control loop the same steps in C
(:mod:`seasim.controllers.native_drive`) around the inner controller's own native form.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np

from ..drive.model import COPPER_ALPHA_PER_K, DriveParams
from ..errors import check
from ..native.callback import NativeUpdate
from ..params import SEAParams
from ..runtime import Controller, ControllerWrapper
from ..trace import Trace
from .windup import DriveConditioning

__all__ = ["DriveController", "drive_metrics", "DRIVE_COLUMNS"]

DRIVE_COLUMNS = ("current_A", "voltage_V", "winding_temp_C", "housing_temp_C", "drive_limited")
"""Trace columns the drive adds per SEA (``<sea>/<column>``)."""


class DriveController(ControllerWrapper):
    """Wrap ``inner`` with the drives of its ``n`` SEAs.

    Parameters
    ----------
    inner : Controller
        The runtime controller whose command the drive delivers.
    drives : sequence of DriveParams
        One per SEA (same order as the loop's SEAs).
    seas : sequence of SEAParams
        The SEAs' parameters (F_max: the actuator ctrlrange; b_m: the plant's damping).
    dt : float
        Control period, s.
    names : sequence of str, optional
    powered : bool
        False: the drive never powers the motors (e.g. the exo's ``unpowered`` mode).
    n_log : int
        Samples to record.
    condition : bool
        Condition the anti-windup of the force laws inside ``inner`` on the command the drive
        delivers (:class:`~seasim.controllers.windup.DriveConditioning`); False (the default): each
        law conditions on its own limit +-F_max only.
    """

    kind = "drive"

    def __init__(
        self,
        inner: Controller,
        drives: Sequence[DriveParams],
        seas: Sequence[SEAParams],
        dt: float,
        names: Sequence[str] | None = None,
        powered: bool = True,
        n_log: int = 0,
        condition: bool = False,
    ) -> None:
        super().__init__(inner)
        self.dt, self.powered = float(dt), bool(powered)
        check(self.dt > 0, "dt", dt, "a control period > 0 s")
        self.drives = tuple(d.validate() for d in drives)
        self.seas = tuple(seas)
        n = self.n = len(self.drives)
        check(len(self.seas) == n, "seas", len(self.seas), f"{n} SEA parameter sets (one per drive)")
        for d, p in zip(self.drives, self.seas):
            check(math.isclose(d.lead_m, p.lead_m), "drive.lead_m", d.lead_m, f"the SEA's lead {p.lead_m} m")
        self.names = tuple(names) if names is not None else tuple(f"sea{i}" for i in range(n))
        self.inputs = tuple(inner.inputs) + (() if "v_m" in inner.inputs else ("v_m",))
        self.n_inner = len(inner.inputs)
        self.i_vm = self.inputs.index("v_m")
        arr = lambda f: np.array([f(d, p) for d, p in zip(self.drives, self.seas)], float)  # noqa: E731
        self.voltage_mode = np.array([d.mode == "voltage" for d in self.drives])
        self.winding_lag = np.array([d.mode == "voltage" and d.winding_lag and d.inductance_H > 0 for d in self.drives])
        self.all_voltage = bool(self.voltage_mode.all() and not self.winding_lag.any())
        self.fpa = arr(lambda d, p: d.force_per_amp_N_per_A)
        self.b_el = arr(lambda d, p: d.b_electrical)
        self.f_max = arr(lambda d, p: p.f_max)
        self.f_i = arr(lambda d, p: d.current_limited_force_N)
        self.f_c = arr(lambda d, p: d.coulomb_force_N)
        self.U = arr(lambda d, p: d.supply_voltage_V)
        self.R = arr(lambda d, p: d.resistance_ohm)
        self.ke_c = arr(lambda d, p: d.torque_constant_Nm_per_A / d.screw_ratio)  # V per m/s
        self.i_max = arr(lambda d, p: d.peak_current_A)
        self.lag = arr(
            lambda d, p: 1.0 - math.exp(-2 * math.pi * d.current_loop_hz * self.dt) if d.current_loop_hz > 0 else 1.0
        )
        # the winding's L di/dt = u - R i - k_e v_m / c over a sample with u and v_m held, from the
        # current i0 at its start: i(t) = i_ss + (i0 - i_ss) exp(-t / tau), tau = L / R; the sample
        # applies its mean, i_ss + (i0 - i_ss) wl_b, and ends at i_ss + (i0 - i_ss) wl_a
        tau = arr(lambda d, p: d.inductance_H / d.resistance_ohm)
        self.wl_a = np.where(self.winding_lag, np.exp(-self.dt / np.where(tau > 0, tau, 1.0)), 0.0)
        self.wl_b = np.where(self.winding_lag, (1.0 - self.wl_a) * tau / self.dt, 0.0)
        self.term = [d.terminal for d in self.drives]
        th = [d.thermal for d in self.drives]
        self.rth1 = np.array([t.r_th_winding_housing_K_per_W for t in th])
        self.rth2 = np.array([t.r_th_housing_ambient_K_per_W for t in th])
        self.cw = np.array([t.winding_capacity_J_per_K for t in th])
        self.ch = np.array([t.housing_capacity_J_per_K for t in th])
        self.t_amb = np.array([t.ambient_temp_C for t in th])
        self.v_inner = np.zeros((n, self.n_inner))
        self.n_log = max(int(n_log), 0)
        self.log_i = np.zeros((self.n_log, n))
        self.log_v = np.zeros((self.n_log, n))
        self.log_lim = np.zeros((self.n_log, n))
        self._i_scr, self._bv, self._lo, self._hi = (np.zeros(n) for _ in range(4))
        self._lim = np.zeros(n)
        self._neg_f_max = -self.f_max
        self.cond = DriveConditioning(inner, n) if condition else None
        if self.cond is not None and not self.cond:
            self.cond = None
        self._cmd, self._target = np.zeros(n), np.zeros(n)
        self.i_end = np.zeros(n)  # the winding's current at the end of the last sample (winding_lag)
        self._trips = inner if inner.can_trip else None  # resolved once: who can switch the motors off
        self.reset()

    def reset(self) -> None:
        """Forget the inner controller's state, the current and the logs."""
        self.inner.reset()
        self.i = np.zeros(self.n)
        self.i_end[:] = 0.0
        self.log_lim[:] = 0.0
        self.k = 0

    # ------------------------------------------------------------------ the drive
    def _unpowered(self, v_m: np.ndarray) -> np.ndarray:
        """Force the motor makes with the drive off (terminal condition), as an actuator command."""
        F = np.zeros(self.n)
        e = self.b_el * v_m  # back-EMF as a braking force at the nut (shorted terminals)
        for j, term in enumerate(self.term):
            braking = -e[j]
            if term == "open":
                braking = 0.0
            elif term == "disabled":  # diodes conduct once the back-EMF exceeds the supply
                over = abs(v_m[j]) * self.ke_c[j] - self.U[j]
                braking = -math.copysign(over / self.R[j] * self.fpa[j], v_m[j]) if over > 0 else 0.0
            # voltage mode: the plant already brakes with b_el (shorted = u = 0); add the difference
            F[j] = braking + e[j] if self.voltage_mode[j] else braking
        return F

    def update(self, v: np.ndarray, out: np.ndarray) -> None:
        """One sample: the inner command, then what the drive delivers of it (see module docstring)."""
        v_m = v[:, self.i_vm]
        self.v_inner[:] = v[:, : self.n_inner]
        self.inner.update(self.v_inner, out)
        k = self.k
        log = k < self.n_log
        i = self.log_i[k] if log else self._i_scr
        trips = self._trips
        powered = self.powered and not (trips is not None and trips.tripped)
        if not powered:
            out[:] = self._unpowered(v_m)
            np.multiply(self.b_el, v_m, out=self._bv)
            np.subtract(out, self._bv * self.voltage_mode, out=i)
            i /= self.fpa
            self.i_end[:] = i
            limited = False
        elif self.all_voltage:
            bv, lo, hi = self._bv, self._lo, self._hi
            np.multiply(self.b_el, v_m, out=bv)
            np.subtract(bv, self.f_i, out=lo)
            np.add(bv, self.f_i, out=hi)
            limited = bool((out < lo).any() or (out > hi).any())
            if limited:
                np.logical_or(out < lo, out > hi, out=self._lim, casting="unsafe")
                np.maximum(lo, self._neg_f_max, out=lo)
                np.minimum(hi, self.f_max, out=hi)
                if self.cond is not None:
                    np.copyto(self._cmd, out)
                np.clip(out, lo, hi, out=out)
                if self.cond is not None:
                    self.cond.apply(self._cmd, out)
            np.subtract(out, bv, out=i)
            i /= self.fpa
        else:
            cmd, target = self._cmd, self._target
            np.copyto(cmd, out)
            for j in range(self.n):
                if self.voltage_mode[j]:
                    bv = self.b_el[j] * v_m[j]
                    lo = max(bv - self.f_i[j], -self.f_max[j])
                    hi = min(bv + self.f_i[j], self.f_max[j])
                    if not lo <= cmd[j] <= hi:
                        out[j] = min(max(cmd[j], lo), hi)
                    target[j] = out[j]
                    i[j] = (out[j] - bv) / self.fpa[j]
                    if self.winding_lag[j]:
                        i_ss, i0 = i[j], self.i_end[j]
                        i[j] = i_ss + (i0 - i_ss) * self.wl_b[j]
                        self.i_end[j] = i_ss + (i0 - i_ss) * self.wl_a[j]
                        out[j] = bv + i[j] * self.fpa[j]
                else:
                    dem = min(max(cmd[j] / self.fpa[j], -self.i_max[j]), self.i_max[j])
                    ij = self.i[j] + self.lag[j] * (dem - self.i[j])
                    emf = self.ke_c[j] * v_m[j]
                    i_lo, i_hi = (-self.U[j] - emf) / self.R[j], (self.U[j] - emf) / self.R[j]
                    ij = min(max(ij, i_lo), i_hi)
                    i[j] = ij
                    out[j] = ij * self.fpa[j]
                    # the law is conditioned on the static limits (current, voltage, F_max), not on the lag
                    t_lo = max(max(-self.i_max[j], i_lo) * self.fpa[j], -self.f_max[j])
                    t_hi = min(min(self.i_max[j], i_hi) * self.fpa[j], self.f_max[j])
                    target[j] = cmd[j] if t_lo <= cmd[j] <= t_hi else min(max(cmd[j], t_lo), t_hi)
            # limited: a static limit narrowed the command (not the current loop's lag, nor the ulp
            # of the round trip cmd / fpa * fpa of an unlimited current-mode command)
            np.not_equal(target, cmd, out=self._lim, casting="unsafe")
            limited = bool(self._lim.any())
            if limited and self.cond is not None:
                self.cond.apply(cmd, target)
        if powered and self.f_c.any():
            out -= self.f_c * np.sign(v_m)
        self.i = i
        if log:
            self.log_v[k] = v_m
            if limited:
                self.log_lim[k] = self._lim
        self.k = k + 1

    def native_update(self) -> NativeUpdate | str | None:
        """This drive (and its inner controller) as C for the native control loop
        (:func:`seasim.controllers.native_drive.drive_update`), or a one-line reason why it runs on
        the Python path."""
        from .native_drive import drive_update

        if type(self).update is not DriveController.update:
            return f"{type(self).__name__} redefines update()"
        return drive_update(self)

    def thermal(self, k: int | None = None) -> dict:
        """Voltage, winding and housing temperature and copper loss of the first ``k`` logged samples.

        The thermal model does not act back on the control (the force-speed line uses R at 25 deg C,
        as the paper's constant b_m), so it is integrated after the run from the logged current
        (explicit Euler at the control rate: dt << the winding's time constant).
        """
        m = min(self.n_log, self.k) if k is None else min(k, self.n_log, self.k)
        i, v_m = self.log_i[:m], self.log_v[:m]
        u = self.R * i + self.ke_c * v_m
        T_w, T_h = np.empty((m, self.n)), np.empty((m, self.n))
        tw, th = self.t_amb.copy(), self.t_amb.copy()
        dt, R, rth1, rth2, cw, ch, amb = self.dt, self.R, self.rth1, self.rth2, self.cw, self.ch, self.t_amb
        p = np.empty((m, self.n))
        for k in range(m):
            pk = R * (1.0 + COPPER_ALPHA_PER_K * (tw - 25.0)) * i[k] * i[k]
            q = (tw - th) / rth1
            T_w[k], T_h[k], p[k] = tw, th, pk
            tw = tw + dt * (pk - q) / cw
            th = th + dt * (q - (th - amb) / rth2) / ch
        return {"voltage_V": u, "winding_temp_C": T_w, "housing_temp_C": T_h, "copper_W": p}

    # ------------------------------------------------------------------ results
    def columns(self, k: int) -> dict[str, np.ndarray]:
        """The inner controller's columns and the drive's (:data:`DRIVE_COLUMNS`), ``k`` rows."""
        cols = self.inner.columns(k)
        m = min(k, self.n_log, self.k)
        th = self.thermal(m)
        tables = {
            "current_A": self.log_i[:m],
            "voltage_V": th["voltage_V"],
            "winding_temp_C": th["winding_temp_C"],
            "housing_temp_C": th["housing_temp_C"],
            "drive_limited": self.log_lim[:m],
        }
        for name in DRIVE_COLUMNS:
            for j, sea in enumerate(self.names):
                col = np.asarray(tables[name][:, j], float).copy()
                if m < k:
                    col = np.concatenate([col, np.full(k - m, np.nan)])
                cols[f"{sea}/{name}"] = col
        return cols


def drive_metrics(trace: Trace, names: Sequence[str], drives: Sequence[DriveParams]) -> dict:
    """Per SEA: ``peak_current_A``, ``rms_current_A``, ``winding_temp_rise_K``, ``copper_loss_J``
    (trapezoid of R(T) i^2 over the trace), ``peak_voltage_V``, ``drive_limited_pct``, and the limits."""
    out = {}
    t = trace.t
    for name, d in zip(names, drives):
        i = np.nan_to_num(trace[f"{name}/current_A"])
        u = np.nan_to_num(trace[f"{name}/voltage_V"])
        T_w = trace[f"{name}/winding_temp_C"]
        r_t = d.resistance_ohm * (1.0 + COPPER_ALPHA_PER_K * (np.nan_to_num(T_w, nan=25.0) - 25.0))
        p = r_t * i * i
        loss = float(np.sum(0.5 * (p[1:] + p[:-1]) * np.diff(t))) if len(t) > 1 else 0.0
        out[name] = {
            "peak_current_A": float(np.abs(i).max()) if len(i) else 0.0,
            "rms_current_A": float(np.sqrt(np.mean(i * i))) if len(i) else 0.0,
            "winding_temp_rise_K": float(np.nanmax(T_w) - d.thermal.ambient_temp_C) if len(i) else 0.0,
            "copper_loss_J": loss,
            "peak_voltage_V": float(np.abs(u).max()) if len(u) else 0.0,
            "drive_limited_pct": 100.0 * float(np.nanmean(trace[f"{name}/drive_limited"])) if len(i) else 0.0,
            "peak_current_limit_A": d.peak_current_A,
            "continuous_current_limit_A": d.continuous_limit_A,
            "winding_temp_rise_limit_K": d.thermal.allowed_rise_K,
        }
    keys = ("peak_current_A", "rms_current_A", "winding_temp_rise_K")
    out["max"] = {k: max(out[n][k] for n in names) for k in keys}
    out["total"] = {"copper_loss_J": float(sum(out[n]["copper_loss_J"] for n in names))}
    return out
