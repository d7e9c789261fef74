"""Control-callback semantics, determinism, error handling, and MuJoCo against the LTI loop."""

import mujoco
import numpy as np
import pytest

from seasim import PAPER_SEA, SeasimError
from seasim.controllers.pid import PIDController, pid_runtime_ss
from seasim.design.prediction import predict, sampled_force_loop
from seasim.rig.model import RigOptions, load_rig
from seasim.runtime import ControllerError, ControlLoop, LinearController, SEAChannels, simulate


@pytest.mark.parametrize("integrator", ["Euler", "implicitfast", "RK4"])
@pytest.mark.parametrize("rate", [1000.0, 2500.0, 10000.0])
def test_update_count_is_duration_times_rate(integrator, rate):
    m = load_rig(opts=RigOptions(integrator=integrator))
    ctrl = PIDController(1, 1 / rate, 2600.0)
    tr = simulate(m, ctrl, 0.2, rate, {"F_ref": np.full(10, 1.0)})
    assert tr.meta["updates"] == round(0.2 * rate)
    assert np.allclose(np.diff(tr.t), 1 / rate)


@pytest.mark.parametrize("integrator", ["implicitfast", "RK4"])
def test_mj_forward_does_not_advance_the_controller(integrator):
    m = load_rig(opts=RigOptions(integrator=integrator))
    rate = 2000.0
    results = []
    for extra_forward in (False, True):
        d = mujoco.MjData(m)
        loop = ControlLoop(
            m,
            d,
            PIDController(1, 1 / rate, 2600.0),
            SEAChannels.from_model(m),
            rate,
            {"F_ref": np.full(400, 10.0)},
            n_log=400,
        )
        with loop:
            for _step in range(2000):
                if extra_forward:
                    for _ in range(3):  # a renderer calls mj_forward, maybe several times
                        mujoco.mj_forward(m, d)
                mujoco.mj_step(m, d)
        assert loop.updates == 400
        results.append(loop.trace())
    a, b = results
    for name in a.columns:
        np.testing.assert_array_equal(a[name], b[name])


def test_rk4_samples_the_committed_state():
    # under RK4 the controller must see the same samples as under a loop that steps one at a time
    m = load_rig(opts=RigOptions(integrator="RK4"))
    rate = 1000.0
    tr = simulate(m, PIDController(1, 1 / rate, 2600.0), 0.05, rate, {"F_ref": np.full(50, 10.0)})
    d = mujoco.MjData(m)
    sps = 10
    seen = []
    ctrl = PIDController(1, 1 / rate, 2600.0)
    u_hold = np.zeros(1)
    out = np.zeros(1)
    for _k in range(50):
        mujoco.mj_forward(m, d)  # sensors of the current (committed) state
        F_l = -PAPER_SEA.k_s * d.sensor("spring_pos").data[0]
        seen.append(F_l)
        ctrl.update(np.array([[10.0, F_l]]), out)
        d.ctrl[0] = u_hold[0]
        u_hold[:] = np.clip(out, -2600, 2600)
        mujoco.mj_step(m, d, sps)
    np.testing.assert_allclose(tr["sea/F_l_N"], seen, rtol=0, atol=1e-9)


def test_exception_reaches_caller_with_time_and_uninstalls():
    m = load_rig()

    class Exploding(PIDController):
        def update(self, v, out):
            if self.calls == 7:
                raise ZeroDivisionError("boom")
            self.calls += 1
            super().update(v, out)

    ctrl = Exploding(1, 1 / 1000, 2600.0)
    ctrl.calls = 0
    with pytest.raises(ControllerError, match=r"t = 0\.007000 s.*boom") as info:
        simulate(m, ctrl, 0.1, 1000.0, {"F_ref": np.ones(100)})
    assert isinstance(info.value.__cause__, ZeroDivisionError)
    assert mujoco.get_mjcb_control() is None


def test_identical_inputs_give_bit_identical_traces():
    m = load_rig()
    runs = [
        simulate(
            m,
            PIDController(1, 5e-4, 2600.0),
            0.3,
            2000.0,
            {"F_ref": np.full(600, 10.0)},
            disturbance=5 * np.sin(np.arange(600) / 50.0),
        )
        for _ in range(2)
    ]
    assert runs[0].columns.keys() == runs[1].columns.keys()
    for name in runs[0].columns:
        assert runs[0][name].tobytes() == runs[1][name].tobytes()


def test_linear_controller_equals_pid_law_and_vectorises():
    dt = 5e-4
    ss = pid_runtime_ss(dt=dt)
    n = 3
    lin = LinearController(ss, ("F_ref", "F_l"), n=n)
    pid = PIDController(n, dt, 1e9)
    rng = np.random.default_rng(0)
    a, b = np.zeros(n), np.zeros(n)
    for _ in range(50):
        v = rng.normal(size=(n, 2))
        lin.update(v, a)
        pid.update(v, b)
        np.testing.assert_allclose(a, b, rtol=1e-12, atol=1e-9)


def test_controllers_see_only_sensors():
    # F_l comes from the potentiometer through the calibrated spring: with the spring stiffness doubled
    # in the model the measured F_l still equals -K_s * deflection of that model
    p = PAPER_SEA.scaled(k=2.0)
    m = load_rig(p)
    ch = SEAChannels.from_model(m)
    assert ch.spring_stiffness[0] == p.k_s
    tr = simulate(m, PIDController(1, 5e-4, 2600.0), 0.5, 2000.0, {"F_ref": np.full(1000, 10.0)})
    assert tr["sea/F_l_N"][-1] == pytest.approx(10.0, rel=1e-3)


def test_mujoco_trace_matches_lti_prediction_under_uncertainty():
    # acceptance: RMS(MuJoCo - LTI) <= 2 % of the step, here also at a +-50 % corner
    for p in (PAPER_SEA, PAPER_SEA.scaled(1.5, 0.5, 1.5)):
        m = load_rig(p)
        rate = 2000.0
        ref = np.full(1000, 10.0)
        tr = simulate(m, PIDController(1, 1 / rate, p.f_max), 0.5, rate, {"F_ref": ref})
        pred = predict(sampled_force_loop(p, pid_runtime_ss(dt=1 / rate)), ref)
        rms = np.sqrt(np.mean((tr["sea/F_l_N"] - pred["F_l_N"]) ** 2))
        assert rms <= 0.02 * 10.0


def test_bad_rate_and_reference_are_our_errors():
    m = load_rig()
    with pytest.raises(SeasimError, match="rate_hz"):
        simulate(m, PIDController(1, 1 / 3000, 2600.0), 0.1, 3000.0, {"F_ref": np.ones(3)})
    with pytest.raises(SeasimError, match="reference"):
        simulate(m, PIDController(1, 1 / 1000, 2600.0), 0.1, 1000.0, {"torque": np.ones(3)})
    assert mujoco.get_mjcb_control() is None


def test_divergence_keeps_the_partial_trace(tmp_path, monkeypatch):
    from seasim.errors import SimulationDiverged

    monkeypatch.chdir(tmp_path)  # MuJoCo writes MUJOCO_LOG.TXT into the working folder

    m = load_rig()

    class NaNAfter(PIDController):
        """A controller whose arithmetic breaks at 0.2 s (e.g. a division by zero)."""

        def update(self, v, out):
            super().update(v, out)
            if self.k >= 200:
                out[:] = np.nan
            self.k += 1

    ctrl = NaNAfter(1, 1e-3, 2600.0)
    ctrl.k = 0
    with pytest.raises(SimulationDiverged, match="BADCTRL") as info:
        simulate(m, ctrl, 2.0, 1000.0, {"F_ref": np.ones(2000)})
    tr = info.value.trace
    assert tr is not None and not tr.complete and 200 <= len(tr) < 300
    assert "BADCTRL" in tr.meta["stop_reason"]
    assert mujoco.get_mjcb_control() is None


def test_replay_of_applied_commands_is_the_same_motion_and_detects_another():
    """runtime.replay runs the run's applied commands through simulate (a feed-through law): the same
    trajectory, bit for bit (every measured column equal); a changed command gives another motion (the
    check can fail)."""
    from seasim.runtime.replay import replay, replay_law

    model = load_rig(opts=RigOptions(load="fixed"))
    ch = SEAChannels.from_model(model)
    data = mujoco.MjData(model)
    state0 = np.zeros(mujoco.mj_stateSize(model, mujoco.mjtState.mjSTATE_FULLPHYSICS))
    mujoco.mj_getState(model, data, state0, mujoco.mjtState.mjSTATE_FULLPHYSICS)
    rate = 2000.0
    tr = simulate(
        model, PIDController(1, 1 / rate, ch.f_max), 0.05, rate, {"F_ref": np.full(100, 400.0)}, channels=ch, data=data
    )
    assert np.max(np.abs(tr["sea/F_m_cmd_N"])) > ch.f_max[0]  # saturated: the replay must clip alike
    for native in ("off", "auto"):
        same = replay(model, state0, tr, ch, 0.05, native=native)
        assert same["max_force_deviation_N"] == 0.0 and same["max_measurement_deviation"] == 0.0
        assert same["seconds"] == pytest.approx(0.05) and same["cpu_s"] > 0 and same["real_time_factor"] > 0
    assert same["native"].startswith("native on") or "compiler" in same["native"]
    assert replay_law(2, rate).linear_core() is not None  # fused into the loop (and native)
    tr.columns["sea/F_m_N"] = tr["sea/F_m_N"] * 1.01
    assert replay(model, state0, tr, ch, 0.05)["max_force_deviation_N"] > 1e-3


def test_trace_columns_are_the_logged_values_bit_for_bit():
    """ControlLoop.trace: each measurement is gain * sensor of its logged window, the applied command the
    clipped command one sample later, the reference and disturbance tables as given."""
    model = load_rig(opts=RigOptions(load="fixed"))
    ch = SEAChannels.from_model(model)
    data = mujoco.MjData(model)
    rate, n = 2000.0, 60
    ref = np.linspace(0.0, 900.0, n)
    w = np.sin(np.arange(n) * 0.1)
    loop = ControlLoop(
        model, data, PIDController(1, 1 / rate, ch.f_max), ch, rate, {"F_ref": ref}, disturbance=w, n_log=n
    )
    with loop:
        loop.step(n * loop.sps)
    tr = loop.trace()
    T, k = loop.table, n
    window = T[:k, loop.nxz : loop.nxz + loop.ns]
    for j, name in enumerate(loop.meas_names):
        unit = {"F_l": "N", "x_l": "m", "v_l": "m_per_s", "x_m": "m", "v_m": "m_per_s", "omega": "rad_per_s"}[name]
        assert np.array_equal(tr[f"sea/{name}_{unit}"], window[:, loop.meas_col[j]] * loop.meas_gain[j])
    u = T[:k, loop.row_len - 1]
    assert np.array_equal(tr["sea/F_m_cmd_N"], u)
    assert np.array_equal(tr["sea/F_m_N"], np.concatenate([[0.0], np.clip(u, -ch.f_max[0], ch.f_max[0])[:-1]]))
    assert np.max(np.abs(u)) > ch.f_max[0]
    assert np.array_equal(tr["sea/F_ref_N"], ref) and np.array_equal(tr["sea/w_N"], w)
    assert np.array_equal(tr.t, loop.log_t)
