"""Physics checks of the exo SEAs: locked-joint F_l/F_m response and static joint torque.

- :func:`locked_frf`: the joint is held by its ``lock_<joint>`` equality (exact settings), the
  SEA's motor is driven by a multisine, and F_l = -K_s q_spring (the potentiometer) is fitted
  at each frequency with the bench's least-squares helpers (``seasim.rig.validate``). With the
  joint locked the SEA sees a fixed load, so F_l/F_m must be the bench's eq. 5.
- :func:`static_torque`: gravity off, joint locked at q, a constant motor force; once settled
  the torque the lock holds must be -r(q) F_l.
"""

from __future__ import annotations

from dataclasses import dataclass

import mujoco
import mujoco.rollout
import numpy as np

from ...design.plant import force_frf
from ...model import names as N
from ...rig.validate import phasors as _phasors
from ...runtime import element_id
from ...signals import harmonic_grid as _harmonic_grid
from ..model.options import ExoModel
from ..model.poses import pose_qpos

__all__ = ["locked_frf", "static_torque", "FRFCheck", "TorqueCheck", "lock_joint"]


def lock_joint(model, data, joint: str, q: float) -> int:
    """Activate ``lock_<joint>`` at angle ``q`` (rad); returns the equality id."""
    eid = element_id(model, mujoco.mjtObj.mjOBJ_EQUALITY, "lock_" + joint, "the lock_<joint> equality of an exo joint")
    model.eq_data[eid, 0] = q
    data.eq_active[eid] = 1
    model.eq_active0[eid] = 1  # rollout resets data from the model
    return eid


@dataclass
class FRFCheck:
    """Locked-joint F_l/F_m of one SEA against eq. 5."""

    sea: str
    w_rad_s: np.ndarray
    frf: np.ndarray
    theory: np.ndarray

    @property
    def max_err_db(self) -> float:
        return float(np.abs(20 * np.log10(np.abs(self.frf / self.theory))).max())

    @property
    def max_err_deg(self) -> float:
        return float(np.abs(np.degrees(np.angle(self.frf / self.theory))).max())


def locked_frf(
    model: mujoco.MjModel,
    exo: ExoModel,
    sea: str,
    q: float | None = None,
    w=None,
    amplitude_N: float = 5.0,
    settle_s: float = 1.0,
    periods: int = 1,
) -> FRFCheck:
    """F_l/F_m of SEA ``sea`` with its joint locked at ``q`` (default: mid-range), gravity off.

    Every exo joint is locked (the SEA's at ``q``, the others at 0): with only its own joint
    locked, the reaction of the 70 kg reflected nut mass would swing the locked pair about the
    joints above it, and the housing would not be the bench's fixed ground."""
    i = exo.names.index(sea)
    mount = exo.mounts[i]
    p = mount.params
    w = np.asarray(_harmonic_grid(8, 4.0, 4.0, 300.0) if w is None else w, float)
    w0 = np.gcd.reduce(np.round(w * 1000).astype(np.int64)) / 1000.0
    q = float(exo.q_mid[i]) if q is None else q
    model.opt.gravity[:] = 0.0
    data = mujoco.MjData(model)
    pose_qpos(model, exo, {mount.joint: q}, data)
    # lock every exo joint: the housing must not move (the bench's housing is the world)
    for jn in exo.kin.movable():
        lock_joint(model, data, jn, q if jn == mount.joint else 0.0)
    h = model.opt.timestep
    n_settle, n_fit = int(round(settle_s / h)), int(round(periods * 2 * np.pi / w0 / h))
    t = np.arange(n_settle + n_fit) * h
    phases = -np.pi * np.arange(len(w)) * (np.arange(len(w)) + 1) / len(w)
    u = amplitude_N * np.sin(np.outer(t, w) + phases).sum(axis=1)
    ctrl = np.zeros((1, len(t), model.nu))
    ctrl[0, :, model.actuator(mount.prefix + "motor").id] = u
    state0 = np.zeros(mujoco.mj_stateSize(model, mujoco.mjtState.mjSTATE_FULLPHYSICS))
    mujoco.mj_getState(model, data, state0, mujoco.mjtState.mjSTATE_FULLPHYSICS)
    _, sens = mujoco.rollout.rollout(model, data, state0[None], ctrl)
    q_s = sens[0, :, model.sensor_adr[model.sensor(mount.prefix + N.SPRING_POS).id]]
    sl = slice(n_settle, None)
    U = _phasors(t[sl], u[sl], w) * np.exp(-0.5j * w * h) * np.sinc(w * h / (2 * np.pi))
    F = _phasors(t[sl], -p.k_s * q_s[sl], w)
    return FRFCheck(sea, w, F / U, force_frf(p, w))


@dataclass
class TorqueCheck:
    """Static joint torque against r(q) F_l at one angle."""

    sea: str
    q: float
    r_m: float
    F_l_N: float
    tau_lock_Nm: float

    @property
    def rel_err(self) -> float:
        return abs(-self.tau_lock_Nm - self.r_m * self.F_l_N) / abs(self.r_m * self.F_l_N)


def static_torque(
    model: mujoco.MjModel, exo: ExoModel, sea: str, q: float, F_m: float = 500.0, settle_s: float = 1.5
) -> TorqueCheck:
    """Lock ``sea``'s joint at ``q``, push with a constant F_m, settle; compare the lock torque."""
    i = exo.names.index(sea)
    mount = exo.mounts[i]
    model.opt.gravity[:] = 0.0
    data = mujoco.MjData(model)
    pose_qpos(model, exo, {mount.joint: q}, data)
    eid = lock_joint(model, data, mount.joint, q)
    data.ctrl[model.actuator(mount.prefix + "motor").id] = F_m
    mujoco.mj_step(model, data, int(round(settle_s / model.opt.timestep)))
    mujoco.mj_forward(model, data)
    rows = np.flatnonzero((data.efc_type == mujoco.mjtConstraint.mjCNSTR_EQUALITY) & (data.efc_id == eid))
    dof = model.jnt_dofadr[model.joint(mount.joint).id]
    J = data.efc_J.reshape(data.nefc, model.nv) if data.efc_J.size == data.nefc * model.nv else None
    if J is None:  # sparse Jacobian: densify
        J = np.zeros((data.nefc, model.nv))
        mujoco.mju_sparse2dense(J, data.efc_J, data.efc_J_rownnz, data.efc_J_rowadr, data.efc_J_colind)
    tau_lock = float(J[rows, dof] @ data.efc_force[rows])
    qs = data.sensor(mount.prefix + N.SPRING_POS).data[0]
    F_l = -mount.params.k_s * qs
    r = float(exo.arms.r(np.array([q if k == i else 0.0 for k in range(len(exo.mounts))]))[i])
    return TorqueCheck(sea, q, r, float(F_l), tau_lock)
