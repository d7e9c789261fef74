"""A walking reference planned on the ZMP: footholds and timing from the CPG, the pelvis from the ZMP.

1. :func:`~.steps.step_schedule`: the CPG's stance/swing timing and the footholds;
2. the feet: a stance foot stays flat at its foothold; a swing foot moves level from one
   foothold to the next (minimum-jerk in x; in z a ``clearance`` lift ``0.5 (1 - cos 2 pi s)`` to mid-swing
   and ``sin(pi s)`` down, so that it touches down at the planned instant with a small vertical speed),
   tilting toe-up where a level foot would take the ankle within 0.05 rad of its dorsiflexion limit;
3. the desired ZMP: a point ``zmp_offset`` ahead of the stance ankle in single support, moving
   linearly from one foot to the other in double support;
4. the pelvis (constant height, upright): the cart-table model x_zmp = x_c - a x_c'' with
   a = z_c / (g (1 - f)) (the BWS force f W at the pelvis lightens the table), solved for the
   centre of mass x_c over the whole walk as one least-squares problem (at rest at both ends),
   then corrected: the ZMP of the full model along the reference (:mod:`.zmp`) is computed, its
   error against the desired ZMP is fed back through the same cart-table solve, a few times;
5. the joints by inverse kinematics (:mod:`.ik`), and a model-based feed-forward torque: the
   weight of everything distal of each joint (as :func:`seasim.exo.control.feedforward.gravity_torque`) plus
   the torque that gives it its planned angular momentum change, minus the moment about the
   joint of the planned ground reaction force acting at the planned ZMP (in double support
   shared between the feet in proportion to where the ZMP lies between them).

The reference is computed at ``plan_dt`` and interpolated to the control rate.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy import sparse
from scipy.interpolate import CubicSpline
from scipy.sparse.linalg import spsolve

from ...errors import check
from ...model.names import GAIT_ROLES
from ..model.poses import pose_qpos
from .ik import leg_geometry, leg_ik
from .steps import GaitParams, step_schedule
from .zmp import PlannedDynamics, planned_dynamics

__all__ = ["WalkPlan", "plan_walk", "cart_table_solve"]

ANKLE_MARGIN = 0.05
"""A swing foot's ankle reference stays this far (rad) inside the dorsiflexion limit (the foot tilts toe-up)."""


@dataclass
class WalkPlan:
    """The planned walk: on the planning grid (``t``) and at the control rate (``q_ref`` ...)."""

    gait: GaitParams
    swings: list
    """The planned steps (:class:`~.steps.Swing`)."""
    duration: float
    """Planned duration, s."""
    t: np.ndarray
    """Planning grid, s."""
    zmp_desired: np.ndarray
    """Desired ZMP x (step 3), m."""
    dyn: PlannedDynamics
    """The full model's dynamics along the final reference (its ``zmp_x`` is the planned ZMP)."""
    support: np.ndarray
    """(n, 2) support interval [heel, toe] of the planned stance feet, m."""
    stance: np.ndarray
    """(n, 2) bool: left / right foot planned on the floor."""
    feet: np.ndarray
    """(n, 2, 2) planned ankle (x, z) of the left and right foot, m."""
    pelvis: np.ndarray
    """(n, 3) planned pelvis_x, pelvis_z, pelvis_pitch."""
    qpos: np.ndarray
    """(n, nq) planned model state."""
    rate_hz: float
    """Control rate of the tables below, Hz."""
    q_ref: np.ndarray
    """(n_ctrl, 6) joint reference in the SEA order, rad."""
    qd_ref: np.ndarray
    """(n_ctrl, 6) its rate, rad/s."""
    tau_ff: np.ndarray
    """(n_ctrl, 6) feed-forward joint torque, N m."""
    iterations: list
    """Max |planned ZMP - desired ZMP| after each correction, m."""


def _lift(u):
    """Swing lift / clearance: 0.5 (1 - cos 2 pi u) up to mid-swing, then sin(pi u): the foot leaves the
    floor gently and comes down at pi clearance / T_swing, so that it lands at the planned instant."""
    u = np.asarray(u, float)
    return np.where(u < 0.5, 0.5 * (1 - np.cos(2 * np.pi * u)), np.sin(np.pi * u))


def _min_jerk(s):
    s = np.clip(s, 0.0, 1.0)
    return s**3 * (10 - 15 * s + 6 * s * s)


def cart_table_solve(p, dt: float, a: float, x_start: float, x_end: float, smooth: float = 1e-6) -> np.ndarray:
    """x (n,) with x - a x'' = p in the least-squares sense, at rest at ``x_start`` / ``x_end``.

    ``x''`` is the central second difference; ``smooth`` weights the third difference (jerk,
    scaled by dt^1.5). One sparse least-squares problem (normal equations) over the whole walk.
    """
    p = np.asarray(p, float)
    n = len(p)
    eye = sparse.identity(n, format="csr")
    D2 = sparse.diags([1.0, -2.0, 1.0], [0, 1, 2], shape=(n - 2, n)) / dt**2
    A_zmp = eye[1:-1] - a * D2
    D3 = sparse.diags([-1.0, 3.0, -3.0, 1.0], [0, 1, 2, 3], shape=(n - 3, n)) * (np.sqrt(smooth) * dt**1.5)
    w = 1e3
    idx = [0, 1, n - 1, n - 2]
    B = sparse.csr_matrix((np.full(4, w), (np.arange(4), idx)), shape=(4, n))
    A = sparse.vstack([A_zmp, D3, B]).tocsc()
    b = np.concatenate([p[1:-1], np.zeros(n - 3), w * np.array([x_start, x_start, x_end, x_end])])
    return spsolve((A.T @ A).tocsc(), A.T @ b)


def _feet_and_support(t, swings, geom, gait):
    n = len(t)
    feet = np.zeros((n, 2, 2))
    feet[:, :, 1] = geom.ankle_height
    stance = np.ones((n, 2), bool)
    x_now = np.zeros((n, 2))
    for leg in (0, 1):
        x = np.zeros(n)
        for s in [s for s in swings if s.leg == leg]:
            x[t >= s.t1] = s.x1
            inside = (t > s.t0) & (t < s.t1)
            u = (t[inside] - s.t0) / (s.t1 - s.t0)
            x[inside] = s.x0 + (s.x1 - s.x0) * _min_jerk(u)
            feet[inside, leg, 1] = geom.ankle_height + gait.clearance * _lift(u)
            stance[inside, leg] = False
        feet[:, leg, 0] = x
        x_now[:, leg] = x
    lo = np.where(stance, x_now + geom.heel, np.inf).min(axis=1)
    hi = np.where(stance, x_now + geom.toe, -np.inf).max(axis=1)
    return feet, stance, np.column_stack([lo, hi])


def _desired_zmp(t, swings, gait, duration):
    knots_t, knots_x = [0.0, swings[0].t0], [gait.zmp_offset, gait.zmp_offset]
    for s in swings:
        other = [w for w in swings if w.leg != s.leg and w.t1 <= s.t0]
        x_stance = other[-1].x1 if other else 0.0
        knots_t += [s.t0, s.t1]
        knots_x += [x_stance + gait.zmp_offset] * 2
    x_end = swings[-1].x1 + gait.zmp_offset
    knots_t += [swings[-1].t1 + 0.5 * (1 - 2 * gait.swing_fraction) * gait.period_s, duration]
    knots_x += [x_end, x_end]
    order = np.argsort(knots_t, kind="stable")
    return np.interp(t, np.asarray(knots_t)[order], np.asarray(knots_x)[order])


class _PoseTable:
    """:func:`~seasim.exo.model.poses.pose_qpos` tabulated per joint (each SEA's coordinates depend on its joint only).

    Each SEA's coordinates are smooth functions of its joint angle alone: a cubic spline through
    ``pose_qpos`` every ``step`` rad over the joint's range (plus 0.1 rad) reproduces it to about
    1e-9 (checked against it in the tests) at a fraction of the cost.
    """

    def __init__(self, model, exo, step: float = 0.02):
        self.base = pose_qpos(model, exo, {})
        self.cols, self.splines, self.ranges = [], [], []
        for name in GAIT_ROLES:
            lo, hi = model.jnt_range[model.joint(name).id]
            grid = np.arange(lo - 0.1, hi + 0.1 + step, step)
            rows = np.array([pose_qpos(model, exo, {name: float(v)}) for v in grid])
            moved = np.flatnonzero(np.abs(rows - self.base).max(axis=0) > 0)
            self.cols.append(moved)
            self.splines.append(CubicSpline(grid, rows[:, moved], axis=0))
            self.ranges.append((grid[0], grid[-1]))

    def __call__(self, q: np.ndarray) -> np.ndarray:
        out = np.repeat(self.base[None], len(q), axis=0)
        for j, (cols, spl, (lo, hi)) in enumerate(zip(self.cols, self.splines, self.ranges)):
            check(
                bool(np.all((q[:, j] >= lo) & (q[:, j] <= hi))),
                "gait plan joint angle",
                GAIT_ROLES[j],
                f"angles within the joint's range (+-0.1 rad): [{lo:.3f}, {hi:.3f}] rad",
            )
            out[:, cols] = spl(q[:, j])
        return out


def _qpos_table(table, walk, pelvis, q):
    out = table(q)
    out[:, walk.pelvis_qadr] = pelvis
    return out


def _joints(geom, pelvis, feet, base_height, stance=None, ankle_max=None):
    """IK of both legs; a swing foot tilts toe-up where level would take its ankle past ``ankle_max``."""
    q = np.zeros((len(pelvis), 6))
    hip_z = base_height + pelvis[:, 1]
    for leg in (0, 1):
        q[:, 3 * leg : 3 * leg + 3] = np.column_stack(
            leg_ik(geom, pelvis[:, 0], hip_z, pelvis[:, 2], feet[:, leg, 0], feet[:, leg, 1])
        )
        if ankle_max is not None:
            swing = ~stance[:, leg]
            q[swing, 3 * leg + 2] = np.minimum(q[swing, 3 * leg + 2], ankle_max)
    return q


def plan_walk(
    model, exo, walk, gait: GaitParams, rate_hz: float, plan_dt: float = 0.01, iterations: int = 3
) -> WalkPlan:
    """Plan the walk of ``gait`` for the walking model (``walk`` from :func:`~.model.walking_model`)."""
    gait = gait.validate()
    check(exo.names == GAIT_ROLES, "exo SEAs", exo.names, ", ".join(GAIT_ROLES))
    check(
        walk.bws.fraction <= 0.9, "--bws", walk.bws.fraction, "at most 0.9 to walk (the ground must carry some weight)"
    )
    check(
        abs(walk.base_height - gait.pelvis_height) < 1e-9,
        "walking model base height",
        walk.base_height,
        f"the planned pelvis height {gait.pelvis_height} m (build the exo with base_height = pelvis_height)",
    )
    swings = step_schedule(gait)
    duration = float(swings[-1].t1 + gait.stand_s)
    t = np.arange(int(round(duration / plan_dt)) + 1) * plan_dt
    geom = leg_geometry(model, exo)
    feet, stance, support = _feet_and_support(t, swings, geom, gait)
    p_des = _desired_zmp(t, swings, gait, duration)
    pelvis = np.zeros((len(t), 3))
    g = float(-model.opt.gravity[2])
    # cart-table height: the COM height at the standing pose
    pelvis[:, 0] = p_des
    q = _joints(geom, pelvis[:2], feet[:2], walk.base_height)
    table = _PoseTable(model, exo)
    dyn = planned_dynamics(model, exo, walk, t[:2], _qpos_table(table, walk, pelvis[:2], q))
    a = float(dyn.com[0, 2]) / (g * (1.0 - walk.bws.fraction))
    offset = float(dyn.com[0, 0] - pelvis[0, 0])
    x_c = cart_table_solve(p_des, plan_dt, a, p_des[0], p_des[-1])
    pelvis[:, 0] = x_c - offset
    errs = []
    ankle_max = float(model.jnt_range[model.joint("ankle_l").id][1]) - ANKLE_MARGIN
    for it in range(iterations + 1):
        q = _joints(geom, pelvis, feet, walk.base_height, stance, ankle_max)
        qpos = _qpos_table(table, walk, pelvis, q)
        dyn = planned_dynamics(model, exo, walk, t, qpos)
        err = p_des - dyn.zmp_x
        errs.append(float(np.abs(err).max()))
        if it == iterations:
            break
        pelvis[:, 0] += cart_table_solve(err, plan_dt, a, 0.0, 0.0)
    # feed-forward torque on the planning grid
    tau = dyn.gravity_tau + dyn.inertial_tau
    centres = feet[:, :, 0] + 0.5 * (geom.heel + geom.toe)
    lo_f, hi_f = feet[:, :, 0] + geom.heel, feet[:, :, 0] + geom.toe
    share = np.where(stance, 1.0, 0.0)
    both = stance.all(axis=1)
    gap = centres[:, 1] - centres[:, 0]
    with np.errstate(divide="ignore", invalid="ignore"):
        w_r = np.where(np.abs(gap) > 1e-6, (dyn.zmp_x - centres[:, 0]) / gap, 0.5)
    w_r = np.clip(w_r, 0.0, 1.0)
    share[both, 0], share[both, 1] = 1.0 - w_r[both], w_r[both]
    for leg in (0, 1):
        px = np.clip(dyn.zmp_x, lo_f[:, leg], hi_f[:, leg])
        for j in range(3 * leg, 3 * leg + 3):
            r = np.column_stack([px, dyn.anchors[:, j, 1], np.zeros(len(t))]) - dyn.anchors[:, j]
            F = np.column_stack([dyn.grf[:, 0], np.zeros(len(t)), dyn.grf[:, 1]])
            tau[:, j] -= share[:, leg] * np.einsum("ij,ij->i", np.cross(r, F), dyn.axes[:, j])
    # to the control rate
    n_ctrl = int(round(duration * rate_hz))
    tc = np.arange(n_ctrl) / rate_hz
    spl = CubicSpline(t, q, axis=0)
    q_ref, qd_ref = spl(tc), spl(tc, 1)
    tau_ff = np.column_stack([np.interp(tc, t, tau[:, j]) for j in range(6)])
    return WalkPlan(
        gait,
        swings,
        duration,
        t,
        p_des,
        dyn,
        support,
        stance,
        feet,
        pelvis,
        qpos,
        float(rate_hz),
        np.ascontiguousarray(q_ref),
        np.ascontiguousarray(qd_ref),
        np.ascontiguousarray(tau_ff),
        errs,
    )
