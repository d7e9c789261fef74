"""Drive-conditioned anti-windup: the force laws' states see the command the drive realised.

A force law protects its state against saturation at its own limit (the PID's back-calculation at
+-F_max, the H-infinity law's Hanus self-conditioning at +-F_max). Behind a motor drive
(:class:`~seasim.controllers.drive.DriveController`) the force the motor can make at a sample is
narrower: the current limit, and the supply voltage against the back-EMF at the present nut speed
(the force-speed line). Conditioned on +-F_max only, the law then winds up whenever the drive,
not F_max, limits the command. :class:`DriveConditioning` closes that gap: in every sample in
which the drive changed the command from ``u`` (the law's output) to ``u_d`` (what the drive
delivers), it corrects the law's next state as if the law had been conditioned on ``u_d``:

- Hanus law ``u = c x + d e``, ``x+ = A x + b (u_s - c x) / d`` with ``u_s`` its own clip: the
  state conditioned on ``u_d`` instead is ``x+ + (b / d) (u_d - u_s)``;
- PID with back-calculation ``I+ += (dt / t_t) (clip(u) - u)``: the integrator conditioned on
  ``u_d`` is ``I+ + (dt / t_t) (u_d - clip(u))``.

So per SEA ``delta = u_d - clip(u, +-a)`` (``a``: the law's own limit) and ``X += g delta`` on the
states ``X`` the law conditions, with the gains ``g`` (``b / d`` or ``dt / t_t``). Where the drive
did not limit, ``delta`` is zero and nothing changes; without a drive nothing here runs, so the rig
(bench) results are untouched.

The laws are the wrapped controller's :meth:`~seasim.runtime.Controller.conditioned_laws` (a wrapper
such as the safety layer or the exo cascade forwards to ``inner``, a grouped controller maps its
parts' rows to the SEAs): a :class:`~seasim.controllers.pid.PIDController`, or a Hanus-conditioned
error law with its states ``x`` (n, nx), the gains ``b`` (nx,) and ``d`` (the error feedthrough) and its
limit ``f_max`` (n,) (:class:`seasim.exo.control.loops.ConditionedForceLoop`). Laws without anti-windup (a plain linear
law, an impedance law) are left alone. It assumes the command reaching the drive is the law's
output (the exo cascade and the untripped safety layer pass it unchanged).
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike

from ..runtime import ConditionedLaw, Controller

__all__ = ["DriveConditioning", "conditioned_laws"]


def conditioned_laws(ctrl: Controller, idx: ArrayLike) -> list[ConditionedLaw]:
    """``[(X, g, sea_idx, a)]`` of the anti-windup laws inside ``ctrl`` serving the SEAs ``idx``.

    ``X`` (rows, m) is a view of the states the law conditions, ``g`` (m,) their gains per newton of
    command change, ``sea_idx`` (rows,) the SEA of each row, ``a`` (rows,) the law's own limit, N
    (:meth:`seasim.runtime.Controller.conditioned_laws`: a wrapper forwards to its inner controller, a
    grouped controller maps its parts' rows to the SEAs).
    """
    return ctrl.conditioned_laws(np.asarray(idx, np.intp))


class DriveConditioning:
    """The anti-windup laws inside ``inner`` (for ``n`` SEAs), corrected to the drive's command.

    Attributes
    ----------
    laws : list
        :func:`conditioned_laws` of ``inner``.
    a : numpy.ndarray
        (n,) the law's own command limit per SEA, N (inf where no law conditions).
    covered : numpy.ndarray
        (n,) bool: a law conditions this SEA.
    """

    def __init__(self, inner: Controller, n: int) -> None:
        self.n = n
        self.laws = conditioned_laws(inner, np.arange(n))
        self.a = np.full(n, np.inf)
        self.covered = np.zeros(n, bool)
        self.m_max = max([X.shape[1] for X, *_ in self.laws], default=0)
        self.m = np.zeros(n, np.int64)  # states conditioned per SEA
        self.g = np.zeros((n, max(self.m_max, 1)))  # their gains
        for X, g, sea, a in self.laws:
            self.a[sea] = a
            self.covered[sea] = True
            self.m[sea] = X.shape[1]
            self.g[sea, : X.shape[1]] = g
        self._neg_a = -self.a
        self.delta = np.zeros(n)

    def __bool__(self) -> bool:
        return bool(self.laws)

    def apply(self, cmd: np.ndarray, delivered: np.ndarray) -> None:
        """The law asked for ``cmd`` (n,), the drive delivers ``delivered`` (n,): correct the states."""
        d = self.delta
        np.maximum(cmd, self._neg_a, out=d)
        np.minimum(d, self.a, out=d)
        np.subtract(delivered, d, out=d)
        for X, g, sea, _ in self.laws:
            X += g[None, :] * d[sea][:, None]

    def addresses(self) -> np.ndarray:
        """(n,) int64: the address of each SEA's first conditioned state (0: none), for the native drive."""
        out = np.zeros(self.n, np.int64)
        for X, _, sea, _ in self.laws:
            if X.shape[1] > 1 and X.strides[1] != X.itemsize:
                raise ValueError("conditioned states of one SEA must be contiguous")
            base = X.__array_interface__["data"][0]
            for r, j in enumerate(sea):
                out[j] = base + r * X.strides[0]
        return out
