"""The exo's per-SEA loops: designs per distinct SEA, anti-windup, the actuator-space impedance mode."""

from __future__ import annotations

import tracemalloc
from dataclasses import replace
from types import SimpleNamespace

import control
import mujoco
import numpy as np
import pytest

from seasim.design.laws import force_law
from seasim.errors import SeasimError
from seasim.exo import load_exo
from seasim.exo.control.cascade import ExoController, actuator_reference
from seasim.exo.control.loops import ConditionedForceLoop, GroupedController, force_loops, sea_groups
from seasim.exo.model.poses import pose_qpos
from seasim.params import PAPER_SEA
from seasim.runtime import ControllerBase, LinearController

RATE = 10000.0


@pytest.fixture(scope="module")
def bare():
    return load_exo(person=False)


def _peak_bytes(fn, n=2000):
    fn()
    tracemalloc.start()
    try:
        base = tracemalloc.get_traced_memory()[0]
        tracemalloc.reset_peak()
        for _ in range(n):
            fn()
        cur, peak = tracemalloc.get_traced_memory()
    finally:
        tracemalloc.stop()
    return cur - base, peak - base


def test_conditioned_loop_is_the_design_below_the_limits_and_does_not_wind_up():
    ss = force_law("hinf", "tuned", RATE).ss
    rng = np.random.default_rng(1)
    plain, cond = LinearController(ss, ("F_ref", "F_l"), 3), ConditionedForceLoop(ss, 3, 2600.0)
    u1, u2 = np.zeros(3), np.zeros(3)
    for _ in range(500):  # small errors: never saturates -> the same law
        v = rng.normal(0, 1.0, (3, 2))
        plain.update(v, u1)
        cond.update(v, u2)
        np.testing.assert_allclose(u2, u1, rtol=1e-9, atol=1e-9)
    assert np.abs(u1).max() < 2600
    # a long saturated stretch (error 100 N that F_l cannot follow), then the error vanishes
    plain.reset(), cond.reset()
    big, zero = np.tile([100.0, 0.0], (3, 1)), np.zeros((3, 2))
    for _ in range(int(0.5 * RATE)):
        plain.update(big, u1)
        cond.update(big, u2)
    assert np.all(u2 == 2600.0) and np.all(u1 > 2600.0)
    plain.update(zero, u1)
    cond.update(zero, u2)
    # the plain law wound up (its command stays far beyond F_max); the conditioned one recovers
    assert np.all(u1 > 5 * 2600.0), u1
    assert np.all(np.abs(u2) < 2600.0), u2
    cond.v[:] = big
    cur, peak = _peak_bytes(lambda: cond.update(cond.v, u2))
    assert cur < 100 and peak < 600, (cur, peak)
    with pytest.raises(SeasimError, match="anti-windup"):
        ConditionedForceLoop(control.ss([[0.5]], [[1.0, 0.0]], [[1.0]], [[2.0, -2.0]], 1 / RATE), 3, 2600.0)


def test_one_design_per_distinct_sea():
    soft = replace(PAPER_SEA, k_s=0.5 * PAPER_SEA.k_s)
    exo = SimpleNamespace(mounts=[SimpleNamespace(params=p) for p in (PAPER_SEA, soft, PAPER_SEA, soft)])
    groups = sea_groups(exo)
    assert [g[1].tolist() for g in groups] == [[0, 2], [1, 3]]
    ctrl, labels = force_loops(exo, "hinf", "tuned", RATE, anti_windup=False)
    assert isinstance(ctrl, GroupedController) and labels == ["H-inf (tuned)"] * 2
    # each SEA gets the law designed for its own parameters
    ref = {p: LinearController(force_law("hinf", "tuned", RATE, p).ss, ("F_ref", "F_l"), 1) for p in (PAPER_SEA, soft)}
    assert not np.allclose(ref[PAPER_SEA].ss.D, ref[soft].ss.D)
    rng = np.random.default_rng(2)
    out, one = np.zeros(4), np.zeros(1)
    for _ in range(50):
        v = rng.normal(0, 5.0, (4, 2))
        ctrl.update(v, out)
        for i, m in enumerate(exo.mounts):
            if i in (0, 1):  # one reference controller per design: SEAs 0 and 1
                ref[m.params].update(v[i : i + 1], one)
                assert out[i] == pytest.approx(one[0], rel=1e-12, abs=1e-9)
    cur, peak = _peak_bytes(lambda: ctrl.update(v, out), 20000)
    assert cur < 1024 and peak < 1024, (cur, peak)  # nothing accumulates over 20000 updates
    # the shipped exo: six equal SEAs -> one design, one vectorised controller
    m, shipped = load_exo(person=False)
    c6, labels6 = force_loops(shipped, "hinf", "tuned", RATE)
    assert isinstance(c6, ConditionedForceLoop) and c6.n == 6 and len(labels6) == 1
    with pytest.raises(SeasimError, match="--inner"):
        force_loops(shipped, "lqr")


def test_actuator_reference_is_the_chain_extension_sensor(bare):
    m, exo = bare
    for q in (np.zeros(6), np.array([0.4, 1.0, -0.3, -0.2, 0.3, 0.2]), np.asarray(exo.q_mid)):
        d = mujoco.MjData(m)
        pose_qpos(m, exo, dict(zip(exo.names, q)), d)
        ee = np.array([d.sensor(p + "ee_pos").data[0] for p in exo.prefixes])
        np.testing.assert_allclose(actuator_reference(exo, q)[0], ee, atol=1e-6)
    law = SimpleNamespace(spec=SimpleNamespace(z_sign=-1, k_v=60000.0))
    q = np.array([[0.3] * 6])
    shift = actuator_reference(exo, q, np.full((1, 6), 6.0), [law] * 6) - actuator_reference(exo, q)
    np.testing.assert_allclose(shift, 6.0 / exo.arms.r(q) / 60000.0)  # x_ref -= sigma F_ff / K_v


class Recorder3(ControllerBase):
    inputs = ("x_ref", "x_l", "F_l")
    n_states = 0

    def __init__(self, n):
        self.n = n
        self.v = np.zeros((n, 3))
        self.seen = None

    def reset(self):
        pass

    def update(self, v, out):
        self.seen = v.copy()
        np.copyto(out, v[:, 0])

    def state_vector(self, out):
        pass


def test_sea_impedance_mode_feeds_x_ref_x_l_f_l(bare):
    m, exo = bare
    d = mujoco.MjData(m)
    pose_qpos(m, exo, dict(zip(exo.names, np.full(6, 0.2))), d)
    x_ref = np.arange(12.0).reshape(2, 6) * 1e-3
    inner = Recorder3(6)
    c = ExoController(m, d, exo, inner, 0, 0, np.zeros(6), mode="sea_impedance", x_ref=x_ref)
    assert c.inputs == ("F_l", "x_l") and c.v.shape == (6, 2)
    v = np.column_stack([np.arange(6.0), -np.arange(6.0) * 1e-3])
    out = np.zeros(6)
    for k in range(3):  # the last row of x_ref is held after the end
        c.update(v, out)
        np.testing.assert_allclose(inner.seen, np.column_stack([x_ref[min(k, 1)], v[:, 1], v[:, 0]]))
    with pytest.raises(SeasimError, match="inner controller inputs"):
        ExoController(m, d, exo, Recorder3(6), 0, 0, np.zeros(6))
    with pytest.raises(SeasimError, match="x_ref"):
        ExoController(m, d, exo, Recorder3(6), 0, 0, np.zeros(6), mode="sea_impedance")
