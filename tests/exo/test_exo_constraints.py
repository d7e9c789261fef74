"""The exo's closure constraints match the mechanism: no redundant rows, a force sensor that means something.

Each SEA's rod is pinned to its distal link by a ``connect`` (three rows) across a planar loop
that closes with two; the rod eye's axial slide along the pin (and the cuffs' lateral strap
compliance) give the third row a joint to act on. Before, these rows were all-zero rows of the
constraint Jacobian: 42 equality rows of rank 30, and up to 1.4e6 N on each rod pin's zero row,
read by ``<sea>_ee_force``.
"""

from __future__ import annotations

import mujoco
import numpy as np
import pytest

from seasim.exo import load_exo
from seasim.exo.model.poses import pose_qpos

POSE = {"hip_l": 0.3, "knee_l": 0.5, "ankle_l": 0.1, "hip_r": -0.1, "knee_r": 0.2, "ankle_r": -0.1}


@pytest.fixture(scope="module")
def exo():
    return load_exo(person=True)


def _dense_J(m, d):
    if d.efc_J.size == d.nefc * m.nv:
        return d.efc_J.reshape(d.nefc, m.nv).copy()
    J = np.zeros((d.nefc, m.nv))
    mujoco.mju_sparse2dense(J, d.efc_J, d.efc_J_rownnz, d.efc_J_rowadr, d.efc_J_colind)
    return J


def _equality_J(m, d):
    eq = d.efc_type == mujoco.mjtConstraint.mjCNSTR_EQUALITY
    return _dense_J(m, d)[eq], d.efc_id[eq]


def test_equality_rows_have_full_rank(exo):
    m, model = exo
    d = mujoco.MjData(m)
    pose_qpos(m, model, POSE, d)
    J, ids = _equality_J(m, d)
    # 6 screws (1 row) + 6 rod pins (3) + 6 cuff binds (3), every row acting on a joint
    assert J.shape[0] == 6 + 6 * 3 + 6 * 3
    row_norm = np.linalg.norm(J, axis=1)
    zero = sorted({mujoco.mj_id2name(m, mujoco.mjtObj.mjOBJ_EQUALITY, int(i)) for i in ids[row_norm < 1e-9]})
    assert zero == []
    s = np.linalg.svd(J, compute_uv=False)
    assert np.linalg.matrix_rank(J) == J.shape[0]
    assert s.min() > 0.1 * s.max()  # well conditioned (measured: 0.27 against 2.0)


def test_ee_force_is_the_spring_force_along_the_sea_and_nothing_out_of_plane(exo):
    """0.2 s with gravity and open-loop motor forces: the sensor is K_s x deflection along the SEA axis."""
    m, model = exo
    d = mujoco.MjData(m)
    pose_qpos(m, model, POSE, d)
    names = model.names
    act = [m.actuator(n + "_motor").id for n in names]
    k_s = np.array([m.jnt_stiffness[m.joint(n + "_spring").id] for n in names])
    t = np.arange(2000) * m.opt.timestep
    worst_axial, worst_lateral, peak_spring = 0.0, 0.0, 0.0
    for k, tk in enumerate(t):
        d.ctrl[act] = 400.0 * np.sin(2 * np.pi * 3.0 * tk + np.arange(6))
        mujoco.mj_step(m, d)
        if k % 10:
            continue
        mujoco.mj_forward(m, d)  # sensors of the current state
        for i, n in enumerate(names):
            f = d.sensor(n + "_ee_force").data  # site frame: x along the SEA, y along the joint axis
            spring = -k_s[i] * d.sensor(n + "_spring_pos").data[0]
            # the force the nut side (through the spring) exerts on the end-effector: F_l = -K_s q_s
            worst_axial = max(worst_axial, abs(f[0] - spring))
            worst_lateral = max(worst_lateral, abs(f[1]))
            peak_spring = max(peak_spring, abs(spring))
    assert peak_spring > 100.0  # the springs carry load
    assert worst_axial < 1e-6 * peak_spring  # measured ~1e-11 N
    assert worst_lateral < 1e-6  # before the rod eye: up to 1.4e6 N


def test_spring_end_stop_is_hard_and_carries_what_the_spring_cannot():
    """F_max against a locked joint: the paper's springs bottom out at K_s x 30 mm = 2367 N < F_max = 2600 N.

    The stop (the spring slide's range, with the exact-constraint settings) holds the deflection at the
    travel and carries the rest; with MuJoCo's soft default the spring went 2.6 mm past its travel and the
    stop carried only 25 N."""
    from seasim.exo.checks.locked import lock_joint

    m, model = load_exo(person=False)
    m.opt.gravity[:] = 0.0
    d = mujoco.MjData(m)
    pose_qpos(m, model, {"knee_l": 1.0}, d)
    for jn in model.kin.movable():
        lock_joint(m, d, jn, 1.0 if jn == "knee_l" else 0.0)
    p = model.mounts[model.names.index("knee_l")].params
    assert p.k_s * p.spring_travel < p.f_max
    spring = m.joint("knee_l_spring").id
    for f_m in (p.f_max, -p.f_max):
        d.ctrl[m.actuator("knee_l_motor").id] = f_m
        mujoco.mj_step(m, d, 20000)
        mujoco.mj_forward(m, d)
        q_s = d.sensor("knee_l_spring_pos").data[0]
        rows = np.flatnonzero((d.efc_type == mujoco.mjtConstraint.mjCNSTR_LIMIT_JOINT) & (d.efc_id == spring))
        assert abs(q_s) - p.spring_travel < 1e-6  # on the stop, not past it
        assert abs(q_s) > p.spring_travel - 1e-6
        assert d.efc_force[rows].sum() == pytest.approx(p.f_max - p.k_s * p.spring_travel, rel=1e-3)
        # the force sensor reads what the chain transmits: spring + stop = the motor force
        assert d.sensor("knee_l_ee_force").data[0] == pytest.approx(f_m, rel=1e-4)
