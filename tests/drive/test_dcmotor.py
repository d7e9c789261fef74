"""Issue 26: MuJoCo's own DC motor (``set_to_dcmotor``, MuJoCo 4.2) against seasim's drive.

The ``dcmotor`` actuator kind is the drive's equivalent circuit at the nut
(:func:`seasim.drive.dcmotor.native_dcmotor`, docs/drive.md section 5). Each test runs the native
motor and seasim's drive on the same input and states the agreement; where they cannot agree the
test pins the measured figure and names the cause.
"""

from __future__ import annotations

import math

import mujoco
import numpy as np
import pytest

from seasim.controllers.drive import DriveController
from seasim.design.laws import force_law
from seasim.drive import GAIT_DRIVE, PAPER_DRIVE
from seasim.drive.dcmotor import native_dcmotor
from seasim.model import names, register_actuator
from seasim.model.actuators import ACTUATOR_KINDS, dcmotor_kind
from seasim.params import GAIT_SEA, PAPER_SEA
from seasim.rig.model import RigOptions, load_rig
from seasim.runtime import SEAChannels, simulate
from seasim.runtime.protocol import ControllerBase

CASES = [("paper", PAPER_SEA, PAPER_DRIVE), ("gait", GAIT_SEA, GAIT_DRIVE)]


def _rotor(model: mujoco.MjModel) -> tuple[int, int, float]:
    a = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_ACTUATOR, names.MOTOR)
    j = model.actuator_trnid[a, 0]
    return a, int(model.jnt_dofadr[j]), float(model.actuator_gear[a, 0])


@pytest.mark.parametrize("label,sea,drive", CASES, ids=[c[0] for c in CASES])
def test_the_force_speed_line_is_the_drives(label, sea, drive):
    """F at the nut = F_m - b_m v (b_m = F_max / V_max) on the native motor; F_m - b_el v its own part."""
    m_ideal, m_dc = (load_rig(sea, RigOptions(actuator=k)) for k in ("motor", "dcmotor"))
    assert m_dc.actuator_dyntype[0] == mujoco.mjtDyn.mjDYN_DCMOTOR and m_dc.na == 0
    worst = 0.0
    for v in np.linspace(-sea.v_max, 2 * sea.v_max, 7):
        for u_frac in (1.0, 0.3, -1.0):
            f = []
            for model in (m_ideal, m_dc):
                a, dof, c = _rotor(model)
                d = mujoco.MjData(model)
                d.qvel[dof] = v / c
                d.ctrl[a] = u_frac * sea.f_max
                mujoco.mj_forward(model, d)
                f.append((d.qfrc_actuator[dof] - model.dof_damping[dof] * d.qvel[dof]) / c)
                if model is m_dc:
                    # the native motor's own force: seasim's F_em = F_stall u / U - b_el v
                    want = u_frac * sea.f_max - drive.b_electrical * v
                    assert d.actuator_force[a] == pytest.approx(want, rel=1e-12, abs=1e-9 * sea.f_max)
            line = u_frac * sea.f_max - sea.b_m * v
            assert f[1] == pytest.approx(line, rel=1e-9, abs=1e-9 * sea.f_max)
            worst = max(worst, abs(f[1] - f[0]) / sea.f_max)
    assert worst < 1e-12
    # the line's zero at full voltage is V_max = F_max / b_m (eq. 3)
    assert sea.f_max / sea.b_m == pytest.approx(sea.v_max, rel=1e-12)


@pytest.mark.parametrize("label,sea,drive", CASES, ids=[c[0] for c in CASES])
def test_the_stall_current_at_2600_N(label, sea, drive):
    """Equivalent circuit: the seasim figure (paper 22.87 A) to 1e-12. MuJoCo's motor with the data
    sheet's own constants cannot agree: it has one K and no screw efficiency."""
    kind = dcmotor_kind(drive, name="dcmotor_stall")
    model = load_rig(sea, RigOptions(actuator="dcmotor"))
    a, dof, c = _rotor(model)
    d = mujoco.MjData(model)
    d.ctrl[a] = 2600.0
    mujoco.mj_forward(model, d)
    nat = native_dcmotor(drive)
    i_native = d.actuator_force[a] / nat.motorconst[0] * nat.current_A_per_unit
    i_seasim = 2600.0 / drive.force_per_amp_N_per_A
    assert i_native == pytest.approx(i_seasim, rel=1e-12)
    if label == "paper":
        assert i_seasim == pytest.approx(22.87, abs=0.01)
    assert kind.name == "dcmotor_stall"
    # the data sheet's constants (k_t, R) with the screw as the gear: MuJoCo's motor lives in the
    # transmission's (nut's) space, K = k_t / c in N/A and V s/m, F = K i: no eta
    kt, R = drive.torque_constant_Nm_per_A / drive.screw_ratio, drive.resistance_ohm
    for mc, want in (([kt, kt], -0.100), ([drive.screw_efficiency * kt, kt], 1 / math.sqrt(0.9) * 0.9 - 1)):
        spec = mujoco.MjSpec()
        body = spec.worldbody.add_body()
        body.add_joint(name="j")
        body.add_geom(size=[0.05, 0, 0])
        act = spec.add_actuator(name="m", target="j", trntype=mujoco.mjtTrn.mjTRN_JOINT)
        act.set_to_dcmotor(motorconst=mc, resistance=R)
        act.gear = [drive.screw_ratio, 0, 0, 0, 0, 0]
        mm = spec.compile()
        dd = mujoco.MjData(mm)
        K = mm.actuator_gainprm[0, 1]  # sqrt(K_t K_e)
        dd.ctrl[0] = 2600.0 * R / K  # the voltage that makes 2600 N at standstill
        mujoco.mj_forward(mm, dd)
        assert dd.actuator_force[0] == pytest.approx(2600.0, rel=1e-12)
        i_raw = dd.ctrl[0] / R
        # [k_t, k_t]: -10.0 % (= eta - 1); [eta k_t, k_t]: K = sqrt(eta) k_t, -5.1 %
        assert i_raw / i_seasim - 1 == pytest.approx(want, abs=1e-9)


class _Held(ControllerBase):
    """A constant force command (the drive's inner controller in the tests)."""

    kind = "held"
    inputs = ("F_l",)

    def __init__(self, value: float, dt: float) -> None:
        self.value, self.dt, self.n = value, dt, 1

    def reset(self) -> None:
        pass

    def update(self, v: np.ndarray, out: np.ndarray) -> None:
        out[:] = self.value


@pytest.mark.parametrize("label,sea,drive", CASES, ids=[c[0] for c in CASES])
def test_the_current_follows_the_winding_lag(label, sea, drive):
    """A held 200 N voltage step on the rig: the native current state against seasim's winding lag
    (DriveController, winding_lag) fed the same nut speeds; and the applied forces' difference."""
    drive = drive.replace(winding_lag=True)
    kind = register_actuator(dcmotor_kind(drive, name="dcmotor_lag"))
    try:
        model = load_rig(sea, RigOptions(actuator=kind.name))
    finally:
        ACTUATOR_KINDS.pop(kind.name)
    assert model.na == 1
    a, dof, c = _rotor(model)
    nat = native_dcmotor(drive)
    tau = drive.inductance_H / drive.resistance_ohm
    assert model.actuator_dynprm[a, 0] == pytest.approx(tau, rel=1e-15)
    dt = model.opt.timestep
    dc = DriveController(_Held(200.0, dt), [drive], [sea], dt)
    d = mujoco.MjData(model)
    d.ctrl[a] = 200.0
    i_nat, i_sea, f_nat, f_sea = [], [], [], []
    out = np.zeros(1)
    for _ in range(200):
        v = float(d.qvel[dof]) * c  # the nut speed the coming step holds
        dc.update(np.array([[0.0, v]]), out)
        mujoco.mj_step(model, d)
        i_nat.append(d.act[0] * nat.current_A_per_unit)
        i_sea.append(dc.i_end[0])
        f_nat.append(d.actuator_force[a])
        f_sea.append(out[0] - drive.b_electrical * v)
    i_nat, i_sea = np.array(i_nat), np.array(i_sea)
    assert np.max(np.abs(i_nat - i_sea)) < 1e-9 * np.max(np.abs(i_sea))
    # the analytic first-order step at standstill: the first sample's current (v = 0 before it)
    i_ss = 200.0 / drive.force_per_amp_N_per_A
    assert i_nat[0] == pytest.approx(i_ss * (1 - math.exp(-dt / tau)), rel=1e-12)
    # the force: MuJoCo applies the step's end current K i(t + dt), seasim the sample's mean
    rel = abs(f_nat[0] / f_sea[0] - 1)
    want = (1 - math.exp(-dt / tau)) / (1 - (1 - math.exp(-dt / tau)) * tau / dt) - 1
    assert rel == pytest.approx(want, rel=1e-9)
    assert rel > 0.5  # paper: +60.5 % in the first sample (dt / tau = 0.34)


def test_winding_temperature_over_60_s_of_exo_gait():
    """The paper SEA's left-hip current of one exo_gait cycle (drive on, 10 kHz) repeated for 60 s:
    MuJoCo's one thermal node against seasim's two-node model. They cannot agree to 1 %: the
    native model has no housing node (figures in docs/drive.md section 5)."""
    from seasim.scenarios.exo_gait import ExoGaitOptions, run

    trace = run(ExoGaitOptions(cycles=1, rtf_s=0)).traces["exo_gait"]
    cycle = np.asarray(trace["hip_l/current_A"], float)
    dt = 1e-4
    n = int(round(60.0 / dt))
    i = np.resize(cycle, n)
    drive = PAPER_DRIVE
    # seasim: the drive's own thermal integration of the logged current
    dc = DriveController(_Held(0.0, dt), [drive], [PAPER_SEA], dt, n_log=n)
    dc.log_i[:, 0] = i
    dc.k = n
    T_sea = dc.thermal()["winding_temp_C"][:, 0]
    rise_sea = T_sea[-1] - 25.0
    rises = {}
    for housing_at_ambient in (True, False):
        nat = native_dcmotor(drive, thermal=True, housing_at_ambient=housing_at_ambient)
        spec = mujoco.MjSpec()
        spec.option.timestep = dt
        body = spec.worldbody.add_body()
        body.add_joint(name="j")
        body.add_geom(size=[0.05, 0, 0])
        act = spec.add_actuator(name="m", target="j", trntype=mujoco.mjtTrn.mjTRN_JOINT)
        act.set_to_dcmotor(**nat.kwargs())
        act.gear = [drive.screw_ratio, 0, 0, 0, 0, 0]
        model = spec.compile()
        d = mujoco.MjData(model)
        R0, alpha, T0, Ta = nat.resistance, nat.thermal[3], nat.thermal[4], nat.thermal[5]
        i_units = i / nat.current_A_per_unit
        for k in range(n):  # the rotor held; the voltage that makes the logged current at R(T)
            d.ctrl[0] = i_units[k] * R0 * (1 + alpha * (d.act[0] + Ta - T0))
            mujoco.mj_step(model, d)
            d.qvel[0] = 0.0
        rises[housing_at_ambient] = float(d.act[0])
    # the equivalent circuit's node is the data sheet's: the same one-node Euler sequence by hand
    th = drive.thermal
    T = 0.0
    cw = th.winding_capacity_J_per_K
    p = drive.resistance_ohm * i * i
    for k in range(n):
        T += dt * (p[k] * (1 + 0.00393 * T) - T / th.r_th_winding_housing_K_per_W) / cw
    assert rises[True] == pytest.approx(T, rel=1e-9)
    d_ambient = rises[True] / rise_sea - 1
    d_series = rises[False] / rise_sea - 1
    print(
        f"rise seasim {rise_sea:.3f} K, native {rises[True]:.3f} K ({100 * d_ambient:+.2f} %), "
        f"series {rises[False]:.3f} K ({100 * d_series:+.2f} %)"
    )
    # measured (paper, left hip, its first cycle's 12.3 A RMS repeated, 60 s): two-node 627.4 K (far
    # past the 130 K limit: the paper SEA is infeasible, docs/drive.md section 3); one node on an
    # ambient housing -3.93 %, one node through R_th1 + R_th2 with C_w +73.3 %
    assert rise_sea == pytest.approx(627.4, abs=0.1)
    assert d_ambient == pytest.approx(-0.0393, abs=5e-4)
    assert d_series == pytest.approx(0.733, abs=5e-3)


@pytest.mark.parametrize("label,sea,drive", CASES, ids=[c[0] for c in CASES])
def test_the_native_kind_gives_the_same_traces(label, sea, drive):
    """The paper's PID through the rig, 0.5 s: the dcmotor kind (back-EMF in MuJoCo's motor) and the
    default kind (b_m on the rotor hinge) give the same force trace."""
    law = force_law("pid", None, 2000.0)
    runs = []
    for kind in ("motor", "dcmotor"):
        model = load_rig(sea, RigOptions(actuator=kind))
        ch = SEAChannels.from_model(model)
        assert ch.f_max[0] == sea.f_max
        ctrl = law.runtime(ch.n, ch.f_max)
        runs.append(simulate(model, ctrl, 0.5, law.rate_hz, {"F_ref": np.full(1000, 10.0)}, channels=ch))
    a, b = (r["sea/F_l_N"] for r in runs)
    assert np.max(np.abs(a - b)) < 1e-9 * np.max(np.abs(a))
