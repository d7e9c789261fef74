"""The motor drive in the native loop: Python and native traces, drive logs and states agree to 1e-12
relative, in voltage mode, current mode, a mix of both and the three unpowered terminal conditions,
around the exo cascade and around a rig PID."""

import dataclasses

import mujoco
import numpy as np
import pytest

from seasim.controllers.drive import DriveController
from seasim.controllers.pid import PIDController
from seasim.drive import PAPER_DRIVE
from seasim.exo import load_exo
from seasim.exo.control.cascade import ExoController
from seasim.exo.control.loops import force_loops
from seasim.exo.control.world import JointDisturbance
from seasim.native.build import find_compiler
from seasim.params import PAPER_SEA
from seasim.rig.model import load_rig
from seasim.runtime import ControllerBase, SEAChannels, simulate

pytestmark = pytest.mark.skipif(find_compiler() is None, reason="no C compiler on PATH")

TOL = 1e-12
RATE = 10000.0
TIGHT = dataclasses.replace(PAPER_DRIVE, peak_current_A=8.0, continuous_current_A=4.0, coulomb_friction_Nm=0.02)
"""The paper's drive with a low peak current (the limit acts within milliseconds) and dry friction."""
CURRENT = dataclasses.replace(TIGHT, mode="current", current_loop_hz=2000.0)


def _exo_run(native, drives, mode="impedance", powered=True, duration=0.03):
    m, exo = load_exo()
    d = mujoco.MjData(m)
    ch = SEAChannels.from_model(m, names=exo.names, prefixes=exo.prefixes)
    mujoco.mj_forward(m, d)
    q0 = np.array([d.sensor(p + "joint_pos").data[0] for p in exo.prefixes])
    n = int(round(duration * RATE))
    t = np.arange(n) / RATE
    q_ref = q0[None] + 0.3 * np.sin(2 * np.pi * 3 * t)[:, None]
    inner, _ = force_loops(exo, "hinf", "tuned", RATE, True)
    w = JointDisturbance(m, d, exo, ["knee_l", "hip_r"], np.column_stack([300 * np.sin(40 * t), np.full(n, 200.0)]))
    ctrl = ExoController(m, d, exo, inner, 200.0, 5.0, q_ref, mode=mode, f_max=ch.f_max, world=w, n_log=n)
    dc = DriveController(ctrl, drives, [mt.params for mt in exo.mounts], 1 / RATE, ch.names, powered=powered, n_log=n)
    tr = simulate(m, dc, duration, RATE, {}, channels=ch, data=d, native=native)
    tr.columns.update(dc.columns(len(tr)))
    return tr, dc, d


def _same(a, b):
    assert a.meta["native"] == "native off (requested)" and b.meta["native"] == "native on"
    assert a.columns.keys() == b.columns.keys()
    for name in a.columns:
        x, y = a[name], b[name]
        scale = np.nanmax(np.abs(x)) if np.isfinite(x).any() else 0.0
        if scale > 0:
            assert np.nanmax(np.abs(x - y)) <= TOL * scale, name
        else:
            assert np.array_equal(x, y, equal_nan=True), name


def _exo_pair(drives, **kw):
    (a, ca, da), (b, cb, db) = _exo_run("off", drives, **kw), _exo_run("on", drives, **kw)
    _same(a, b)
    assert ca.k == cb.k == len(a) and ca.inner.k == cb.inner.k == len(a)
    np.testing.assert_array_equal(cb.i, ca.i)  # the drive's current state was written back
    np.testing.assert_allclose(db.qpos, da.qpos, rtol=TOL, atol=1e-15)
    return a


def _col(trace, suffix):
    return np.array([trace[c] for c in trace.columns if c.endswith(suffix)])


def test_exo_voltage_mode_current_limit_and_friction():
    a = _exo_pair([TIGHT] * 6)
    assert _col(a, "/drive_limited").mean() > 0.01  # the current limit acted
    assert np.abs(_col(a, "/current_A")).max() <= TIGHT.peak_current_A + 1e-9


def test_exo_current_mode_and_mixed_modes():
    a = _exo_pair([CURRENT] * 6)
    assert _col(a, "/drive_limited").mean() > 0.01
    _exo_pair([TIGHT, CURRENT] * 3, duration=0.015)  # the per-SEA path


def test_exo_voltage_mode_with_the_winding_lag():
    lagged = dataclasses.replace(TIGHT, winding_lag=True)
    a = _exo_pair([lagged] * 6)
    assert _col(a, "/drive_limited").mean() > 0.01
    _exo_pair([lagged, TIGHT, CURRENT] * 2, duration=0.015)  # mixed with the other modes


@pytest.mark.parametrize("terminal", ["shorted", "open", "disabled"])
def test_exo_unpowered_terminals(terminal):
    low = dataclasses.replace(PAPER_DRIVE, terminal=terminal, supply_voltage_V=0.05)  # the diodes conduct early
    a = _exo_pair([low] * 6, mode="unpowered", powered=False, duration=0.02)
    i = _col(a, "/current_A")
    assert (np.abs(i).max() == 0.0) == (terminal == "open")


def test_rig_pid_with_drive_and_state_log():
    F = np.r_[np.zeros(10), np.full(150, 1500.0), np.full(140, -300.0)]
    runs = []
    for native in ("off", "on"):
        m = load_rig()
        dc = DriveController(
            PIDController(1, 1 / 2000.0, 2600.0), [TIGHT], [PAPER_SEA], 1 / 2000.0, ["sea"], n_log=len(F)
        )
        tr = simulate(m, dc, 0.15, 2000.0, {"F_ref": F}, native=native, log_states=True)
        tr.columns.update(dc.columns(len(tr)))
        runs.append((tr, dc))
    (a, ca), (b, cb) = runs
    _same(a, b)
    assert a["sea/drive_limited"].mean() > 0.05 and np.abs(a["sea/ctrl_x0"]).max() > 0
    np.testing.assert_array_equal(cb.inner.x, ca.inner.x)


def test_rig_drive_around_faulty_sensor():
    """The drive around a wrapper with its own native form (FaultyController: ADC, delay, dropout)."""
    from seasim.controllers.faults import FaultyController, parse_faults

    F = np.r_[np.zeros(10), np.full(150, 1500.0), np.full(140, -300.0)]
    runs = []
    for native in ("off", "on"):
        m = load_rig()
        ch = SEAChannels.from_model(m)
        fc = FaultyController(
            PIDController(1, 1 / 2000.0, 2600.0),
            parse_faults("adc12,delay_samples=2,dropout_start_s=0.05,dropout_duration_s=0.02"),
            ch.spring_stiffness,
            1 / 2000.0,
        )
        dc = DriveController(fc, [CURRENT], [PAPER_SEA], 1 / 2000.0, ["sea"], n_log=len(F))
        tr = simulate(m, dc, 0.15, 2000.0, {"F_ref": F}, native=native)
        tr.columns.update(dc.columns(len(tr)))
        runs.append((tr, dc))
    (a, ca), (b, cb) = runs
    _same(a, b)
    assert a["sea/drive_limited"].mean() > 0.05 and ca.inner.k == cb.inner.k == len(a)


def test_drive_without_native_inner_falls_back():
    class Const(ControllerBase):
        inputs, n = ("F_l",), 1

        def reset(self):
            pass

        def update(self, v, out):
            out[:] = 10.0

        def state_vector(self, out):
            pass

    dc = DriveController(Const(), [PAPER_DRIVE], [PAPER_SEA], 1 / 2000.0, n_log=10)
    assert "Const has no native law" in dc.native_update()
    tr = simulate(load_rig(), dc, 0.005, 2000.0, {}, native="auto")
    assert "Python path" in tr.meta["native"]


def test_exo_transparency_scenario_native_with_the_drive(tmp_path):
    """exo_transparency's unpowered (terminal condition) and zero_force runs, drive on: native = Python."""
    from seasim.scenarios import parse_options, run_scenario

    res = []
    for mode in ("off", "on"):
        o = parse_options("exo_transparency", ["--out", str(tmp_path / mode), "--cycles", "0.02", "--native", mode])
        res.append(run_scenario("exo_transparency", o).traces)
    a, b = res
    assert a.keys() == b.keys() and len(a) == 2
    for key in a:
        assert any(c.endswith("/current_A") for c in a[key].columns)
        _same(a[key], b[key])
