"""Drive-conditioned anti-windup (seasim.controllers.windup): the force law's state follows the command
the drive delivers.

A 300 N step on the rig behind the paper's drive with a 4 A peak current (455 N at the nut): the
current limit, not F_max, holds the command for about 130 ms. Conditioned on +-F_max only, the law
winds up and overshoots once the drive lets go; conditioned on the drive's command it does not. The
same step with a drive that never limits (400 A) gives bit-for-bit the same run either way (no cause,
no effect), and the native loop reproduces the conditioned run, its logged states included.
"""

import dataclasses

import mujoco
import numpy as np
import pytest

from seasim.controllers.drive import DriveController
from seasim.controllers.pid import PIDController
from seasim.controllers.windup import DriveConditioning, conditioned_laws
from seasim.design.laws import force_law
from seasim.drive import PAPER_DRIVE
from seasim.exo import load_exo
from seasim.exo.control.cascade import ExoController
from seasim.exo.control.loops import ConditionedForceLoop, force_loops
from seasim.native.build import find_compiler
from seasim.params import PAPER_SEA
from seasim.rig.model import load_rig
from seasim.runtime import LinearController, SEAChannels, simulate

RATE = 2000.0
STEP_N = 300.0
F_REF = np.r_[np.zeros(10), np.full(500, STEP_N)]
LOW = dataclasses.replace(PAPER_DRIVE, peak_current_A=4.0, continuous_current_A=4.0)
"""The paper's drive with a 4 A peak current: 455 N at the nut, above the step's 300 N at rest."""
AMPLE = dataclasses.replace(PAPER_DRIVE, peak_current_A=400.0)
"""A drive whose current limit never binds (45 kN at the nut, beyond even the PID's derivative kick)."""


@pytest.fixture(scope="module")
def hinf_law():
    return force_law("hinf", "tuned", RATE, PAPER_SEA)


def _law(kind, law):
    if kind == "hinf":
        return ConditionedForceLoop(law.ss, 1, [PAPER_SEA.f_max])
    return PIDController(1, 1 / RATE, PAPER_SEA.f_max)


def _step(kind, law, drive, condition):
    dc = DriveController(
        _law(kind, law), [drive], [PAPER_SEA], 1 / RATE, ["sea"], n_log=len(F_REF), condition=condition
    )
    tr = simulate(load_rig(), dc, len(F_REF) / RATE, RATE, {"F_ref": F_REF}, native="off", log_states=True)
    tr.columns.update(dc.columns(len(tr)))
    return tr


def _after_release(tr):
    """Peak F_l after the drive last limited the command, and the time F_l last left +-5 % of the step."""
    lim = np.flatnonzero(tr["sea/drive_limited"])
    F_l = tr["sea/F_l_N"]
    out = np.flatnonzero(np.abs(F_l - STEP_N) > 0.05 * STEP_N)
    return float(F_l[lim.max() + 1 :].max()), float(tr.t[out.max() + 1])


@pytest.mark.parametrize("kind", ["hinf", "pid"])
def test_conditioning_on_the_drive_removes_the_windup(kind, hinf_law):
    plain, conditioned = _step(kind, hinf_law, LOW, False), _step(kind, hinf_law, LOW, True)
    assert plain["sea/drive_limited"][10:60].all() and conditioned["sea/drive_limited"][10:60].all()
    peak_plain, settle_plain = _after_release(plain)
    peak_cond, settle_cond = _after_release(conditioned)
    # conditioned on +-F_max: 12.6 % (H-inf) / 14.6 % (PID) overshoot once the drive lets go; on the drive: 3.0 / 6.8 %
    assert peak_plain > 1.10 * STEP_N
    assert peak_cond - STEP_N < 0.5 * (peak_plain - STEP_N)
    if kind == "hinf":  # and it settles (5 %) 47 ms sooner
        assert settle_cond < settle_plain - 0.03


@pytest.mark.parametrize("kind", ["hinf", "pid"])
def test_no_drive_limit_no_change(kind, hinf_law):
    a, b = _step(kind, hinf_law, AMPLE, False), _step(kind, hinf_law, AMPLE, True)
    assert not a["sea/drive_limited"].any()
    assert a["sea/F_m_cmd_N"].max() >= PAPER_SEA.f_max  # the law still meets its own limit
    for name in a.columns:
        np.testing.assert_array_equal(a[name], b[name], err_msg=name)


def test_the_laws_are_found_through_the_wrappers(hinf_law):
    m, exo = load_exo()
    d = mujoco.MjData(m)
    ch = SEAChannels.from_model(m, names=exo.names, prefixes=exo.prefixes)
    inner, _ = force_loops(exo, "hinf", "tuned", RATE, True)  # one Hanus law per distinct SEA
    ctrl = ExoController(m, d, exo, inner, 200.0, 5.0, np.zeros((1, 6)), f_max=ch.f_max)
    cond = DriveConditioning(ctrl, 6)
    assert cond.covered.all() and sorted(np.concatenate([s for _, _, s, _ in cond.laws]).tolist()) == list(range(6))
    np.testing.assert_array_equal(cond.a, ch.f_max)
    lin = LinearController(hinf_law.ss, ("F_ref", "F_l"), 1)  # no anti-windup of its own: left alone
    assert conditioned_laws(lin, [0]) == []
    assert DriveController(lin, [LOW], [PAPER_SEA], 1 / RATE, condition=True).cond is None
    assert DriveController(PIDController(1, 1 / RATE, PAPER_SEA.f_max), [LOW], [PAPER_SEA], 1 / RATE).cond is None


@pytest.mark.skipif(find_compiler() is None, reason="no C compiler on PATH")
def test_native_exo_conditioning_and_state_log():
    """Hanus laws inside the exo cascade, conditioned in C, with the loop's state log: equal to 1e-12."""
    runs = []
    for native in ("off", "on"):
        m, exo = load_exo()
        d = mujoco.MjData(m)
        ch = SEAChannels.from_model(m, names=exo.names, prefixes=exo.prefixes)
        mujoco.mj_forward(m, d)
        q0 = np.array([d.sensor(p + "joint_pos").data[0] for p in exo.prefixes])
        n = 60
        t = np.arange(n) / 10000.0
        inner, _ = force_loops(exo, "hinf", "tuned", 10000.0, True)
        ctrl = ExoController(
            m, d, exo, inner, 200.0, 5.0, q0[None] + 0.3 * np.sin(2 * np.pi * 3 * t)[:, None], f_max=ch.f_max, n_log=n
        )
        tight = dataclasses.replace(PAPER_DRIVE, peak_current_A=8.0, continuous_current_A=4.0)
        dc = DriveController(
            ctrl, [tight] * 6, [mt.params for mt in exo.mounts], 1e-4, ch.names, n_log=n, condition=True
        )
        tr = simulate(m, dc, n * 1e-4, 10000.0, {}, channels=ch, data=d, native=native, log_states=True)
        tr.columns.update(dc.columns(len(tr)))
        runs.append(tr)
    a, b = runs
    assert b.meta["native"] == "native on"
    assert np.mean([a[c].mean() for c in a.columns if c.endswith("/drive_limited")]) > 0.05
    states = [c for c in a.columns if "/ctrl_x" in c]
    assert states
    for name in a.columns:
        scale = np.nanmax(np.abs(a[name]))
        assert np.nanmax(np.abs(a[name] - b[name])) <= 1e-12 * scale if scale > 0 else np.array_equal(a[name], b[name])


@pytest.mark.skipif(find_compiler() is None, reason="no C compiler on PATH")
def test_native_rig_pid_conditioning_and_state_log():
    """A PID as the drive's own inner law (an ``sl_group``), conditioned in C: equal to 1e-12, and not the
    unconditioned run."""
    runs = {}
    for native, condition in (("off", True), ("on", True), ("off", False)):
        dc = DriveController(
            PIDController(1, 1 / RATE, PAPER_SEA.f_max),
            [LOW],
            [PAPER_SEA],
            1 / RATE,
            ["sea"],
            n_log=len(F_REF),
            condition=condition,
        )
        tr = simulate(load_rig(), dc, 0.1, RATE, {"F_ref": F_REF}, native=native, log_states=True)
        tr.columns.update(dc.columns(len(tr)))
        runs[native, condition] = tr
    a, b, plain = runs["off", True], runs["on", True], runs["off", False]
    assert b.meta["native"] == "native on"
    for name in a.columns:
        scale = np.nanmax(np.abs(a[name]))
        assert np.nanmax(np.abs(a[name] - b[name])) <= 1e-12 * scale if scale > 0 else np.array_equal(a[name], b[name])
    assert np.abs(a["sea/ctrl_x0"] - plain["sea/ctrl_x0"]).max() > 1.0  # the integrator was conditioned
