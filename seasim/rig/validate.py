"""Physics against theory: the bench's F_l/F_m frequency response and identified m, b, k.

The fixed-load bench (paper: x_l = 0) is driven open loop by a Schroeder-phased multisine
motor force, all components harmonics of ``w0`` so that one long window holds whole periods
of each. After a settling time the response is fitted by linear least squares (sine, cosine
and constant regressors) at every excited frequency:

- ``F_l/F_m`` uses the simulator's force sensor at the end-effector (independent of the
  spring calibration) and is compared with the paper's eq. 5, K_s / (m_m s^2 + b_m s + K_s);
- ``X_m/F_m`` (the nut encoder) gives m, b, k by linear least squares on
  F_m/X_m = k - m w^2 + j b w.

The motor force reaches MuJoCo as a zero-order hold at the physics timestep h; its
fundamental is the sampled phasor times exp(-j w h/2) sinc(w h/2), which is removed
exactly so that what remains is the error of the simulated physics itself.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass

import mujoco
import mujoco.rollout
import numpy as np

from ..design.plant import force_frf
from ..errors import check
from ..model import names as N
from ..params import PAPER_SEA, SEAParams
from ..signals import harmonic_grid, multisine
from .model import RigOptions, load_rig

__all__ = ["FRFResult", "measure_frf", "phasors", "DEFAULT_FREQS"]


DEFAULT_FREQS = harmonic_grid(24, 1.0, 1.0, 1000.0)
"""Excitation frequencies, rad/s: 24 harmonics of 1 rad/s from 1 to 1000 rad/s."""


@dataclass
class FRFResult:
    """Measured bench response and its comparison with eq. 5."""

    w_rad_s: np.ndarray
    frf: np.ndarray
    theory: np.ndarray
    frf_max_err_db: float
    frf_max_err_deg: float
    frf_max_err_db_all: float
    frf_max_err_deg_all: float
    err_band_rad_s: float
    m_identified_kg: float
    b_identified_Ns_per_m: float
    k_identified_N_per_m: float
    timestep_s: float
    integrator: str

    def summary(self) -> dict:
        """The JSON report (``seasim validate --json``)."""
        d = {k: v for k, v in asdict(self).items() if not isinstance(v, np.ndarray)}
        d["frequencies_rad_s"] = [float(x) for x in self.w_rad_s]
        d["frf_err_db"] = [float(x) for x in 20 * np.log10(np.abs(self.frf / self.theory))]
        d["frf_err_deg"] = [float(x) for x in np.degrees(np.angle(self.frf / self.theory))]
        return d


def phasors(t: np.ndarray, y: np.ndarray, w: np.ndarray) -> np.ndarray:
    """Least-squares complex amplitudes Y_i with y(t) ~ c + sum Re(Y_i exp(j w_i t))."""
    X = np.column_stack([np.ones_like(t)] + [f(wi * t) for wi in w for f in (np.cos, np.sin)])
    coef, *_ = np.linalg.lstsq(X, y, rcond=None)
    a, b = coef[1::2], coef[2::2]
    return a - 1j * b


def measure_frf(
    p: SEAParams = PAPER_SEA,
    opts: RigOptions = RigOptions(),  # noqa: B008 (frozen)
    w: np.ndarray = DEFAULT_FREQS,
    amplitude_N: float = 3.0,
    settle_s: float = 2.0,
    periods: int = 2,
    band_rad_s: float = 500.0,
) -> FRFResult:
    """Excite the fixed-load bench and measure F_l/F_m and X_m/F_m (see module doc)."""
    check(opts.load == "fixed", "load", opts.load, "'fixed' (eq. 5 assumes x_l = 0)")
    w = np.asarray(w, float)
    check(w.ndim == 1 and len(w) >= 2 and np.all(w > 0), "frequencies", w, "at least two positive rad/s")
    w0 = np.gcd.reduce(np.round(w * 1000).astype(np.int64)) / 1000.0
    model = load_rig(p, opts)
    h = model.opt.timestep
    n_settle = int(round(settle_s / h))
    n_fit = int(round(periods * 2 * np.pi / w0 / h))
    t = np.arange(n_settle + n_fit) * h
    u = multisine(t, w, amplitude_N)
    ctrl = np.zeros((1, len(t), model.nu))
    ctrl[0, :, 0] = u
    data = mujoco.MjData(model)
    state0 = np.zeros(mujoco.mj_stateSize(model, mujoco.mjtState.mjSTATE_FULLPHYSICS))
    mujoco.mj_getState(model, data, state0, mujoco.mjtState.mjSTATE_FULLPHYSICS)
    _, sens = mujoco.rollout.rollout(model, data, state0[None], ctrl)
    sens = sens[0]
    adr = {model.sensor(i).name: model.sensor_adr[i] for i in range(model.nsensor)}
    # sensordata row i is the state at t_i = i h, before the force u_i is applied
    sl = slice(n_settle, None)
    tt = t[sl]
    U = phasors(tt, u[sl], w) * np.exp(-0.5j * w * h) * np.sinc(w * h / (2 * np.pi))
    F_l = phasors(tt, sens[sl, adr[N.EE_FORCE]], w)
    X_m = phasors(tt, sens[sl, adr[N.NUT_POS]], w)
    frf = F_l / U
    theory = force_frf(p, w)
    ratio = frf / theory
    err_db, err_deg = np.abs(20 * np.log10(np.abs(ratio))), np.abs(np.degrees(np.angle(ratio)))
    band = w <= band_rad_s
    # F_m / X_m = k - m w^2 + j b w, each frequency weighted by 1/|Z| (relative error), so that
    # the fit is not dominated by the few highest frequencies where Z ~ m w^2 is largest
    Z = U / X_m
    wb, Zb = w[band], Z[band]
    scale = 1.0 / np.abs(Zb)
    rows = np.vstack(
        [
            np.column_stack([np.ones_like(wb), -(wb**2), 0 * wb]) * scale[:, None],
            np.column_stack([0 * wb, 0 * wb, wb]) * scale[:, None],
        ]
    )
    (k_id, m_id, b_id), *_ = np.linalg.lstsq(rows, np.concatenate([Zb.real, Zb.imag]) * np.tile(scale, 2), rcond=None)
    return FRFResult(
        w,
        frf,
        theory,
        float(err_db[band].max()),
        float(err_deg[band].max()),
        float(err_db.max()),
        float(err_deg.max()),
        band_rad_s,
        float(m_id),
        float(b_id),
        float(k_id),
        h,
        opts.integrator,
    )
