"""What a gait asks of each SEA: inverse dynamics of the exo with the person, through r(q).

For one gait cycle of the exo_gait reference (:func:`seasim.exo.control.gait.gait_reference`, after its
start-up ramp) at the sample rate ``rate_hz``:

1. joint angles, rates and accelerations (the rate analytic, the acceleration by central
   differences of it);
2. the joint torque that moves the exo and the person along it, by MuJoCo's inverse dynamics
   (``mj_inverse``) of the exo model with the person inside, equality constraints and contacts
   off: the torque at an exo joint is the sum of ``qfrc_inverse`` at the exo joint and at the
   person's joint on the same axis (the cuffs carry it across). It holds the links' and the
   person's inertia, gravity and the joints' passive damping; the SEA chains' own small masses
   (nut, end-effector, housing: about 1 kg each) are left out, the rotor's reflected mass is
   added in step 4;
3. body-weight support: a fraction ``bws`` of the weight is carried by the frame; the rest,
   ``(1 - bws) m g``, is a vertical ground reaction on the stance feet (stance: the first 60 %
   of each leg's cycle), applied under the foot at a centre of pressure that rolls from the heel
   to the forefoot, and its joint torques ``-J^T F`` are added. In each double support (10 % of
   the cycle) the load passes from the trailing to the leading foot along a half cosine
   (:func:`stance_share`): the shares sum to one and are smooth, so the nut acceleration stays the
   gait's and not that of a step in the load. The reaction is the static supported weight, without
   the dynamic peaks of walking (exo_walk measures them: about 1.7 times the weight).
   The default is exo_walk's (:data:`DEFAULT_BWS`, ``BWSParams().fraction``: 0.3); ``bws = 1``
   (fully supported, no stance load) is exo_gait's air-stepping with the pelvis held;
4. per SEA: ``F_l = tau / r(q)``, the rod speed ``v_l = r(q) qd``, the nut speed
   ``v_m = v_l + dF_l/dt / K_s`` (the spring deflects), ``a_m = dv_m/dt``, and the force the
   motor must make at the nut ``F_em = F_l + m_m a_m + b_v v_m + F_c sign(v_m)`` (b_v: the drive's
   mechanical viscous friction, F_c its Coulomb friction at the nut).

The rotor's inertia and the friction depend on the SEA, so step 4 is :func:`sea_requirement`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import mujoco
import numpy as np

from ..errors import check
from ..exo.control.gait import CPG, gait_reference
from ..exo.model.anthropometry import Anthropometry
from ..exo.model.poses import pose_qpos
from ..exo.model.shipped import load_exo
from ..exo.walking.model import BWSParams
from ..model.names import GAIT_ROLES

__all__ = [
    "DEFAULT_BWS",
    "GaitCase",
    "JointDemand",
    "joint_demand",
    "load_description",
    "sea_requirement",
    "stance_share",
    "STANCE_FRACTION",
]

DEFAULT_BWS = BWSParams().fraction
"""The body-weight support ``seasim size`` judges by default: exo_walk's (the walk, stance load on the feet)."""

STANCE_FRACTION = 0.6
"""Share of the gait cycle in stance (heel strike at phase 0), for the ground reaction."""


def stance_share(s: float) -> float:
    """Share of the supported load on a foot at gait phase ``s`` in [0, 1) (heel strike at 0).

    0 in swing, 1 in single support; across each double support (the first and the last
    ``STANCE_FRACTION - 0.5`` of the cycle's stance, with the two legs half a cycle apart) a half
    cosine from 0 to 1 after heel strike and from 1 to 0 before toe-off, so that the two feet's
    shares sum to 1 and their rate is continuous.
    """
    ds = STANCE_FRACTION - 0.5
    if s >= STANCE_FRACTION:
        return 0.0
    if s < ds:
        return 0.5 - 0.5 * math.cos(math.pi * s / ds)
    if s > 0.5:
        return 0.5 + 0.5 * math.cos(math.pi * (s - 0.5) / ds)
    return 1.0


@dataclass(frozen=True)
class GaitCase:
    """The gait to size for."""

    person_mass_kg: float = 75.0
    """Body mass of the wearer, kg."""
    person_height_m: float = 1.75
    """Body height of the wearer, m."""
    body_weight_support: float = DEFAULT_BWS
    """Fraction f of the body weight the support frame carries, in [0, 1]; the stance feet carry
    ``1 - f``. Default exo_walk's (:data:`DEFAULT_BWS`); 1: exo_gait's air-stepping, no stance load."""
    period_s: float = 1.6
    """Gait cycle period, s (cadence = 120 / period steps per minute)."""
    rate_hz: float = 1000.0
    """Sample rate of the requirement, Hz."""

    def validate(self) -> "GaitCase":
        Anthropometry(self.person_mass_kg, self.person_height_m).validate()
        check(
            isinstance(self.body_weight_support, (int, float)) and 0.0 <= self.body_weight_support <= 1.0,
            "--bws",
            self.body_weight_support,
            "a fraction of body weight in [0, 1] (1: air-stepping, no stance load)",
        )
        CPG(self.period_s).validate()
        check(200.0 <= self.rate_hz <= 20000.0, "rate_hz", self.rate_hz, "a rate in [200, 20000] Hz")
        return self

    @property
    def cadence_steps_per_min(self) -> float:
        return 120.0 / self.period_s


def load_description(bws: float) -> str:
    """The load a sizing judged, in words: the body-weight support and whether the feet carry a stance load."""
    if bws >= 1.0:
        return "air-stepping (100 % support)"
    text = f"at {100 * bws:g} % body-weight support"
    if bws == DEFAULT_BWS:
        text += " (exo_walk's default)"
    return text + ", stance load on the feet"


@dataclass(frozen=True)
class JointDemand:
    """Per-sample joint-space demand of one gait cycle (arrays (n_samples, n_sea))."""

    names: tuple
    t: np.ndarray
    q: np.ndarray
    qd: np.ndarray
    tau: np.ndarray
    """Joint torque the SEA must apply, N m."""
    r: np.ndarray
    """Moment arm r(q), m/rad."""


def _foot_points(model, side: str):
    g = model.geom(f"foot_{side}_sole")
    return g.id, model.geom_bodyid[g.id]


def joint_demand(case: GaitCase = GaitCase()) -> JointDemand:
    """Steps 1-3 of the module docstring: joint torques over one gait cycle of ``case``."""
    case.validate()
    person = Anthropometry(case.person_mass_kg, case.person_height_m)
    names = GAIT_ROLES
    ramp = 0.5
    n_cyc = int(round(case.period_s * case.rate_hz))
    n0 = int(round((ramp + case.period_s) * case.rate_hz))  # skip the ramp and one cycle
    q_all, qd_all = gait_reference(n0 + n_cyc + 2, case.rate_hz, CPG(case.period_s), names, ramp_s=ramp)
    dt = 1.0 / case.rate_hz
    qdd_all = np.gradient(qd_all, dt, axis=0)
    sl = slice(n0, n0 + n_cyc)
    q, qd, qdd = q_all[sl], qd_all[sl], qdd_all[sl]
    model, exo = load_exo(person=person)
    check(exo.names == names, "exo SEAs", exo.names, ", ".join(names))
    model.opt.disableflags |= int(mujoco.mjtDisableBit.mjDSBL_EQUALITY) | int(mujoco.mjtDisableBit.mjDSBL_CONTACT)
    data = mujoco.MjData(model)
    dof = np.array([model.jnt_dofadr[model.joint(j).id] for j in names])
    hdof = np.array([model.jnt_dofadr[model.joint("human_" + j).id] for j in names])
    tau = np.zeros_like(q)
    load = (1.0 - case.body_weight_support) * person.mass * float(-model.opt.gravity[2])
    phase = np.arange(n0, n0 + n_cyc) * dt * 2 * math.pi / case.period_s  # the CPG locks anti-phase
    jac = np.zeros((3, model.nv))
    for k in range(len(q)):
        pose_qpos(model, exo, dict(zip(names, q[k])), data)
        data.qvel[:] = 0.0
        data.qacc[:] = 0.0
        data.qvel[dof] = qd[k]
        data.qvel[hdof] = qd[k]
        data.qacc[dof] = qdd[k]
        data.qacc[hdof] = qdd[k]
        mujoco.mj_inverse(model, data)
        tau[k] = data.qfrc_inverse[dof] + data.qfrc_inverse[hdof]
        if load > 0:
            s = [((phase[k] + (0 if side == "l" else math.pi)) / (2 * math.pi)) % 1.0 for side in "lr"]
            share = [stance_share(x) for x in s]
            for leg, side in enumerate("lr"):
                if not share[leg]:
                    continue
                gid, bid = _foot_points(model, side)
                half = model.geom_size[gid][0]
                roll = -half + 2 * half * (s[leg] / STANCE_FRACTION)  # heel -> forefoot
                x_axis = data.geom_xmat[gid].reshape(3, 3)[:, 0]
                p = data.geom_xpos[gid] + roll * x_axis
                mujoco.mj_jac(model, data, jac, None, p, bid)
                F = np.array([0.0, 0.0, share[leg] * load])
                tq = jac.T @ F
                tau[k] -= tq[dof] + tq[hdof]
    r = exo.arms.r(q)
    return JointDemand(names, np.arange(len(q)) * dt, q, qd, tau, r)


def sea_requirement(demand: JointDemand, sea, drive) -> dict:
    """Step 4: per SEA ``{"F_l", "v_l", "v_m", "a_m", "F_em"}`` arrays (n_samples,) for ``sea`` and ``drive``."""
    dt = float(demand.t[1] - demand.t[0])
    F_l = demand.tau / demand.r
    v_l = demand.r * demand.qd
    Fd = np.gradient(F_l, dt, axis=0)
    v_m = v_l + Fd / sea.k_s
    a_m = np.gradient(v_m, dt, axis=0)
    b_v = drive.b_mechanical if drive.mode == "voltage" else sea.b_m
    F_em = F_l + sea.m_m * a_m + b_v * v_m + drive.coulomb_force_N * np.sign(v_m)
    return {"F_l": F_l, "v_l": v_l, "v_m": v_m, "a_m": a_m, "F_em": F_em}
