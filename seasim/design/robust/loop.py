"""The uncertain sampled-data loop: frequency responses for mu, exact stability for a parameter set.

**How the sampled-data loop is treated.** The runtime samples y, runs the discrete controller
K(z) (Tustin, ``dt``), applies its output one sample later (``delay_samples``) and holds it
(zero-order hold). For mu the loop is evaluated at s = j omega with these as *fixed, known*
elements in series with the controller,

    K_eff(j omega) = K(e^{j omega dt}) e^{-j omega dt delay} (1 - e^{-j omega dt}) / (j omega dt),

on omega < pi / dt: the fundamental of the sampled-data frequency response, which neglects the
aliased harmonics (the plants roll off as 1/omega^2 and faster, so at 10 kHz they are small).
Nominal stability, which mu presupposes, and every lower-bound candidate are checked *exactly*
on the sampled loop (:func:`sampled_stability`: the ZOH-discretised plant at those parameters,
the discrete controller and the delay), so a destabilising parameter set is a real one.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

import control
import numpy as np
import numpy.typing as npt
import scipy.linalg

from .uncertainty import UncertainPlant

if TYPE_CHECKING:
    from ..impedance import ImpedanceSpec

__all__ = ["controller_parts", "effective_controller", "rs_matrix", "rp_matrix", "sampled_stability", "frequency_grid"]


def controller_parts(runtime: control.StateSpace, kind: str) -> dict:
    """Split a runtime controller into reference and feedback columns.

    force: inputs (F_ref, F_l); impedance: (x_ref, x_l, F_l). Returns A, B_r, B_y, C, D_r, D_y, dt.
    """
    k = control.ss(runtime)
    nr = 1
    return {
        "A": k.A,
        "Br": k.B[:, :nr],
        "By": k.B[:, nr:],
        "C": k.C,
        "Dr": k.D[:, :nr],
        "Dy": k.D[:, nr:],
        "dt": float(k.dt),
        "kind": kind,
    }


def _kfreq(parts: dict, omega: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """K_r(e^{jwT}), K_y(e^{jwT}) times the fixed delay/hold factor: arrays (n_omega, 1, n)."""
    dt = parts["dt"]
    nk = parts["A"].shape[0]
    kr = np.empty((omega.size, 1, parts["Br"].shape[1]), complex)
    ky = np.empty((omega.size, 1, parts["By"].shape[1]), complex)
    for i, w in enumerate(omega):
        z = np.exp(1j * w * dt)
        fix = effective_factor(w, dt, parts.get("delay", 1))
        if nk:
            x = np.linalg.solve(z * np.eye(nk) - parts["A"], np.hstack([parts["Br"], parts["By"]]))
            h = parts["C"] @ x
        else:
            h = np.zeros((1, parts["Br"].shape[1] + parts["By"].shape[1]))
        h = h + np.hstack([parts["Dr"], parts["Dy"]])
        kr[i] = fix * h[:, : parts["Br"].shape[1]]
        ky[i] = fix * h[:, parts["Br"].shape[1] :]
    return kr, ky


def effective_factor(w: float, dt: float, delay_samples: int = 1) -> complex:
    """e^{-j w dt delay} (1 - e^{-j w dt}) / (j w dt): the computation delay and the hold at w rad/s."""
    x = w * dt
    hold = 1.0 if x == 0 else (1.0 - np.exp(-1j * x)) / (1j * x)
    return np.exp(-1j * x * delay_samples) * hold


def effective_controller(parts: dict, omega: npt.ArrayLike) -> tuple[np.ndarray, np.ndarray]:
    """(K_r, K_y) of :func:`_kfreq` on the grid ``omega``."""
    return _kfreq(parts, np.atleast_1d(np.asarray(omega, float)))


def frequency_grid(dt: float, n: int = 60, low: float = 0.1) -> np.ndarray:
    """Log grid from ``low`` to 0.98 of the Nyquist frequency pi/dt, rad/s."""
    return np.logspace(math.log10(low), math.log10(0.98 * math.pi / dt), n)


def _solve(
    up: UncertainPlant, parts: dict, omega: npt.ArrayLike, delay_samples: int
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    parts = dict(parts, delay=delay_samples)
    m = up.freq(omega)
    kr, ky = _kfreq(parts, np.atleast_1d(np.asarray(omega, float)))
    return m, kr, ky


def rs_matrix(up: UncertainPlant, parts: dict, omega: npt.ArrayLike, delay_samples: int = 1) -> np.ndarray:
    """N(j omega) from w_Delta to z_Delta with the loop closed: array (n_delta, n_delta, n_omega)."""
    m, _kr, ky = _solve(up, parts, omega, delay_samples)
    n = up.n_delta
    out = np.empty((n, n, m.shape[2]), complex)
    for i in range(m.shape[2]):
        mi = m[:, :, i]
        m11, m12, m21, m22 = mi[:n, :n], mi[:n, n:], mi[n:, :n], mi[n:, n:]
        loop = 1.0 - complex((ky[i] @ m22)[0, 0])
        out[:, :, i] = m11 + m12 @ ky[i] @ m21 / loop
    return out


def rp_matrix(
    up: UncertainPlant,
    parts: dict,
    omega: npt.ArrayLike,
    we: control.LTI,
    wu: control.LTI,
    w_d: float = 1.0,
    delay_samples: int = 1,
    spec: ImpedanceSpec | None = None,
) -> np.ndarray:
    """Closed loop from [w_Delta, w_1, r] to [z_Delta, W_e e, W_u u] (robust performance).

    w_1 is the input disturbance (scaled by ``w_d``), r the reference (force: F_ref in N; impedance:
    x_ref in ``spec.position_unit``), e = r - F_l (force) or r + (sigma Z F_l - x_l)/unit
    (impedance), as in the design's augmented plants. ``we``, ``wu``: transfer functions W_e, W_u.
    """
    m, kr, ky = _solve(up, parts, omega, delay_samples)
    omega = np.atleast_1d(np.asarray(omega, float))
    n = up.n_delta
    ny = m.shape[0] - n
    out = np.empty((n + 2, n + 2, omega.size), complex)
    for i, w in enumerate(omega):
        mi = m[:, :, i]
        m11, m12, m21, m22 = mi[:n, :n], mi[:n, n:], mi[n:, :n], mi[n:, n:]
        rscale = 1.0 if spec is None else spec.position_unit
        loop = 1.0 - complex((ky[i] @ m22)[0, 0])
        # u as a row over inputs [w_D (n), w_1, r]
        u = np.hstack([ky[i] @ m21, [[w_d]], kr[i] * rscale]) / loop
        u[0, n] = w_d / loop
        uc = u.copy()
        uc[0, n] -= w_d  # the controller's output (W_u weighs it, not the disturbed plant input)
        zd = np.hstack([m11, np.zeros((n, 2))]) + m12 @ u
        y = np.hstack([m21, np.zeros((ny, 2))]) + m22 @ u
        r = np.zeros((1, n + 2))
        r[0, n + 1] = 1.0
        if spec is None:
            e = r - y[0:1]
        else:
            zt = 1.0 / (spec.b_v * 1j * w + spec.k_v)
            e = r + (spec.z_sign * zt * y[1:2] - y[0:1]) / spec.position_unit
        wev = complex(np.squeeze(we(1j * w)))
        wuv = complex(np.squeeze(wu(1j * w)))
        out[:, :, i] = np.vstack([zd, wev * e, wuv * uc])
    return out


def _zoh(a: np.ndarray, b: np.ndarray, dt: float) -> tuple[np.ndarray, np.ndarray]:
    n, m = a.shape[0], b.shape[1]
    big = np.zeros((n + m, n + m))
    big[:n, :n] = a
    big[:n, n:] = b
    e = scipy.linalg.expm(big * dt)
    return e[:n, :n], e[:n, n:]


def sampled_stability(
    up: UncertainPlant, parts: dict, delta: npt.ArrayLike, delay_samples: int = 1
) -> tuple[float, float]:
    """Exact sampled-data loop at ``delta``: (spectral radius, frequency of the largest pole in rad/s).

    ZOH plant u -> y at the parameters of ``delta``, the discrete controller's feedback part, and
    ``delay_samples`` (0 or 1) samples of computation delay. Stable iff the radius is < 1.
    """
    a, b, c, d = up.closed_delta(delta)
    dt = parts["dt"]
    ad, bd = _zoh(a, b, dt)
    ak, by, ck, dy = parts["A"], parts["By"], parts["C"], parts["Dy"]
    nx, nk = ad.shape[0], ak.shape[0]
    if np.any(d):
        raise ValueError("plant with feedthrough")
    if delay_samples == 0:
        top = np.hstack([ad + bd @ dy @ c, bd @ ck])
        bot = np.hstack([by @ c, ak])
        acl = np.vstack([top, bot])
    elif delay_samples == 1:
        acl = np.zeros((nx + nk + 1, nx + nk + 1))
        acl[:nx, :nx] = ad
        acl[:nx, nx + nk :] = bd
        acl[nx : nx + nk, :nx] = by @ c
        acl[nx : nx + nk, nx : nx + nk] = ak
        acl[nx + nk :, :nx] = dy @ c
        acl[nx + nk :, nx : nx + nk] = ck
    else:
        raise ValueError("delay_samples must be 0 or 1")
    ev = np.linalg.eigvals(acl)
    i = int(np.argmax(np.abs(ev)))
    return float(np.abs(ev[i])), float(abs(np.angle(ev[i])) / dt)
