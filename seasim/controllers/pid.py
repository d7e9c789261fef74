"""The paper's PID baseline as a discrete force controller.

Section 5 of the paper designs a PID for the nominal model by Ziegler-Nichols' first
method: K_p = 21.6, K_v = 0.1 (the derivative gain) and K_i = 1000. The paper does not
say how the derivative is filtered or how the integrator is protected; seasim uses

- a first-order derivative filter of time constant ``tau_d`` (default 0.5 ms: its pole at
  2000 rad/s sits a decade above the PD corner K_p/K_v = 216 rad/s);
- backward-Euler integration and differentiation at the control period ``dt``;
- back-calculation anti-windup with tracking time ``t_t`` (default sqrt(T_i T_d) = 10 ms);
- the error e = F_ref - F_l for all three terms (the paper's standard PID).

Unsaturated, the discrete law is linear and equals :func:`pid_discrete`, which the
design analysis and the LTI predictions use; :class:`PIDController` is the same law
vectorised across SEAs for the runtime, with the anti-windup.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import control
import numpy as np
from numpy.typing import ArrayLike

from ..errors import check
from ..runtime import ConditionedLaw, ControllerBase, LinearCore

__all__ = ["PIDGains", "PAPER_PID", "pid_discrete", "pid_runtime_ss", "PIDController"]


@dataclass(frozen=True)
class PIDGains:
    """PID gains on the force error e = F_ref - F_l (output: motor force F_m in N)."""

    kp: float = 21.6
    """Proportional gain, N/N. Paper section 5 (Ziegler-Nichols): 21.6."""

    ki: float = 1000.0
    """Integral gain, N/(N s). Paper section 5: 1000."""

    kd: float = 0.1
    """Derivative gain, N s/N. Paper section 5 ("K_v"): 0.1."""

    tau_d: float = 5e-4
    """Derivative filter time constant, s. Not in the paper (seasim's choice, see module doc)."""

    t_t: float = 0.01
    """Anti-windup tracking time constant, s. Not in the paper: sqrt(T_i T_d) with T_i = kp/ki, T_d = kd/kp."""

    def validate(self) -> "PIDGains":
        """Check every gain (finite, >= 0, time constants > 0); returns self."""
        values = {"kp": self.kp, "ki": self.ki, "kd": self.kd, "tau_d": self.tau_d, "t_t": self.t_t}
        for name, value in values.items():
            check(
                isinstance(value, (int, float)) and math.isfinite(value), f"PIDGains.{name}", value, "a finite number"
            )
        for name in ("kp", "ki", "kd"):
            check(values[name] >= 0, f"PIDGains.{name}", values[name], "a number >= 0")
        check(self.tau_d > 0, "PIDGains.tau_d", self.tau_d, "a time constant > 0 s")
        check(self.t_t > 0, "PIDGains.t_t", self.t_t, "a time constant > 0 s")
        return self


PAPER_PID = PIDGains().validate()


def _coefficients(g: PIDGains, dt: float) -> tuple[float, float]:
    a = g.tau_d / (g.tau_d + dt)  # derivative filter pole (backward Euler)
    gd = g.kd / (g.tau_d + dt)  # derivative gain per unit error change
    return a, gd


def pid_discrete(gains: PIDGains = PAPER_PID, dt: float = 5e-4) -> control.StateSpace:
    """The runtime's unsaturated PID law as a discrete state space from e_k to F_m,k.

    States ``[I_{k-1}, D_{k-1}, e_{k-1}]``; backward Euler for the integral and the filtered
    derivative, so ``F_m,k = kp e_k + I_k + D_k`` depends on the current error (a direct feedthrough,
    as in the runtime, which then applies its computation delay).
    """
    g = gains.validate()
    check(dt > 0, "dt", dt, "a sample time > 0 s")
    a, gd = _coefficients(g, dt)
    A = np.array([[1.0, 0.0, 0.0], [0.0, a, -gd], [0.0, 0.0, 0.0]])
    B = np.array([[g.ki * dt], [gd], [1.0]])
    C = np.array([[1.0, a, -gd]])
    D = np.array([[g.kp + g.ki * dt + gd]])
    return control.ss(A, B, C, D, dt)


def pid_runtime_ss(gains: PIDGains = PAPER_PID, dt: float = 5e-4) -> control.StateSpace:
    """:func:`pid_discrete` with the runtime's inputs ``(F_ref, F_l)`` (e = F_ref - F_l)."""
    K = pid_discrete(gains, dt)
    return control.ss(K.A, np.hstack([K.B, -K.B]), K.C, np.hstack([K.D, -K.D]), dt)


class PIDController(ControllerBase):
    """The PID of :func:`pid_discrete` for ``n`` SEAs at once, with back-calculation anti-windup.

    Inputs per SEA: ``(F_ref, F_l)``; output: the motor force command F_m [N]. ``u_max`` is the
    motor force limit used for the anti-windup (the actuator saturates at the same value).

    The unsaturated law of all SEAs is one block-diagonal matrix-vector product on
    ``z = [x; v]`` (states ``(I, D, e_prev)`` of each SEA, then the inputs), as in
    :class:`~seasim.runtime.LinearController`; the anti-windup correction of the integrators
    runs only in samples where some command exceeds its limit (it is exactly zero otherwise).
    """

    kind = "pid"
    inputs = ("F_ref", "F_l")
    v: np.ndarray

    def __init__(self, n: int, dt: float, u_max: ArrayLike, gains: PIDGains = PAPER_PID) -> None:
        g = gains.validate()
        self.n, self.dt, self.gains = n, dt, g
        self.a, self.gd = _coefficients(g, dt)
        self.ki_dt = g.ki * dt
        self.aw = dt / g.t_t
        self.u_max = np.broadcast_to(np.asarray(u_max, float), (n,)).copy()
        self._u_max_min = float(self.u_max.min())
        K = pid_runtime_ss(g, dt)
        A, B, C, D = (np.asarray(x, float) for x in (K.A, K.B, K.C, K.D))
        eye = np.eye(n)
        # z = [x (n*3, SEA-major); v (n*2, SEA-major)] -> w = [x' (n*3); u (n)]
        self.M = np.ascontiguousarray(
            np.block([[np.kron(eye, A), np.kron(eye, B)], [np.kron(eye, C), np.kron(eye, D)]])
        )
        self.z = np.zeros(5 * n)
        self._w = np.zeros(4 * n)
        self.x = self.z[: 3 * n]
        self.v = self.z[3 * n :].reshape(n, 2)  # the runtime writes its inputs here
        self.integral = self.x[0::3]  # views of the state
        self.deriv = self.x[1::3]
        self.e_prev = self.x[2::3]
        self._sat = np.zeros(n)
        self._w_x, self._w_u = self._w[: 3 * n], self._w[3 * n :]

    @property
    def n_states(self) -> int:
        """States per SEA: (I, D, e_prev)."""
        return 3

    def reset(self) -> None:
        """Zero the states."""
        self.x[:] = 0.0

    def update(self, v: np.ndarray, out: np.ndarray) -> None:
        """One sample: ``v`` is (n, 2) = (F_ref, F_l); writes the command into ``out`` (n,)."""
        if v is not self.v:
            self.v[:] = v
        np.dot(self.M, self.z, out=self._w)
        u = self._w_u
        self.x[:] = self._w_x
        out[:] = u
        us = u.tolist()
        if max(us) > self._u_max_min or min(us) < -self._u_max_min:
            sat = self._sat  # back-calculation: zero where unsaturated
            np.maximum(u, -self.u_max, out=sat)
            np.minimum(sat, self.u_max, out=sat)
            np.subtract(sat, u, out=sat)
            sat *= self.aw
            self.integral += sat

    def state_vector(self, out: np.ndarray) -> None:
        """Write the states (n, 3) = (I, D, e_prev) into ``out``."""
        out[:] = self.x.reshape(self.n, 3)

    def linear_core(self) -> LinearCore | None:
        """The update as a :class:`seasim.runtime.LinearCore` that the control loop fuses with its
        own (None for a subclass that redefines ``update``)."""
        if type(self).update is not PIDController.update:
            return None
        return LinearCore(
            self.M,
            self.x,
            self._u_max_min,
            self._anti_windup,
            {"offset": 0, "stride": 3, "gain": self.aw, "u_max": self.u_max},
        )

    def conditioned_laws(self, idx: np.ndarray) -> list[ConditionedLaw]:
        """The back-calculation on the integrators (gain dt / t_t, limit u_max), for a drive to condition
        (none for a subclass, which may change the law)."""
        if type(self) is not PIDController:
            return []
        return [(self.x.reshape(self.n, 3)[:, :1], np.array([self.aw], float), idx, self.u_max)]

    def _anti_windup(self, x_next: np.ndarray, u: np.ndarray) -> None:
        """Back-calculation on the next state's integrators (zero where |u| <= u_max)."""
        sat = self._sat
        np.maximum(u, -self.u_max, out=sat)
        np.minimum(sat, self.u_max, out=sat)
        np.subtract(sat, u, out=sat)
        sat *= self.aw
        x_next[0::3] += sat
