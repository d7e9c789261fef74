"""exo_walk's parts without a walk: trunk mass, the freed model, IK, the pose table, the plan, the fall rule."""

import math

import mujoco
import numpy as np
import pytest

from seasim.errors import SeasimError
from seasim.exo.model.anthropometry import DEFAULT_PERSON
from seasim.exo.model.poses import pose_qpos
from seasim.exo.walking import (
    BWSParams,
    GaitParams,
    GroundRecorder,
    plan_walk,
    step_schedule,
    walking_exo,
    walking_model,
)
from seasim.exo.walking.hat import HAT_WINTER_2009, hat_remainder
from seasim.exo.walking.ik import leg_geometry, leg_ik
from seasim.exo.walking.plan import _PoseTable
from seasim.exo.walking.zmp import in_support, planned_dynamics
from seasim.model.names import GAIT_ROLES

GAIT = GaitParams(steps=2, stand_s=0.4)


@pytest.fixture(scope="module")
def walker():
    exo = walking_exo(None, GAIT.pelvis_height)
    model, walk, _ = walking_model(exo)
    return model, exo, walk


@pytest.fixture(scope="module")
def plan(walker):
    model, exo, walk = walker
    return plan_walk(model, exo, walk, GAIT, 1000.0)


def test_pelvis_plus_trunk_is_winters_hat():
    """The remainder on the pelvis makes the whole HAT: 0.678 M, COM 0.626 L above the hips, k = 0.496 L."""
    P = DEFAULT_PERSON
    r = hat_remainder(P, 0.05)
    L = (HAT_WINTER_2009["top"] - HAT_WINTER_2009["bottom"]) * P.height
    m = r.mass + P.pelvis_mass
    assert m == pytest.approx(0.678 * P.mass)
    assert (r.mass * r.com_height + P.pelvis_mass * 0.05) / m == pytest.approx(0.626 * L)
    c = 0.626 * L
    inertia = r.inertia[0] + r.mass * (r.com_height - c) ** 2 + P.pelvis_mass * (0.05 - c) ** 2
    assert inertia == pytest.approx(m * (0.496 * L) ** 2)


def test_walking_model_frees_the_pelvis_and_carries_the_trunk(walker):
    model, exo, walk = walker
    assert [model.joint(i).name for i in range(3)] == ["pelvis_x", "pelvis_z", "pelvis_pitch"]
    assert list(walk.pelvis_qadr) == [0, 1, 2]
    base = float(mujoco.MjModel.from_xml_string(exo.xml).body_subtreemass[0])
    assert walk.mass == pytest.approx(base + hat_remainder(DEFAULT_PERSON).mass)
    assert model.body("human_trunk").mass[0] == pytest.approx(hat_remainder(DEFAULT_PERSON).mass)


def test_bws_is_a_force_servo_or_a_preloaded_spring():
    exo = walking_exo(None, GAIT.pelvis_height)
    for k, z in ((0.0, 0.05), (2000.0, 0.05)):
        model, walk, _ = walking_model(exo, BWSParams(0.3, k, 0.0))
        d = mujoco.MjData(model)
        d.qpos[walk.pelvis_qadr[1]] = z
        mujoco.mj_forward(model, d)
        assert d.actuator_force[walk.bws_actuator] == pytest.approx(0.3 * walk.weight - k * z)


def test_only_the_soles_touch_the_floor_when_standing(walker, plan):
    model, exo, walk = walker
    d = mujoco.MjData(model)
    d.qpos[:] = plan.qpos[0]
    mujoco.mj_forward(model, d)
    mujoco.mj_step(model, d, 50)
    touching = {model.geom(g).name for c in d.contact[: d.ncon] for g in (c.geom1, c.geom2)}
    assert touching == {"floor", "foot_l_sole", "foot_r_sole"}


def test_ik_puts_the_ankle_on_target_with_the_foot_level(walker):
    """Analytic IK against MuJoCo's forward kinematics of the built model."""
    model, exo, walk = walker
    geom = leg_geometry(model, exo)
    rng = np.random.default_rng(3)
    d = mujoco.MjData(model)
    for _ in range(5):
        px, pitch = rng.uniform(-0.2, 0.2), rng.uniform(-0.1, 0.1)
        targets = [(px + rng.uniform(-0.15, 0.15), geom.ankle_height + rng.uniform(0, 0.05)) for _ in "lr"]
        q = {}
        for side, (ax, az) in zip("lr", targets):
            qh, qk, qa = leg_ik(geom, px, GAIT.pelvis_height, pitch, ax, az)
            q.update({f"hip_{side}": float(qh), f"knee_{side}": float(qk), f"ankle_{side}": float(qa)})
        d.qpos[:] = pose_qpos(model, exo, q)
        d.qpos[walk.pelvis_qadr] = (px, 0.0, pitch)
        mujoco.mj_kinematics(model, d)
        for side, (ax, az) in zip("lr", targets):
            j = model.joint(f"ankle_{side}").id
            assert d.xanchor[j][[0, 2]] == pytest.approx([ax, az], abs=1e-9)
            R = d.xmat[model.body(f"foot_{side}").id].reshape(3, 3)
            assert abs(R[2, 0]) < 1e-9  # sole level


def test_ik_refuses_targets_out_of_reach(walker):
    model, exo, _ = walker
    with pytest.raises(SeasimError, match="reach"):
        leg_ik(leg_geometry(model, exo), 0.0, 0.905, 0.0, 0.5, 0.068)


def test_pose_table_equals_pose_qpos(walker):
    model, exo, _ = walker
    table = _PoseTable(model, exo)
    rng = np.random.default_rng(1)
    q = np.column_stack(
        [
            rng.uniform(model.jnt_range[model.joint(n).id][0], model.jnt_range[model.joint(n).id][1], 7)
            for n in GAIT_ROLES
        ]
    )
    exact = np.array([pose_qpos(model, exo, dict(zip(GAIT_ROLES, row))) for row in q])
    assert np.abs(table(q) - exact).max() < 1e-7


def test_step_schedule_alternates_and_progresses():
    sw = step_schedule(GaitParams(steps=5))
    assert [s.leg for s in sw] == [0, 1, 0, 1, 0]
    assert all(s.t1 - s.t0 == pytest.approx(0.4 * 1.6, abs=2e-3) for s in sw)
    assert [s.x1 for s in sw] == pytest.approx([0.2, 0.4, 0.6, 0.8, 0.8])
    assert all(b.t0 > a.t1 for a, b in zip(sw, sw[1:]))  # double support between the swings


def test_planned_zmp_stays_in_support_and_a_naive_pelvis_does_not(walker, plan):
    """Baseline: the same feet with the pelvis moved at constant speed (no ZMP planning)."""
    model, exo, walk = walker
    inside = in_support(plan.dyn.zmp_x, plan.support)
    assert inside.mean() == 1.0
    naive = plan.pelvis.copy()
    a, b = plan.swings[0].t0, plan.swings[-1].t1
    naive[:, 0] = np.interp(plan.t, [a, b], [plan.pelvis[0, 0], plan.pelvis[-1, 0]])
    from seasim.exo.walking.plan import _joints, _qpos_table

    geom = leg_geometry(model, exo)
    q = _joints(geom, naive, plan.feet, walk.base_height, plan.stance, 1e9)
    dyn = planned_dynamics(model, exo, walk, plan.t, _qpos_table(_PoseTable(model, exo), walk, naive, q))
    assert in_support(dyn.zmp_x, plan.support).mean() < 0.97


def test_planned_grf_carries_the_unsupported_weight(plan, walker):
    _, _, walk = walker
    still = plan.t < 0.3
    assert plan.dyn.grf[still, 1] == pytest.approx((1 - walk.bws.fraction) * walk.weight, rel=1e-3)


def test_a_knee_on_the_floor_is_a_fall(walker, plan):
    model, exo, walk = walker
    d = mujoco.MjData(model)
    d.qpos[:] = plan.qpos[0]
    d.qpos[walk.pelvis_qadr[1]] = -0.55  # the legs sink into the floor
    mujoco.mj_forward(model, d)
    rec = GroundRecorder(model, d, walk, 0.01, 1000.0)
    rec(model, d)
    assert rec.fall_time == 0.0 and "non-foot" in rec.fall_reason
    d.qpos[:] = plan.qpos[0]
    mujoco.mj_forward(model, d)
    rec = GroundRecorder(model, d, walk, 0.01, 1000.0)
    rec(model, d)
    assert rec.fall_time is None


def test_bad_walk_options_name_the_option():
    with pytest.raises(SeasimError, match="--bws"):
        BWSParams(1.5).validate()
    with pytest.raises(SeasimError, match="--step-length"):
        GaitParams(step_length=0.9).validate()
    assert math.isfinite(GAIT.period_s)
