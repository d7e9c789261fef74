"""The exo cascade in the native loop: Python and native traces (and logs, states) agree to 1e-12 relative."""

import mujoco
import numpy as np
import pytest

from seasim.controllers.pid import PIDController
from seasim.exo import load_exo
from seasim.exo.control.cascade import ExoController, actuator_reference
from seasim.exo.control.loops import ConditionedForceLoop, GroupedController, force_loops, impedance_loops
from seasim.exo.control.world import HumanDriver, JointDisturbance
from seasim.native.build import find_compiler
from seasim.runtime import SEAChannels, simulate

pytestmark = pytest.mark.skipif(find_compiler() is None, reason="no C compiler on PATH")

TOL = 1e-12
RATE = 10000.0


def _run(native, inner_kind="pid", anti_windup=True, mode="impedance", world=None, duration=0.05, log_states=False):
    m, exo = load_exo()
    d = mujoco.MjData(m)
    ch = SEAChannels.from_model(m, names=exo.names, prefixes=exo.prefixes)
    mujoco.mj_forward(m, d)
    q0 = np.array([d.sensor(p + "joint_pos").data[0] for p in exo.prefixes])
    n = int(round(duration * RATE))
    t = np.arange(n) / RATE
    q_ref = q0[None] + 0.3 * np.sin(2 * np.pi * 3 * t)[:, None]  # fast enough to saturate the motors
    x_ref = None
    if mode == "sea_impedance":
        inner, _ = impedance_loops(exo, "tuned", RATE)
        x_ref = actuator_reference(exo, q_ref)
    elif inner_kind == "mixed":  # two groups, interleaved SEAs: PID and Hanus H-infinity
        hinf, _ = force_loops(exo, "hinf", "tuned", RATE, True)
        inner = GroupedController(
            [
                (PIDController(3, 1 / RATE, ch.f_max[[0, 2, 4]]), [0, 2, 4]),
                (ConditionedForceLoop(hinf.ss, 3, ch.f_max[[1, 3, 5]]), [5, 1, 3]),
            ],
            6,
        )
    else:
        inner, _ = force_loops(exo, inner_kind, "tuned", RATE, anti_windup)
    w = None
    if world == "disturbance":
        w = JointDisturbance(m, d, exo, ["knee_l", "hip_r"], np.column_stack([300 * np.sin(40 * t), np.full(n, 200.0)]))
    elif world == "human":
        names = [j for j in exo.names if mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_ACTUATOR, "human_" + j) >= 0]
        if not names:
            pytest.skip("this exo model has no person")
        w = HumanDriver(m, d, names, q_ref=np.zeros((n, len(names))))
    ctrl = ExoController(
        m,
        d,
        exo,
        inner,
        200.0,
        5.0,
        q_ref,
        mode=mode,
        f_max=ch.f_max,
        world=w,
        log_sensors=[exo.prefixes[0] + "joint_pos"],
        n_log=n,
        x_ref=x_ref,
    )
    tr = simulate(m, ctrl, duration, RATE, {}, channels=ch, data=d, native=native, log_states=log_states)
    tr.columns.update(ctrl.columns(len(tr)))
    return tr, ctrl, d


def _check(**kw):
    (a, ca, da), (b, cb, db) = _run("off", **kw), _run("on", **kw)
    assert a.meta["native"] == "native off (requested)" and b.meta["native"] == "native on"
    assert a.columns.keys() == b.columns.keys()
    for name in a.columns:
        x, y = a[name], b[name]
        scale = np.max(np.abs(x))
        assert np.max(np.abs(x - y)) <= TOL * scale if scale > 0 else np.array_equal(x, y), name
    assert ca.k == cb.k == len(a)  # the controller's own counter was written back
    sa, sb = np.zeros((ca.n, max(ca.n_states, 1))), np.zeros((cb.n, max(cb.n_states, 1)))
    ca.state_vector(sa)
    cb.state_vector(sb)
    np.testing.assert_allclose(sb, sa, rtol=TOL, atol=0)
    np.testing.assert_allclose(db.qpos, da.qpos, rtol=TOL, atol=1e-15)
    return a


def test_exo_pid_cascade():
    _check(inner_kind="pid")


def test_exo_hinf_with_anti_windup_saturating():
    a = _check(inner_kind="hinf", anti_windup=True)
    cmd = np.array([a[c] for c in a.columns if c.endswith("/F_m_cmd_N")])
    assert np.mean(np.abs(cmd) >= 2600.0 - 1e-9) > 0.01  # the conditioned law ran saturated


def test_exo_hinf_without_anti_windup_and_modes():
    _check(inner_kind="hinf", anti_windup=False)
    _check(inner_kind="pid", mode="zero_force", duration=0.02)
    _check(inner_kind="pid", mode="unpowered", duration=0.02)


def test_exo_sea_impedance():
    _check(mode="sea_impedance")


def test_exo_grouped_inner_loops():
    a = _check(inner_kind="mixed")
    cmd = np.array([a[c] for c in a.columns if c.endswith("/F_m_cmd_N")])
    assert np.mean(np.abs(cmd) >= 2600.0 - 1e-9) > 0.01


def test_exo_state_log():
    a = _check(inner_kind="mixed", duration=0.02, log_states=True)  # grouped loops, states logged
    assert any(c.endswith("/ctrl_x0") for c in a.columns)
    a = _check(inner_kind="pid", duration=0.02, log_states=True)
    assert np.max(np.abs(a[[c for c in a.columns if c.endswith("/ctrl_x0")][0]])) > 0


def test_exo_worlds():
    _check(inner_kind="hinf", world="disturbance")
    _check(inner_kind="pid", world="human", duration=0.02)


def test_exo_gait_scenario_same_trace_native_and_python(tmp_path):
    from seasim.scenarios import parse_options, run_scenario

    traces = []
    for mode in ("off", "on"):
        options = parse_options(
            "exo_gait", ["--out", str(tmp_path / mode), "--cycles", "0.05", "--rtf-s", "0", "--native", mode]
        )
        # the motor drive is on (the default): seasim.controllers.native_drive wraps the cascade
        (trace,) = run_scenario("exo_gait", options).traces.values()
        traces.append(trace)
    a, b = traces
    assert b.meta["native"] == "native on" and a.columns.keys() == b.columns.keys()
    lim = [a[c] for c in a.columns if c.endswith("/drive_limited")]
    assert len(lim) == 6 and max(np.max(x) for x in lim) == 1.0  # the drive ran and its current limit acted
    for name in a.columns:
        scale = np.max(np.abs(a[name]))
        assert np.max(np.abs(a[name] - b[name])) <= TOL * scale if scale > 0 else np.array_equal(a[name], b[name]), name
