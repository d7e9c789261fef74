"""The exo's cascaded controller and the CPG reference: the law, its modes, no allocation, real physics."""

from __future__ import annotations

import tracemalloc

import mujoco
import numpy as np
import pytest

from seasim.design.laws import force_law
from seasim.errors import SeasimError
from seasim.exo import load_exo
from seasim.exo.control.cascade import ExoController
from seasim.exo.control.feedforward import gravity_torque
from seasim.exo.control.gait import CPG, gait_reference
from seasim.exo.model.poses import pose_qpos
from seasim.runtime import ControllerBase, SEAChannels, simulate


class Recorder(ControllerBase):
    """An inner force loop that records its inputs and answers 2 * F_ref."""

    inputs = ("F_ref", "F_l")
    n_states = 0

    def __init__(self, n):
        self.n = n
        self.v = np.zeros((n, 2))
        self.seen = None

    def reset(self):
        pass

    def update(self, v, out):
        self.seen = v.copy()
        np.multiply(v[:, 0], 2.0, out=out)

    def state_vector(self, out):
        pass


@pytest.fixture(scope="module")
def bare():
    return load_exo(person=False)


def _posed(m, exo, q, qd=None):
    d = mujoco.MjData(m)
    pose_qpos(m, exo, dict(zip(exo.names, q)), d)
    if qd is not None:
        for name, v in zip(exo.names, qd):
            d.joint(name).qvel[0] = v
        mujoco.mj_forward(m, d)
    return d


def test_impedance_law_maps_torque_through_r_to_the_inner_loop(bare):
    m, exo = bare
    q = np.array([0.3, 0.5, -0.1, 0.0, 1.0, 0.2])
    qd = np.array([0.5, -1.0, 0.0, 0.2, 0.0, 0.0])
    d = _posed(m, exo, q)
    q_meas = np.array([d.joint(nm).qpos[0] for nm in exo.names])
    qd_meas = np.array([d.joint(nm).qvel[0] for nm in exo.names])
    K, B = np.array([400, 300, 200, 100, 50, 10.0]), np.array([10, 20, 3, 4, 5, 6.0])
    q_ref, qd_ref, ff = q + 0.05, qd * 0 + 0.3, np.full(6, 2.0)
    inner = Recorder(6)
    c = ExoController(m, d, exo, inner, K, B, q_ref, qd_ref, ff)
    F_l = np.arange(6.0)[:, None] * 10
    out = np.zeros(6)
    c.update(F_l, out)
    tau = K * (q_ref - q_meas) + B * (qd_ref - qd_meas) + ff
    F_ref = np.clip(tau / exo.arms.r(q_meas), -2600, 2600)
    np.testing.assert_allclose(inner.seen[:, 0], F_ref, rtol=1e-12)
    np.testing.assert_allclose(inner.seen[:, 1], F_l[:, 0])
    np.testing.assert_allclose(out, 2 * F_ref)
    # a huge stiffness saturates the force reference at F_max
    c = ExoController(m, d, exo, Recorder(6), 1e6, 0.0, q + 1.0)
    c.update(F_l, out)
    assert np.all(np.abs(c.F_ref) == pytest.approx(2600.0))


def test_zero_force_and_unpowered_modes(bare):
    m, exo = bare
    d = _posed(m, exo, np.full(6, 0.2))
    out = np.full(6, 7.0)
    inner = Recorder(6)
    ExoController(m, d, exo, inner, 400, 10, np.zeros(6), mode="zero_force").update(np.ones((6, 1)), out)
    assert np.all(inner.seen[:, 0] == 0) and np.all(inner.seen[:, 1] == 1) and np.all(out == 0)
    out[:] = 7.0
    inner = Recorder(6)
    ExoController(m, d, exo, inner, 400, 10, np.zeros(6), mode="unpowered").update(np.ones((6, 1)), out)
    assert inner.seen is None and np.all(out == 0)
    with pytest.raises(SeasimError, match="mode"):
        ExoController(m, d, exo, Recorder(6), 400, 10, np.zeros(6), mode="limp")
    with pytest.raises(SeasimError, match="stiffness"):
        ExoController(m, d, exo, Recorder(6), -1.0, 10, np.zeros(6))


class Passthrough(ControllerBase):
    """An inner loop that allocates nothing itself: F_m = F_ref."""

    inputs = ("F_ref", "F_l")
    n_states = 0

    def __init__(self, n):
        self.n = n
        self.v = np.zeros((n, 2))
        self.col = self.v[:, 0]

    def reset(self):
        pass

    def update(self, v, out):
        np.copyto(out, self.col)

    def state_vector(self, out):
        pass


def _peak_bytes(c, n):
    out = np.zeros(6)
    c.update(c.v, out)  # warm up
    tracemalloc.start()
    try:
        base = tracemalloc.get_traced_memory()[0]
        tracemalloc.reset_peak()
        for _ in range(n):
            c.update(c.v, out)
        cur, peak = tracemalloc.get_traced_memory()
    finally:
        tracemalloc.stop()
    return cur - base, peak - base


def test_update_does_not_allocate(bare):
    m, exo = bare
    d = _posed(m, exo, np.full(6, 0.2))
    q_ref = np.zeros((50, 6))
    # no new array per update; the harness itself shows ~130-220 bytes of peak (tracemalloc's own)
    c = ExoController(m, d, exo, Passthrough(6), 400, 10, q_ref, q_ref, q_ref, n_log=0)
    cur, peak = _peak_bytes(c, 2000)
    assert cur < 100 and peak < 300, (cur, peak)

    class Temporary(ExoController):  # the check can fail: one 6-float temporary per update
        def update(self, v, out):
            super().update(v, out)
            self.spare = self.q - 1.0

    cur, peak = _peak_bytes(Temporary(m, d, exo, Passthrough(6), 400, 10, q_ref, n_log=0), 2000)
    assert peak >= 300, peak
    # with the paper's PID inside (its saturation test builds a 6-float list) nothing accumulates
    c = ExoController(
        m,
        d,
        exo,
        force_law("pid").runtime(6, 2600.0),
        400,
        10,
        q_ref,
        n_log=10,
        log_sensors=[exo.prefixes[0] + "spring_pos"],
    )
    cur, peak = _peak_bytes(c, 2000)
    assert cur < 1024 and peak < 1024, (cur, peak)


def test_rendered_joint_stiffness_holds_an_external_torque():
    """Real physics: gravity off, a constant 10 N m on the left knee; deviation = tau / K within 10 %."""
    m, exo = load_exo(person=False)
    m.opt.gravity[:] = 0.0
    q0 = np.array([0.2, 0.6, 0.0, 0.2, 0.6, 0.0])
    d = _posed(m, exo, q0)
    ch = SEAChannels.from_model(m, exo.names, exo.prefixes)
    K = np.array([400.0, 250.0, 200.0] * 2)
    c = ExoController(m, d, exo, force_law("pid").runtime(6, ch.f_max), K, [60, 30, 6] * 2, q0, n_log=4000)
    d.qfrc_applied[m.jnt_dofadr[m.joint("knee_l").id]] = 10.0
    simulate(m, c, 2.0, 2000.0, {}, channels=ch, data=d)
    dq = d.joint("knee_l").qpos[0] - q0[1]
    assert dq == pytest.approx(10.0 / 250.0, rel=0.1)
    others = [abs(d.joint(nm).qpos[0] - q0[i]) for i, nm in enumerate(exo.names) if nm != "knee_l"]
    assert max(others) < 0.01 * abs(dq) * 50  # the other joints stay put (< 0.5 x the knee's)
    assert not any(w.number for w in d.warning)


def test_gravity_torque_signs(bare):
    m, exo = bare
    tau = gravity_torque(m, exo, np.array([[0.5, 0, 0, 0, 0, 0], [0, 0, 0, 0, 0, 0]]))
    assert tau[0, 0] > 5.0  # a flexed hip needs a flexing torque to hold the leg up
    assert abs(tau[1, 0]) < 1.0  # hanging straight: nothing to hold at the hip


def test_cpg_legs_half_a_cycle_apart_and_velocity_consistent():
    rate, T = 1000.0, 1.2
    n = int(3 * T * rate)
    q, qd = gait_reference(n, rate, CPG(T), ramp_s=0.0)
    shift = int(T * rate / 2)
    np.testing.assert_allclose(q[shift:, 3:], q[:-shift, :3], atol=1e-6)  # right = left, half a cycle later
    np.testing.assert_allclose(q[int(T * rate) :, :], q[: -int(T * rate), :], atol=1e-6)  # periodic
    np.testing.assert_allclose(np.gradient(q, 1 / rate, axis=0)[1:-1], qd[1:-1], atol=2e-3 * np.abs(qd).max())
    deg = np.degrees(q)
    assert 20 < deg[:, 0].max() < 40 and -15 < deg[:, 0].min() < 0  # hip
    assert 45 < deg[:, 1].max() < 65 and deg[:, 1].min() > 0  # knee, never hyperextended
    assert -25 < deg[:, 2].min() < -10 and deg[:, 2].max() < 25  # ankle
    q2, qd2 = gait_reference(n, rate, CPG(T), ramp_s=0.5)
    np.testing.assert_allclose(qd2[0], 0.0, atol=1e-12)  # starts at rest
    with pytest.raises(SeasimError, match="--period"):
        CPG(0.1).validate()


def test_moment_arm_r_into_equals_r(bare):
    from seasim.urdf.moment_arm import MomentArm

    _, exo = bare
    arm = next(v for v in vars(exo).values() if isinstance(v, MomentArm))
    q = np.linspace(0.1, 1.1, arm.c1.size)
    out, w1, w2 = np.zeros_like(q), np.zeros_like(q), np.zeros_like(q)
    assert arm.r_into(q, out, w1, w2) is out
    np.testing.assert_allclose(out, arm.r(q), rtol=1e-12)
