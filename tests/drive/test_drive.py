"""The motor drive: data model, SEA files, the force-speed line in both modes, terminal conditions,
thermal model, and that the drive in the loop leaves the paper's SEA bit-identical when no limit acts."""

from __future__ import annotations

import math

import numpy as np
import pytest

from seasim.controllers.drive import DriveController
from seasim.drive import (
    DRIVE_PRESETS,
    GAIT_DRIVE,
    PAPER_DRIVE,
    DriveParams,
    ThermalParams,
    dumps_sea_file,
    load_sea_file,
    resolve_sea,
    write_sea_file,
)
from seasim.errors import SeasimError
from seasim.params import GAIT_SEA, PAPER_SEA
from seasim.runtime import ControllerBase


class _Const(ControllerBase):
    """A runtime controller that commands ``value`` newtons on every SEA (inputs: F_l only)."""

    inputs = ("F_l",)
    n_states = 0

    def __init__(self, value, n=1):
        self.value, self.n = value, n

    def reset(self):
        pass

    def update(self, v, out):
        out[:] = self.value

    def state_vector(self, out):
        pass


def _drive(drive, sea, value, v_m, **kw):
    """Force the drive applies for a command ``value`` at nut speeds ``v_m`` (one SEA per speed)."""
    v_m = np.asarray(v_m, float)
    n = len(v_m)
    dc = DriveController(_Const(value), [drive] * n, [sea] * n, 1e-4, n_log=4, **kw)
    v = np.zeros((n, len(dc.inputs)))
    v[:, dc.i_vm] = v_m
    out = np.zeros(n)
    dc.update(v, out)
    return out, dc


def test_paper_drive_realises_the_paper_sea_on_real_parts():
    """RE 40 48 V on a 3 mm screw behind an EPOS 70/10 at 25.85 V: the paper's m_m, b_m, F_max, V_max."""
    diff = PAPER_DRIVE.consistency(PAPER_SEA)
    assert all(abs(v) < 1e-3 for v in diff.values()), diff
    assert PAPER_DRIVE.mode == "voltage"  # the paper's numbers imply the voltage mode
    assert 0.97 < PAPER_DRIVE.b_electrical / PAPER_SEA.b_m < 0.98  # b_m is mostly back-EMF
    assert PAPER_DRIVE.stall_force_N / PAPER_DRIVE.force_per_amp_N_per_A < PAPER_DRIVE.peak_current_A
    assert all(abs(v) < 1e-3 for v in GAIT_DRIVE.consistency(GAIT_SEA).values())


def test_voltage_mode_reproduces_eq3_force_speed_line_exactly():
    """Full voltage: the net force on the nut F_m - b_m v falls on F_max - b_m v, zero at V_max = F_max / b_m."""
    p, d = PAPER_SEA, PAPER_DRIVE
    v = np.array([0.0, 0.05, 0.1, 0.15, p.v_max])
    out, dc = _drive(d, p, p.f_max, v)
    net = out - p.b_m * v  # the rotor damping of the MJCF is b_m
    assert np.array_equal(out, np.full(len(v), p.f_max))  # no current limit acts going forward
    np.testing.assert_allclose(net, p.f_max - p.b_m * v, rtol=0, atol=1e-9)
    assert abs(net[-1]) < 1e-9
    slope = -np.polyfit(v, net, 1)[0]
    assert slope == pytest.approx(p.f_max / p.v_max, rel=1e-12)  # eq. 3: b_m = F_max / V_max
    # back-driven at -0.1 m/s the current would be (F_max + b_el 0.1) / (N/A) > 25 A: the drive holds 25 A
    out, dc = _drive(d, p, p.f_max, [-0.1])
    assert dc.log_i[0, 0] == pytest.approx(d.peak_current_A, rel=1e-12)
    assert out[0] < p.f_max and dc.log_lim[0, 0] == 1.0


def test_current_mode_reaches_the_same_corners():
    """Current mode on the same parts (plant: friction only): F_max at standstill, zero force at V_max."""
    d = PAPER_DRIVE.replace(mode="current")
    p = d.sea_params(PAPER_SEA)
    assert p.b_m == pytest.approx(PAPER_DRIVE.b_mechanical)
    v0 = d.no_load_speed_m_s
    assert v0 == pytest.approx(PAPER_SEA.v_max, rel=1e-4) and d.peak_force_N == pytest.approx(PAPER_SEA.f_max, rel=1e-4)
    out, _ = _drive(d, p, 1e6, [0.0, v0])
    net = out - p.b_m * np.array([0.0, v0])
    assert net[0] == pytest.approx(PAPER_SEA.f_max, rel=1e-4)  # the voltage-limited stall force
    assert abs(net[1]) < 1e-9 * PAPER_SEA.f_max  # the voltage limit at V_max
    # between the corners the voltage limit is the same line as the voltage mode's
    out, _ = _drive(d, p, 1e6, [0.1])
    assert out[0] - p.b_m * 0.1 == pytest.approx(PAPER_SEA.f_max - PAPER_SEA.b_m * 0.1, rel=1e-3)


def test_winding_lag_is_the_exact_first_order_response_of_the_winding():
    """Voltage mode with winding_lag, a voltage step held at v_m = 0: the mean current of sample k is
    i_ss (1 - b a^k), a = exp(-dt R / L), b = (1 - a) L / (R dt) (L di/dt = u - R i integrated over each
    sample); the nut force is b_el v_m + F/A x that current; without the lag the step is at once."""
    d = PAPER_DRIVE.replace(winding_lag=True)
    dt, tau = 1e-4, d.inductance_H / d.resistance_ohm
    a, b = math.exp(-dt / tau), (1 - math.exp(-dt / tau)) * tau / dt
    dc = DriveController(_Const(500.0), [d], [PAPER_SEA], dt, n_log=30)
    v, out, seen = np.zeros((1, len(dc.inputs))), np.zeros(1), []
    for _ in range(30):
        dc.update(v, out)
        seen.append(out[0])
    i_ss = 500.0 / d.force_per_amp_N_per_A
    k = np.arange(30)
    np.testing.assert_allclose(dc.log_i[:30, 0], i_ss * (1 - b * a**k), rtol=1e-12)
    np.testing.assert_allclose(seen, d.force_per_amp_N_per_A * dc.log_i[:30, 0], rtol=1e-12)
    assert seen[0] < 0.25 * 500.0 and abs(seen[-1] - 500.0) < 1e-4 * 500.0 and dc.log_lim[:30].sum() == 0  # ~10 tau
    out, _ = _drive(PAPER_DRIVE, PAPER_SEA, 500.0, [0.0])
    assert out[0] == 500.0  # the default: eq. 3, no lag


def test_the_bench_with_the_winding_lag_follows_the_lti_loop_with_the_winding():
    """The rig's 10 N step (PID, 2 kHz, paper's SEA) with winding_lag against the sampled LTI loop of
    eq. 5 with the winding (design.plant.winding_force_tf) and without it. Measured here: RMS 0.044 %
    of the step against 0.45 % (and 0.0086 / 0.15 % for the H-infinity 'paper' law)."""
    import control

    from seasim.design.laws import force_law
    from seasim.design.plant import force_tf, winding_force_tf
    from seasim.design.prediction import predict, sampled_force_loop
    from seasim.rig.model import load_rig
    from seasim.runtime import simulate

    p, d, rate = PAPER_SEA, PAPER_DRIVE.replace(winding_lag=True), 2000.0
    np.testing.assert_allclose(
        winding_force_tf(p, d.replace(inductance_H=0.0)).den[0][0] / p.k_s, force_tf(p).den[0][0], rtol=1e-12
    )  # L = 0: eq. 5
    law = force_law("pid", None, rate, p)
    n = int(0.15 * rate)
    F = np.r_[np.zeros(10), np.full(n - 10, 10.0)]
    dc = DriveController(law.runtime(1, np.array([p.f_max])), [d], [p], 1 / rate, ["sea"], n_log=n)
    y = simulate(load_rig(p), dc, n / rate, rate, {"F_ref": F})["sea/F_l_N"]
    rms = {}
    for name, plant in (("with", winding_force_tf(p, d)), ("without", force_tf(p))):
        pred = predict(sampled_force_loop(p, law.ss, 1, plant=control.ss(plant)), F)["F_l_N"][: len(y)]
        rms[name] = 100 * np.sqrt(np.mean((y - pred) ** 2)) / 10.0
    assert rms["with"] < 0.1 and rms["without"] > 4 * rms["with"], rms


def test_current_mode_flags_only_commands_a_limit_narrows():
    """drive_limited marks the samples where the current or voltage limit narrowed the command, not the
    ulp of an unlimited command's round trip through the current (38.5 % of 1000 random commands were
    flagged before) nor the current loop's lag."""
    d = PAPER_DRIVE.replace(mode="current")
    p = d.sea_params(PAPER_SEA)
    rng = np.random.default_rng(0)
    cmds = np.r_[rng.uniform(-100.0, 100.0, 500), [1e6, -1e6]]
    for loop_hz in (0.0, 500.0):
        dd = d.replace(current_loop_hz=loop_hz)
        dc = DriveController(_Const(0.0), [dd], [p], 1e-4, n_log=len(cmds))
        v, out = np.zeros((1, len(dc.inputs))), np.zeros(1)
        for c in cmds:
            dc.inner.value = c
            dc.update(v, out)
        assert dc.log_lim[:500].sum() == 0.0 and dc.log_lim[500:, 0].tolist() == [1.0, 1.0], loop_hz


def test_unpowered_terminal_conditions():
    p, v = PAPER_SEA, np.array([0.05, -0.05])
    out, dc = _drive(PAPER_DRIVE, p, 999.0, v, powered=False)
    assert np.array_equal(out, np.zeros(2))  # shorted: u = 0, the plant brakes with b_el
    np.testing.assert_allclose(dc.log_i[0], -PAPER_DRIVE.b_electrical * v / PAPER_DRIVE.force_per_amp_N_per_A)
    out, dc = _drive(PAPER_DRIVE.replace(terminal="open"), p, 999.0, v, powered=False)
    np.testing.assert_allclose(out, PAPER_DRIVE.b_electrical * v)  # cancels the electrical damping: no current
    assert np.allclose(dc.log_i[0], 0.0)
    slow = PAPER_DRIVE.replace(terminal="disabled")
    out, _ = _drive(slow, p, 999.0, v, powered=False)
    np.testing.assert_allclose(out, PAPER_DRIVE.b_electrical * v)  # below the supply: open
    fast = 1.5 * PAPER_DRIVE.supply_voltage_V / (PAPER_DRIVE.torque_constant_Nm_per_A / PAPER_DRIVE.screw_ratio)
    out, dc = _drive(slow, p, 999.0, [fast], powered=False)
    assert dc.log_i[0, 0] < 0  # the diodes conduct into the supply: braking


def test_thermal_model_reaches_its_steady_state():
    d = PAPER_DRIVE
    dc = DriveController(_Const(0.0), [d], [PAPER_SEA], 1.0, n_log=30000)
    dc.log_i[:, 0] = 2.0
    dc.k = 30000
    th = dc.thermal()
    rise = th["winding_temp_C"][-1, 0] - 25.0
    t = d.thermal
    r_tot = t.r_th_winding_housing_K_per_W + t.r_th_housing_ambient_K_per_W
    # steady state: rise = r_tot R(T) i^2 with R(T) = R25 (1 + alpha rise)
    expect = r_tot * d.resistance_ohm * 4.0 / (1 - r_tot * d.resistance_ohm * 4.0 * 0.00393)
    assert rise == pytest.approx(expect, rel=2e-3)
    assert d.thermal_current_A == pytest.approx(3.4, abs=0.1)  # near the data sheet's 3.17 A nominal
    assert d.continuous_limit_A == 3.17  # the data sheet's, the smaller
    assert d.replace(motor_nominal_current_A=0.0).continuous_limit_A == d.thermal_current_A


def test_sea_file_round_trip_and_bad_content(tmp_path):
    path = write_sea_file(tmp_path / "g.toml", GAIT_SEA, GAIT_DRIVE, "the gait preset")
    assert load_sea_file(path) == (GAIT_SEA, GAIT_DRIVE)
    assert resolve_sea(str(path))[1:] == (GAIT_SEA, GAIT_DRIVE)
    assert set(DRIVE_PRESETS) == {"paper", "gait"}
    bad = tmp_path / "bad.toml"
    bad.write_text(dumps_sea_file(PAPER_SEA, PAPER_DRIVE).replace("supply_voltage_V", "supply_V"))
    with pytest.raises(SeasimError, match="drive.supply_V"):
        load_sea_file(bad)
    bad.write_text(dumps_sea_file(PAPER_SEA, PAPER_DRIVE.replace(lead_m=0.004)))
    with pytest.raises(SeasimError, match="lead_m"):
        load_sea_file(bad)
    with pytest.raises(SeasimError, match="--sea"):
        resolve_sea("no_such_preset")


@pytest.mark.parametrize(
    "field,value",
    [
        ("mode", "pwm"),
        ("terminal", "floating"),
        ("resistance_ohm", 0.0),
        ("screw_efficiency", 1.2),
        ("continuous_current_A", 30.0),
    ],
)
def test_validate_names_the_bad_field(field, value):
    with pytest.raises(SeasimError, match=f"drive.{field}"):
        DriveParams(**{field: value}).validate()
    with pytest.raises(SeasimError, match="thermal.winding_temp_max_C"):
        ThermalParams(winding_temp_max_C=20.0).validate()


def test_drive_in_the_loop_is_bit_identical_until_a_limit_acts(tmp_path):
    """exo_gait for 0.02 s with and without the drive (paper SEA, voltage mode): bit for bit the same
    until the first sample at which the drive's current limit narrows a command; after it, not."""
    from seasim.scenarios import parse_options, run_scenario

    res = {}
    for flag in ("--drive", "--no-drive"):
        o = parse_options("exo_gait", ["--out", str(tmp_path / flag), "--cycles", "0.0125", "--rtf-s", "0", flag])
        r = run_scenario("exo_gait", o)
        res[flag] = np.load(tmp_path / flag / "exo_gait.npz")
        if flag == "--drive":
            m = r.metrics
            from seasim.scenarios import headline_misses

            assert headline_misses("exo_gait", m) == []  # the drive's figures are among the first printed
    on, off = res["--drive"], res["--no-drive"]
    names = ("hip_l", "knee_l", "ankle_l", "hip_r", "knee_r", "ankle_r")
    limited = np.any([on[f"{n}/drive_limited"] > 0 for n in names], axis=0)
    assert limited.any()  # the knees reach 25 A within 0.02 s
    k0 = int(np.flatnonzero(limited)[0])
    assert k0 > 50
    for n in names:
        assert np.array_equal(on[f"{n}/F_m_cmd_N"][:k0], off[f"{n}/F_m_cmd_N"][:k0]), n
        for col in ("F_m_N", "F_l_N", "x_m_m", "v_m_m_per_s", "q_rad"):  # applied one sample later
            assert np.array_equal(on[f"{n}/{col}"][: k0 + 1], off[f"{n}/{col}"][: k0 + 1]), (n, col)
    assert not all(np.array_equal(on[f"{n}/F_m_N"], off[f"{n}/F_m_N"]) for n in names)
    # the current the commands draw: without the drive the knees go past the EPOS's 25 A, with it not
    fpa, b_el = PAPER_DRIVE.force_per_amp_N_per_A, PAPER_DRIVE.b_electrical
    implied = max(np.abs(off[f"{n}/F_m_cmd_N"] - b_el * off[f"{n}/v_m_m_per_s"]).max() / fpa for n in names)
    assert implied > 1.2 * PAPER_DRIVE.peak_current_A
    assert max(np.abs(on[f"{n}/current_A"]).max() for n in names) <= PAPER_DRIVE.peak_current_A + 1e-9
    assert 0 < m["peak_current_A"] <= PAPER_DRIVE.peak_current_A + 1e-9
    assert m["winding_temp_rise_K"] >= 0 and m["copper_loss_J"] > 0 and m["rms_current_A"] > 0
