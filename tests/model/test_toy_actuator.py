"""How to add an actuator kind (docs/architecture.md): a toy one, defined and registered in this file alone.

The toy kind is a motor whose force follows the command through a first-order lag (a drive's current
loop, time constant TAU): MuJoCo's ``filterexact`` actuator dynamics. The bench built with it compiles,
the runtime finds its motor as it finds the default one, its force follows the exact first-order step,
and the paper's PID closes the loop through it in the real control callback.
"""

from __future__ import annotations

import math

import mujoco
import numpy as np
import pytest

from seasim.design.laws import force_law
from seasim.errors import SeasimError
from seasim.model import ACTUATOR_KINDS, ActuatorKind, names, register_actuator
from seasim.params import PAPER_SEA, SEAParams
from seasim.rig.model import RigOptions, load_rig
from seasim.runtime import SEAChannels, simulate

TAU = 2e-3
"""Current-loop time constant of the toy drive, s."""


def add_lagged_motor(spec: mujoco.MjSpec, p: SEAParams, prefix: str = "") -> mujoco.MjsActuator:
    """F_m follows the command through 1 / (TAU s + 1): a motor with exact first-order dynamics."""
    act = spec.add_actuator(
        default=spec.find_default("motor"),
        name=prefix + names.MOTOR,
        target=prefix + names.MOTOR_JOINT,
        trntype=mujoco.mjtTrn.mjTRN_JOINT,
    )
    act.set_to_motor()
    act.dyntype = mujoco.mjtDyn.mjDYN_FILTEREXACT
    act.dynprm[0] = TAU
    act.gear[0] = p.screw_ratio
    act.ctrlrange = [-p.f_max, p.f_max]
    return act


LAGGED = ActuatorKind("motor_lag", "motor force through a first-order current-loop lag (toy)", add_lagged_motor)


@pytest.fixture
def lagged():
    register_actuator(LAGGED)
    yield LAGGED
    ACTUATOR_KINDS.pop(LAGGED.name)


def test_the_lagged_motor_follows_the_exact_first_order_step(lagged):
    model = load_rig(PAPER_SEA, RigOptions(actuator="motor_lag"))
    assert model.na == 1 and load_rig(PAPER_SEA).na == 0  # the default kind has no actuator state
    ch = SEAChannels.from_model(model)  # found by name, F_max from the control range
    assert ch.f_max[0] == PAPER_SEA.f_max
    data = mujoco.MjData(model)
    data.ctrl[ch.motor_ids[0]] = 100.0
    n = 50
    got = []
    for _ in range(n):
        mujoco.mj_step(model, data)
        got.append(float(data.actuator_force[ch.motor_ids[0]]))
    k = np.arange(1, n + 1)
    want = 100.0 * (1.0 - np.exp(-k * model.opt.timestep / TAU))
    # actuator_force is read after the step that advanced act: F_k = 100 (1 - e^(-k dt / TAU)), but the
    # force of step k was computed from act before that step's update, so it lags one step
    np.testing.assert_allclose(got[1:], want[:-1], rtol=1e-9)
    assert math.isclose(got[0], 0.0, abs_tol=1e-12)


def test_the_paper_pid_closes_the_loop_through_the_lagged_motor(lagged):
    law = force_law("pid", None, 2000.0)
    ideal, lag = (load_rig(PAPER_SEA, RigOptions(actuator=a)) for a in ("motor", "motor_lag"))
    runs = []
    for model in (ideal, lag):
        ch = SEAChannels.from_model(model)
        ctrl = law.runtime(ch.n, ch.f_max)
        runs.append(simulate(model, ctrl, 0.5, law.rate_hz, {"F_ref": np.full(1000, 10.0)}, channels=ch))
    F_ideal, F_lag = (r["sea/F_l_N"] for r in runs)
    assert abs(F_lag[-1] - 10.0) < 0.2 and abs(F_ideal[-1] - 10.0) < 0.2  # integral action: both settle
    assert np.max(np.abs(F_lag - F_ideal)) > 0.05  # the lag is felt (not the same run twice)


def test_an_unknown_or_taken_kind_is_our_error(lagged):
    with pytest.raises(SeasimError, match="actuator"):
        RigOptions(actuator="hydraulic").validate()
    with pytest.raises(SeasimError, match="not yet registered"):
        register_actuator(LAGGED)


def test_the_exo_and_an_imported_robot_take_the_kind_too(lagged):
    """The same registration drives every SEA of the shipped exo (ExoOptions.actuator, the robot builder's)."""
    from seasim.exo import load_exo

    model, exo = load_exo(person=False, actuator="motor_lag")
    ch = SEAChannels.from_model(model, exo.names, exo.prefixes)
    assert model.na == ch.n == 6
    assert all(model.actuator_dyntype[i] == mujoco.mjtDyn.mjDYN_FILTEREXACT for i in ch.motor_ids)
    assert load_exo(person=False)[0].na == 0
