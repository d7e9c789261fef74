"""Discrete LTI controllers in the runtime's vectorised, fusable form."""

from __future__ import annotations

import control
import numpy as np
from scipy.linalg import block_diag

from ..errors import check
from .protocol import ControllerBase, LinearCore

__all__ = ["LinearCore", "LinearController"]


class LinearController(ControllerBase):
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

    kind = "linear"
    v: np.ndarray

    def __init__(self, ss: control.StateSpace, inputs: tuple[str, ...], n: int = 1) -> None:
        check(
            ss.dt not in (None, 0) and ss.dt is not True,
            "controller.dt",
            ss.dt,
            "a discrete controller with a sample time in seconds",
        )
        check(ss.ninputs == len(inputs), "controller.inputs", inputs, f"{ss.ninputs} names, one per controller input")
        check(ss.noutputs == 1, "controller.outputs", ss.noutputs, "exactly 1 (the motor force)")
        self.inputs, self.n, self.dt = tuple(inputs), n, float(ss.dt)
        A, B, C, D = (np.asarray(x, float) for x in (ss.A, ss.B, ss.C, ss.D))
        self.nx, ni = A.shape[0], len(inputs)
        # z = [x (n*nx); v (n*ni), SEA-major] -> w = [x' (n*nx); u (n)]
        top = np.hstack(
            [
                block_diag(*[A] * n) if self.nx else np.zeros((0, 0)),
                block_diag(*[B] * n) if self.nx else np.zeros((0, n * ni)),
            ]
        )
        bottom = np.hstack([block_diag(*[C] * n) if self.nx else np.zeros((n, 0)), block_diag(*[D] * n)])
        self.M = np.ascontiguousarray(np.vstack([top, bottom]))
        self.z = np.zeros(n * (self.nx + ni))
        self.w = np.zeros(n * self.nx + n)
        self.x = self.z[: n * self.nx]
        self._w_x, self._w_u = self.w[: n * self.nx], self.w[n * self.nx :]
        self.v = self.z[n * self.nx :].reshape(n, ni)  # the runtime writes its inputs here
        self.ss = ss

    @property
    def n_states(self) -> int:
        """States per SEA."""
        return self.nx

    def reset(self) -> None:
        """Zero the states (and the inputs)."""
        self.z[:] = 0.0

    def update(self, v: np.ndarray, out: np.ndarray) -> None:
        """One sample: inputs ``v`` (n, n_inputs) -> command ``out`` (n,)."""
        if v is not self.v:
            self.v[:] = v
        np.dot(self.M, self.z, out=self.w)
        self.x[:] = self._w_x
        out[:] = self._w_u

    def state_vector(self, out: np.ndarray) -> None:
        """Write the states (n, nx) into ``out``."""
        out[:] = self.x.reshape(self.n, self.nx)

    def linear_core(self) -> LinearCore | None:
        """The update as a :class:`LinearCore` (None for a subclass that redefines ``update``)."""
        if type(self).update is not LinearController.update:
            return None
        return LinearCore(self.M, self.x)
