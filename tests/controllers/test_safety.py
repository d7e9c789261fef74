"""The safety layer: limits, safe torque off before the unsafe loop reaches its mechanical stop, trip logged."""

from __future__ import annotations

import control
import mujoco
import numpy as np
import pytest

from seasim.controllers.pid import PIDController, PIDGains
from seasim.controllers.safety import REASONS, SafeController, SafetyLimits
from seasim.errors import SeasimError
from seasim.params import PAPER_SEA
from seasim.rig.model import load_rig
from seasim.runtime import LinearController, SEAChannels, simulate

RATE = 2000.0
X100 = PIDGains(kp=2160.0, ki=1e5, kd=10.0)  # the paper's PID gains times 100


def _bench(ctrl_factory, duration, safety: bool, ref=10.0):
    m = load_rig(PAPER_SEA)
    ch = SEAChannels.from_model(m)
    ctrl = ctrl_factory(ch)
    safe = None
    if safety:
        ctrl = safe = SafeController(ctrl, SafetyLimits.for_sea(PAPER_SEA), ch.spring_stiffness, 1 / RATE, ch.names)
    n = int(duration * RATE)
    tr = simulate(
        m, ctrl, duration, RATE, {"F_ref": np.full(n, ref)}, channels=ch, max_power_W=PAPER_SEA.f_max * PAPER_SEA.v_max
    )
    if safe is not None:
        safe.annotate(tr)
    return tr, safe


def _stop_time(tr, names, k_s, travel):
    """First time any spring reaches its mechanical end stop (0.999 of its travel), or None."""
    times = []
    for s in names:
        i = np.flatnonzero(np.abs(tr[f"{s}/F_l_N"]) / k_s >= 0.999 * travel)
        if i.size:
            times.append(float(tr.t[i[0]]))
    return min(times) if times else None


def test_limits_validate():
    with pytest.raises(SeasimError, match="safety.nut_speed_m_s"):
        SafetyLimits(nut_speed_m_s=-1.0).validate()
    with pytest.raises(SeasimError, match="safety.saturation_duty"):
        SafetyLimits(saturation_duty=1.5)
    lim = SafetyLimits.for_sea(PAPER_SEA)
    assert lim.spring_deflection_m == pytest.approx(0.027) and lim.f_max_N == PAPER_SEA.f_max


def test_gain_x100_pid_trips_on_saturation_and_the_motor_goes_off():
    raw, _ = _bench(lambda ch: PIDController(1, 1 / RATE, ch.f_max, X100), 0.3, safety=False)
    safe_tr, safe = _bench(lambda ch: PIDController(1, 1 / RATE, ch.f_max, X100), 0.3, safety=True)
    # without the safety layer MuJoCo does not blow up (the 70 kg nut and 13 kN s/m bound it):
    # the loop limit-cycles with the motor saturated almost all the time
    assert raw.complete and np.mean(np.abs(raw["sea/F_m_cmd_N"]) >= PAPER_SEA.f_max) > 0.8
    trip = safe_tr.meta["safety_trip"]
    assert trip["reason"] == "motor saturated too long" and trip["sea"] == "sea"
    assert 0.01 < trip["time_s"] < 0.05
    k = trip["sample"]
    assert np.all(safe_tr["safety/tripped"][:k] == 0) and np.all(safe_tr["safety/tripped"][k:] == 1)
    assert np.all(safe_tr["sea/F_m_N"][k + 1 :] == 0.0)  # safe torque off (after the 1-sample delay)
    # the nominal PID runs untouched by the same limits
    ok, nominal = _bench(lambda ch: PIDController(1, 1 / RATE, ch.f_max), 0.3, safety=True)
    assert nominal.trip is None and ok.meta["safety_trip"] is None and not ok["safety/tripped"].any()


def test_unstable_loop_is_stopped_before_the_spring_bottoms_out():
    """Positive force feedback (gain 5, wrong sign): the spring runs into its end stop without safety."""
    runaway = control.ss([], [], [], [[-5.0, 5.0]], 1 / RATE)  # F_m = -5 F_ref + 5 F_l
    factory = lambda ch: LinearController(runaway, ("F_ref", "F_l"), 1)  # noqa: E731
    raw, _ = _bench(factory, 1.5, safety=False)
    t_div = _stop_time(raw, ["sea"], PAPER_SEA.k_s, PAPER_SEA.spring_travel)
    assert t_div is not None
    tr, safe = _bench(factory, 1.5, safety=True)
    assert safe.trip["reason"] in ("spring over-deflection", "motor saturated too long", "nut over-speed")
    assert safe.trip["time_s"] < t_div and _stop_time(tr, ["sea"], PAPER_SEA.k_s, PAPER_SEA.spring_travel) is None


@pytest.fixture(scope="module")
def exo_runs():
    """The exo walking with its joint impedance (stiffness and damping) times 100, with and without safety."""
    from seasim.exo.control.gait import CPG, gait_reference
    from seasim.exo.control.limits import safety_annotate
    from seasim.exo.control.stack import ExoControl, make_controller
    from seasim.exo.control.world import HumanDriver
    from seasim.exo.model.poses import pose_qpos
    from seasim.exo.model.shipped import build_exo

    duration, n = 1.0, int(RATE)
    names = ("hip_l", "knee_l", "ankle_l", "hip_r", "knee_r", "ankle_r")
    q_ref, qd_ref = gait_reference(n, RATE, CPG(1.6), names)
    model, exo = build_exo(q_ref[::16], 0.02)
    out = {}
    for safety in (False, True):
        data = mujoco.MjData(model)
        pose_qpos(model, exo, dict(zip(names, q_ref[0])), data)
        ch = SEAChannels.from_model(model, exo.names, exo.prefixes)
        opt = ExoControl(
            inner="pid",
            weights="paper",
            rate_hz=RATE,
            stiffness=(40000, 40000, 20000),
            damping=(6000, 3000, 600),
            safety=safety,
            drive=False,
        )  # no current limit: the x100 gains must reach the spring stop
        human = HumanDriver(model, data, names, relaxed=True)
        ctrl, _ = make_controller(opt, model, data, exo, ch, q_ref, qd_ref, None, world=human, n_log=n)
        tr = simulate(model, ctrl, duration, RATE, {}, channels=ch, data=data)
        tr.columns.update(ctrl.columns(len(tr)))
        safety_annotate(ctrl, tr)
        out[safety] = tr
    p = exo.mounts[0].params
    return out, names, p


def test_exo_gain_x100_safe_stop_before_the_spring_stop(exo_runs):
    runs, names, p = exo_runs
    t_div = _stop_time(runs[False], names, p.k_s, p.spring_travel)
    assert t_div is not None, "the x100 impedance should drive a spring into its end stop without safety"
    trip = runs[True].meta["safety_trip"]
    assert trip is not None and trip["reason"] in REASONS and trip["sea"] in names
    assert trip["time_s"] < t_div
    assert _stop_time(runs[True], names, p.k_s, p.spring_travel) is None
    k = trip["sample"]
    for s in names:
        assert np.all(runs[True][f"{s}/F_m_N"][k + 1 :] == 0.0)


def test_exo_monitor_joint_range_and_cuff_force():
    from seasim.exo import load_exo
    from seasim.exo.control.monitor import ExoMonitor
    from seasim.exo.model.poses import pose_qpos

    model, exo = load_exo(person=True)
    data = mujoco.MjData(model)
    pose_qpos(model, exo, {n: 0.3 for n in exo.names}, data)
    mujoco.mj_forward(model, data)
    mon = ExoMonitor(model, data, exo, SafetyLimits(cuff_force_N=1e6))
    assert mon.check() is None
    knee = exo.names.index("knee_l")
    data.sensordata[mon.q_adr[knee]] = mon.hi[knee] + 0.01  # a reading past the end stop
    assert mon.check()[:2] == ("joint range", "knee_l")
    mujoco.mj_forward(model, data)
    data.sensordata[mon.cuff_adr[0, 0, 0]] = 0.1  # 10 cm strap stretch: 1 kN
    reason, who, values = ExoMonitor(model, data, exo, SafetyLimits()).check()
    assert reason == "cuff interaction force" and who.startswith("cuff ") and values["cuff_force_N"] > 400


def test_exo_scenario_with_safety_logs_no_trip_in_a_normal_gait(tmp_path):
    from seasim.scenarios import run
    from seasim.scenarios.exo_gait import ExoGaitOptions

    options = ExoGaitOptions(cycles=1, rtf_s=0, inner="pid", rate=2000, safety=True)
    res = run("exo_gait", options, out=tmp_path)
    assert res.metrics["safety_trip"] is None
    assert not res.traces["exo_gait"]["safety/tripped"].any()
