"""The native control loop: the same semantics as the Python callback, traces equal to 1e-12 relative."""

import mujoco
import numpy as np
import pytest

from seasim import SeasimError
from seasim.controllers.faults import FaultyController, SensorFaults
from seasim.controllers.pid import PIDController
from seasim.design.laws import force_law, impedance_law
from seasim.native.build import find_compiler
from seasim.rig.model import RigOptions, load_rig
from seasim.runtime import ControlLoop, SEAChannels, simulate

pytestmark = pytest.mark.skipif(find_compiler() is None, reason="no C compiler on PATH")

TOL = 1e-12


def max_rel_diff(a, b) -> float:
    """max over columns of max |a - b| / max |a| (0 where a column is all zero and equal)."""
    assert a.columns.keys() == b.columns.keys()
    worst = 0.0
    for name in a.columns:
        x, y = np.asarray(a[name], float), np.asarray(b[name], float)
        scale = np.max(np.abs(x)) if x.size else 0.0
        diff = np.max(np.abs(x - y)) if x.size else 0.0
        worst = max(worst, diff / scale if scale > 0 else diff)
    return worst


def pair(make_model, make_ctrl, refs, duration, rate, **kw):
    runs = []
    for native in ("off", "on"):
        m = make_model()
        runs.append(simulate(m, make_ctrl(m), duration, rate, refs, native=native, **kw))
    assert runs[0].meta["native"].startswith("native off") and runs[1].meta["native"] == "native on"
    return runs


@pytest.mark.parametrize("integrator", ["implicitfast", "RK4", "Euler"])
def test_rig_force_hinf(integrator):
    law = force_law("hinf", "paper", 2000.0)
    F = np.r_[np.zeros(10), np.full(390, 50.0)]
    a, b = pair(
        lambda: load_rig(opts=RigOptions(integrator=integrator)),
        lambda m: law.runtime(1),
        {"F_ref": F},
        0.2,
        2000.0,
        disturbance=20 * np.sin(np.arange(400) / 30.0),
    )
    assert a.meta["updates"] == b.meta["updates"] == 400
    assert max_rel_diff(a, b) <= TOL


def test_rig_pid_saturating_with_anti_windup():
    F = np.r_[np.zeros(10), np.full(300, 4000.0), np.full(290, 50.0)]  # far beyond F_max: the anti-windup runs
    a, b = pair(load_rig, lambda m: PIDController(1, 1 / 2000.0, 2600.0), {"F_ref": F}, 0.3, 2000.0)
    assert np.max(np.abs(a["sea/F_m_cmd_N"])) > 2600.0
    assert max_rel_diff(a, b) <= TOL


def test_rig_impedance():
    law = impedance_law("hinf", "paper", 2000.0)
    x = 0.005 * np.clip(np.arange(400) / 40.0, 0, 1)
    a, b = pair(lambda: load_rig(opts=RigOptions(load="free")), lambda m: law.runtime(1), {"x_ref": x}, 0.2, 2000.0)
    assert max_rel_diff(a, b) <= TOL


def test_control_at_every_step_and_past_the_log():
    m = load_rig()
    runs = []
    for native in ("off", "on"):
        d = mujoco.MjData(m)
        loop = ControlLoop(
            m,
            d,
            PIDController(1, 1e-4, 2600.0),
            SEAChannels.from_model(m),
            10000.0,
            {"F_ref": np.full(50, 10.0)},
            n_log=50,
            native=native,
        )
        with loop:
            loop.step(120)  # 70 samples run past the 50 logged ones
        runs.append((loop.trace(), loop.updates, loop.ctrl.x.copy(), d.qpos.copy()))
    (a, ua, xa, qa), (b, ub, xb, qb) = runs
    assert ua == ub == 120 and max_rel_diff(a, b) <= TOL
    np.testing.assert_array_equal(xa, xb)  # the state after the log was written back
    np.testing.assert_array_equal(qa, qb)


@pytest.mark.parametrize("integrator", ["implicitfast", "RK4"])
def test_mj_forward_never_advances_the_native_controller(integrator):
    m = load_rig(opts=RigOptions(integrator=integrator))
    traces = []
    for native, forward in (("off", False), ("on", True)):
        d = mujoco.MjData(m)
        loop = ControlLoop(
            m,
            d,
            PIDController(1, 5e-4, 2600.0),
            SEAChannels.from_model(m),
            2000.0,
            {"F_ref": np.full(100, 10.0)},
            n_log=100,
            native=native,
        )
        with loop:
            for _ in range(500):
                if forward:
                    mujoco.mj_forward(m, d)  # a renderer between steps
                    mujoco.mj_forward(m, d)
                mujoco.mj_step(m, d)
        assert loop.updates == 100
        traces.append(loop.trace())
    assert max_rel_diff(*traces) <= TOL
    assert mujoco.get_mjcb_control() is None


def test_uncovered_controller_falls_back_with_a_note(capsys):
    m = load_rig()
    ctrl = FaultyController(
        PIDController(1, 5e-4, 2600.0), SensorFaults(noise_std_m=1e-6), SEAChannels.from_model(m).spring_stiffness, 5e-4
    )
    tr = simulate(m, ctrl, 0.02, 2000.0, {"F_ref": np.full(40, 10.0)}, native="auto")
    assert "Python path" in tr.meta["native"]


def test_native_on_without_compiler_is_our_error(monkeypatch):
    import seasim.native.callback as cb

    monkeypatch.setattr(cb, "find_compiler", lambda: None)
    m = load_rig()
    with pytest.raises(SeasimError, match="native"):
        simulate(m, PIDController(1, 5e-4, 2600.0), 0.01, 2000.0, {"F_ref": np.ones(20)}, native="on")
    tr = simulate(m, PIDController(1, 5e-4, 2600.0), 0.01, 2000.0, {"F_ref": np.ones(20)}, native="auto")
    assert "no C compiler" in tr.meta["native"]
    with pytest.raises(SeasimError, match="native"):
        simulate(m, PIDController(1, 5e-4, 2600.0), 0.01, 2000.0, {"F_ref": np.ones(20)}, native="yes")


@pytest.mark.parametrize("mode", ["off", "on"])
def test_scenario_native_flag_reaches_simulate(mode, tmp_path):
    from seasim.scenarios import parse_options, run_scenario

    options = parse_options("pid_step", ["--out", str(tmp_path), "--duration", "0.05", "--native", mode])
    result = run_scenario("pid_step", options)
    (trace,) = result.traces.values()
    assert trace.meta["native"] == ("native on" if mode == "on" else "native off (requested)")


def test_library_is_cached_by_content(tmp_path, monkeypatch):
    from seasim.native.build import build

    monkeypatch.setenv("SEASIM_CACHE", str(tmp_path))
    a = build({"f.c": "int f(void) { return 1; }\n"}, "libf.so")
    mtime = a.stat().st_mtime_ns
    assert build({"f.c": "int f(void) { return 1; }\n"}, "libf.so") == a and a.stat().st_mtime_ns == mtime
    b = build({"f.c": "int f(void) { return 2; }\n"}, "libf.so")
    assert b != a and b.parent.parent == a.parent.parent == tmp_path / "native"
    assert not [p for p in a.parent.iterdir() if p.name.startswith(".")]  # no temporary left behind


@pytest.mark.parametrize(
    "faults",
    [
        "adc8",
        "delay3",
        "dropout",
        "weak_motor",
        "adc12,delay_samples=2,dropout_start_s=0.05,dropout_duration_s=0.02,f_max_N=300",
    ],
)
@pytest.mark.parametrize("kind", ["pid", "hinf"])
def test_rig_faults_in_c(faults, kind):
    from seasim.controllers.faults import parse_faults

    law = force_law(kind, "paper" if kind == "hinf" else None, 2000.0)
    F = np.r_[np.zeros(10), np.full(290, 100.0)]

    def make(m):
        ch = SEAChannels.from_model(m)
        return FaultyController(law.runtime(1, ch.f_max), parse_faults(faults), ch.spring_stiffness, 1 / 2000.0)

    a, b = pair(load_rig, make, {"F_ref": F}, 0.15, 2000.0)
    assert max_rel_diff(a, b) <= TOL
