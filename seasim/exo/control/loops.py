"""The exo's per-SEA loops: one design per distinct SEA, all six updated in one vectorised step.

- :func:`force_loops`: the inner force loop of every SEA, inputs ``(F_ref, F_l)``: the paper's
  PID or the H-infinity design of :func:`seasim.controllers.force_law` *for that SEA's*
  :class:`~seasim.params.SEAParams` (SEAs with equal parameters share one design);
- :func:`impedance_loops`: the paper's H-infinity impedance controller per SEA, inputs
  ``(x_ref, x_l, F_l)`` (:func:`seasim.controllers.impedance_law`, designed for that SEA's
  parameters and the bench's free load);
- :class:`ConditionedForceLoop`: an H-infinity force law with Hanus self-conditioning
  (anti-windup): when the command saturates at +-F_max, the controller's state is updated with
  the error that would have produced the saturated command, so the near-integral mode does not
  wind up. Without saturation it is exactly the designed law.
- :class:`GroupedController`: several runtime controllers, each for a subset of the SEAs, behind
  the runtime's single ``update(v, out)`` (only built when the SEAs differ).
"""

from __future__ import annotations

import numpy as np

from ...controllers.registry import KINDS
from ...design.laws import force_law, impedance_law
from ...design.weights import WEIGHT_SETS
from ...errors import check
from ...runtime import ConditionedLaw, ControllerBase, LinearController

__all__ = [
    "INNER_KINDS",
    "WEIGHTS",
    "force_loops",
    "impedance_loops",
    "ConditionedForceLoop",
    "GroupedController",
    "sea_groups",
]

INNER_KINDS = KINDS
"""The inner force loops: the registry of controller kinds (:data:`seasim.controllers.registry.KINDS`)."""
WEIGHTS = tuple(w for w in WEIGHT_SETS if w != "robust")
"""The H-infinity weight sets of the exo's loops: :data:`seasim.design.weights.WEIGHT_SETS` without the
multi-model ``robust`` design."""


def sea_groups(exo) -> list:
    """``[(SEAParams, indices)]``: the SEAs of ``exo`` grouped by equal parameters, in first-seen order."""
    groups: dict = {}
    for i, m in enumerate(exo.mounts):
        groups.setdefault(m.params, []).append(i)
    return [(p, np.array(idx, dtype=np.intp)) for p, idx in groups.items()]


class ConditionedForceLoop(ControllerBase):
    """An error-driven discrete force law ``u = K(F_ref - F_l)`` with anti-windup, for ``n`` SEAs.

    Hanus self-conditioning: with the law x+ = A x + b e, u = c x + d e (d != 0),

        u = c x + d e,   u_s = clip(u, -F_max, F_max),   x+ = A x + b (u_s - c x) / d,

    i.e. the state advances with the error that would have given the applied command u_s. Below
    the limits it is the designed law; the conditioned dynamics A - b c / d (the controller's
    zeros) must be stable, which is checked.

    Parameters
    ----------
    ss : control.StateSpace
        Discrete law with inputs ``(F_ref, F_l)`` acting on the error only (B[:, 1] = -B[:, 0]).
    n : int
        Number of SEAs.
    f_max : float or array (n,)
        Command limit, N.
    """

    kind = "conditioned"
    inputs = ("F_ref", "F_l")

    def __init__(self, ss, n: int, f_max):
        A, B, C, D = (np.asarray(x, float) for x in (ss.A, ss.B, ss.C, ss.D))
        check(
            B.shape[1] == 2 and np.allclose(B[:, 1], -B[:, 0]) and np.isclose(D[0, 1], -D[0, 0]) and abs(D[0, 0]) > 0,
            "anti-windup",
            "on",
            "off (the law is not an error-driven one with feedthrough)",
        )
        self.A_T, self.b, self.c, self.d = A.T.copy(), B[:, 0].copy(), C[0].copy(), float(D[0, 0])
        zeros = np.linalg.eigvals(A - np.outer(self.b, self.c) / self.d) if len(A) else np.zeros(0)
        check(
            bool(np.all(np.abs(zeros) < 1.0)),
            "anti-windup",
            "on",
            f"off (the controller's zeros {np.round(np.abs(zeros), 4).tolist()} are not all stable)",
        )
        self.n, self.nx, self.dt = n, A.shape[0], float(ss.dt)
        self.f_max = np.broadcast_to(np.asarray(f_max, float), (n,)).copy()
        self._neg_f_max = -self.f_max
        self.v = np.zeros((n, 2))
        self._v0, self._v1 = self.v[:, 0], self.v[:, 1]
        # z = [x | e_applied] (n, nx + 1): x+ = z @ [A^T; b^T], c x = z @ [c; 0]
        nx = self.nx
        self.z = np.zeros((n, nx + 1))
        self.x = self.z[:, :nx]
        self._e_app = self.z[:, nx]
        self._M = np.ascontiguousarray(np.vstack([self.A_T, self.b[None, :]]))
        self._c_ext = np.append(self.c, 0.0)
        self._x2 = np.zeros((n, nx))
        self._e, self._cx, self._u = np.zeros(n), np.zeros(n), np.zeros(n)
        self.ss = ss

    @property
    def n_states(self) -> int:
        return self.nx

    def reset(self) -> None:
        self.z.fill(0.0)

    def update(self, v: np.ndarray, out: np.ndarray) -> None:
        """One sample: ``v`` (n, 2) = (F_ref, F_l) -> the saturated command ``out`` (n,)."""
        e, cx, u = self._e, self._cx, self._u
        if v is self.v:
            np.subtract(self._v0, self._v1, out=e)
        else:
            np.subtract(v[:, 0], v[:, 1], out=e)
        np.dot(self.z, self._c_ext, out=cx)
        np.multiply(e, self.d, out=u)
        u += cx
        np.minimum(u, self.f_max, out=u)
        np.maximum(u, self._neg_f_max, out=u)
        np.subtract(u, cx, out=self._e_app)  # the error that gives the applied command
        self._e_app /= self.d
        np.dot(self.z, self._M, out=self._x2)
        np.copyto(self.x, self._x2)
        np.copyto(out, u)

    def state_vector(self, out: np.ndarray) -> None:
        """Write the states (n, nx) into ``out``."""
        out[:] = self.x

    def conditioned_laws(self, idx: np.ndarray) -> list[ConditionedLaw]:
        """The Hanus conditioning: states ``x``, gains ``b / d``, limit ``f_max`` (for a drive to condition)."""
        return [(self.x, self.b / self.d, idx, self.f_max)]


class GroupedController(ControllerBase):
    """Runtime controllers for subsets of the ``n`` SEAs behind one ``update(v, out)``.

    Parameters
    ----------
    parts : sequence of (controller, indices)
        Each controller (``inputs``, ``v``, ``update``, ``reset``, ``n_states``, ``state_vector``)
        serves the SEAs ``indices``; together the indices cover 0..n-1 once.
    n : int
        Number of SEAs.
    """

    kind = "grouped"

    def __init__(self, parts, n: int):
        parts = [(c, np.asarray(idx, dtype=np.intp)) for c, idx in parts]
        allidx = np.sort(np.concatenate([idx for _, idx in parts]))
        check(np.array_equal(allidx, np.arange(n)), "controller groups", allidx.tolist(), f"each of 0..{n - 1} once")
        self.inputs = tuple(parts[0][0].inputs)
        check(
            all(tuple(c.inputs) == self.inputs for c, _ in parts),
            "controller inputs",
            [c.inputs for c, _ in parts],
            "the same inputs for every group",
        )
        self.n, self.dt = n, parts[0][0].dt
        self.parts = [(c, idx, np.zeros(len(idx)), np.zeros((len(idx), max(c.n_states, 1)))) for c, idx in parts]
        self.v = np.zeros((n, len(self.inputs)))
        self._nx = max(c.n_states for c, _ in parts)

    @property
    def n_states(self) -> int:
        return self._nx

    def reset(self) -> None:
        for c, *_ in self.parts:
            c.reset()

    def update(self, v: np.ndarray, out: np.ndarray) -> None:
        """One sample for all SEAs: each group reads its rows of ``v`` and writes its entries of ``out``."""
        for c, idx, o, _ in self.parts:
            np.take(v, idx, axis=0, out=c.v)
            c.update(c.v, o)
            np.put(out, idx, o)

    def conditioned_laws(self, idx: np.ndarray) -> list[ConditionedLaw]:
        """The laws of every part, each part's rows mapped to its SEAs."""
        out: list[ConditionedLaw] = []
        for c, part_idx, _, _ in self.parts:
            out += c.conditioned_laws(idx[np.asarray(part_idx, np.intp)])
        return out

    def state_vector(self, out: np.ndarray) -> None:
        out.fill(0.0)
        for c, idx, _, xs in self.parts:
            if c.n_states:
                c.state_vector(xs[:, : c.n_states])
                for j, i in enumerate(idx):
                    out[i, : c.n_states] = xs[j, : c.n_states]


def _combine(parts, n: int):
    return parts[0][0] if len(parts) == 1 else GroupedController(parts, n)


def force_loops(exo, kind: str = "hinf", weights: str = "tuned", rate_hz: float = 10000.0, anti_windup: bool = True):
    """The inner force loops of the SEAs of ``exo``: ``(controller, labels)``.

    One design per distinct :class:`~seasim.params.SEAParams` (the H-infinity design is for that
    SEA's plant; the PID uses the paper's gains whatever the SEA). ``anti_windup`` conditions the
    H-infinity law on the saturated command (:class:`ConditionedForceLoop`); the PID always has
    its own anti-windup.
    """
    check(kind in INNER_KINDS, "--inner", kind, "one of " + ", ".join(INNER_KINDS))
    n = len(exo.mounts)
    parts, labels = [], []
    for p, idx in sea_groups(exo):
        law = force_law(kind, weights if kind == "hinf" else None, rate_hz, p)
        f_max = np.full(len(idx), p.f_max)
        if kind == "hinf" and anti_windup:
            ctrl = ConditionedForceLoop(law.ss, len(idx), f_max)
        else:
            ctrl = law.runtime(len(idx), f_max)
        parts.append((ctrl, idx))
        labels.append(law.label + (" + anti-windup" if kind == "hinf" and anti_windup else ""))
    return _combine(parts, n), labels


def impedance_loops(exo, weights: str = "tuned", rate_hz: float = 2000.0):
    """The paper's H-infinity impedance controllers of the SEAs of ``exo``: ``(controller, laws)``.

    One :func:`~seasim.controllers.impedance_law` design per distinct SEA; ``laws`` lists the
    :class:`~seasim.controllers.ImpedanceLaw` of each SEA (for Z's K_v, B_v and sign).
    """
    n = len(exo.mounts)
    parts, laws = [], [None] * n
    for p, idx in sea_groups(exo):
        law = impedance_law("hinf", weights, rate_hz, p)
        parts.append((LinearController(law.ss, ("x_ref", "x_l", "F_l"), len(idx)), idx))
        for i in idx:
            laws[i] = law
    return _combine(parts, n), laws
