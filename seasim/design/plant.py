"""SEA plant (paper eq. 5-6) and the augmented plants of the force design (eq. 7 and ``augw``).

Eq. 6 uses the state x = [F_l, dF_l/dt] with B_1p = B_2p = [0; K_s/m_m] and C_p = [1 0]. As
printed this gives F_l/u = K_s / (m_m s^2 + b_m s + K_s), which *is* eq. 5
(1 / (m_m/K_s s^2 + b_m/K_s s + 1)): the K_s/m_m in B is exactly the scaling that turns the
nut's equation of motion (eq. 1 with x_l = 0, F_l = K_s x_m) into one for F_l. The test suite
checks that the two agree on a frequency grid.

Two augmented plants are built, with inputs ``[w, u]`` and outputs ``[z1, z2, y]``:

- :func:`paper_augmented_plant`: eq. 7 as printed, in block form so that weights of any order
  fit (Table 1's are first order, as in the paper). Exogenous inputs w = [w_1, w_2]: w_1 is the
  input disturbance (enters like u, scaled by ``Weights.w_d``; the paper has 1), w_2 enters the
  measurement: ``y = F_l + w_2`` and ``z_1 = W_e (F_l + w_2)``. The measured signal is therefore
  the error with the sign ``y - r`` when ``w_2 = -r``: a controller K_p from hinfsyn on this plant
  is used as ``u = K_p y``, i.e. ``u = -K_p (r - F_l)``. The controller acting on the usual error
  ``e = r - F_l`` is ``K_e = -K_p`` (see ``docs/design.md`` and the tests).
- :func:`augw_plant`: python-control's ``augw(G, W_e, W_u)``, whose measured signal is
  ``v = r - G u = e`` with ``u = K v``: its controller acts on ``e = r - F_l`` directly.
"""

from __future__ import annotations

import warnings
from typing import TYPE_CHECKING

import control
import numpy as np
import numpy.typing as npt

from ..params import PAPER_SEA, SEAParams
from .weights import Weights

if TYPE_CHECKING:
    from ..drive import DriveParams

__all__ = ["force_tf", "winding_force_tf", "force_frf", "sea_state_space", "paper_augmented_plant", "augw_plant"]


def force_tf(p: SEAParams = PAPER_SEA) -> control.TransferFunction:
    """Eq. 5: F_l/F_m = 1 / (m_m/K_s s^2 + b_m/K_s s + 1) for the fixed load (x_l = 0)."""
    p.validate()
    return control.tf([1.0], [p.m_m / p.k_s, p.b_m / p.k_s, 1.0])


def winding_force_tf(p: SEAParams, drive: DriveParams) -> control.TransferFunction:
    """Eq. 5 with the motor winding's inductance: F_l over the voltage-mode command F_m.

    In voltage mode the plant's ``b_m`` holds the electrical damping ``b_el`` (the back-EMF through
    R). With the winding's ``L di/dt = u - R i - k_e v / c`` the force at the nut lags the command
    and the back-EMF by ``tau = L / R``:
    ``F_l / F_m = K_s / ((m_m s^2 + (b_m - b_el) s + K_s)(tau s + 1) + b_el s)``, which is
    :func:`force_tf` for ``L = 0``.

    Parameters
    ----------
    p : SEAParams
        The SEA (fixed load).
    drive : seasim.drive.DriveParams
        Its drive in voltage mode (``inductance_H``, ``resistance_ohm``, ``b_electrical``).
    """
    p.validate()
    tau = drive.inductance_H / drive.resistance_ohm
    b_el = drive.b_electrical
    den = np.polyadd(np.polymul([p.m_m, p.b_m - b_el, p.k_s], [tau, 1.0]), [b_el, 0.0])
    return control.tf([p.k_s], den)


def force_frf(p: SEAParams, w: npt.ArrayLike) -> np.ndarray:
    """Eq. 5 (:func:`force_tf`) at s = j w, ``w`` in rad/s: the complex F_l/F_m, one per frequency."""
    w = np.asarray(w, float)
    return np.atleast_1d(np.squeeze(force_tf(p)(1j * w)))


def sea_state_space(p: SEAParams = PAPER_SEA) -> control.StateSpace:
    """Eq. 6 as printed: state [F_l, dF_l/dt], inputs [u, w], output y = F_l.

    ``A_p = [[0, 1], [-K_s/m_m, -b_m/m_m]]``, ``B_1p = B_2p = [0; K_s/m_m]``, ``C_p = [1 0]``.
    """
    p.validate()
    a = np.array([[0.0, 1.0], [-p.k_s / p.m_m, -p.b_m / p.m_m]])
    b = np.array([[0.0], [p.k_s / p.m_m]])
    return control.ss(
        a, np.hstack([b, b]), [[1.0, 0.0]], [[0.0, 0.0]], inputs=["u", "w"], outputs=["F_l"], states=["F_l", "dF_l"]
    )


def paper_augmented_plant(p: SEAParams, weights: Weights) -> control.StateSpace:
    """Eq. 7 of the paper: inputs ``[w_1, w_2, u]``, outputs ``[z_1, z_2, y]``.

    With first-order weights the matrices are exactly those printed in section 3::

        A  = [[A_p, 0, 0], [0, A_Wu, 0], [B_We C_p, 0, A_We]]
        B1 = [[w_d B_p, 0], [0, 0], [0, B_We]],   B2 = [[B_p], [B_Wu], [0]]
        C1 = [[D_We C_p, 0, C_We], [0, C_Wu, 0]], C2 = [C_p, 0, 0]
        D11 = [[0, D_We], [0, 0]], D12 = [[0], [D_Wu]], D21 = [0, 1], D22 = 0

    (state order [F_l, dF_l, x_Wu, x_We]); higher-order weights give the same blocks.
    """
    weights.validate()
    sea = sea_state_space(p)
    ap, bp, cp = sea.A, sea.B[:, :1], sea.C
    we, wu = control.ss(weights.we()), control.ss(weights.wu())
    n_p, n_u, n_e = ap.shape[0], wu.nstates, we.nstates
    n = n_p + n_u + n_e
    sp, su, se = slice(0, n_p), slice(n_p, n_p + n_u), slice(n_p + n_u, n)
    a = np.zeros((n, n))
    a[sp, sp] = ap
    a[su, su] = wu.A
    a[se, se] = we.A
    a[se, sp] = we.B @ cp
    b1 = np.zeros((n, 2))
    b1[sp, 0:1] = weights.w_d * bp
    b1[se, 1:2] = we.B
    b2 = np.zeros((n, 1))
    b2[sp] = bp
    b2[su] = wu.B
    c1 = np.zeros((2, n))
    c1[0:1, sp] = we.D @ cp
    c1[0:1, se] = we.C
    c1[1:2, su] = wu.C
    c2 = np.zeros((1, n))
    c2[:, sp] = cp
    d11 = np.array([[0.0, we.D[0, 0]], [0.0, 0.0]])
    d12 = np.array([[0.0], [wu.D[0, 0]]])
    d21 = np.array([[0.0, 1.0]])
    d22 = np.zeros((1, 1))
    return control.ss(
        a,
        np.hstack([b1, b2]),
        np.vstack([c1, c2]),
        np.block([[d11, d12], [d21, d22]]),
        inputs=["w1", "w2", "u"],
        outputs=["z1", "z2", "y"],
    )


def augw_plant(p: SEAParams, weights: Weights) -> control.StateSpace:
    """python-control's ``augw(G, W_e, W_u)``: inputs ``[r, u]``, outputs ``[z_1, z_2, e]``.

    ``z_1 = W_e (r - G u)``, ``z_2 = W_u u``, ``e = r - G u`` (no input-disturbance channel).
    """
    weights.validate()
    with warnings.catch_warnings():  # python-control 0.10's augw still uses its own deprecated connect()
        warnings.simplefilter("ignore", FutureWarning)
        return control.augw(control.ss(force_tf(p)), weights.we(), weights.wu())
