"""Every registered kind and every wrapper implements :class:`seasim.runtime.Controller`."""

from __future__ import annotations

import numpy as np
import pytest

from seasim.controllers import KINDS, FaultyController, SafeController, SafetyLimits, SensorFaults
from seasim.controllers.drive import DriveController
from seasim.design.laws import force_law, impedance_law
from seasim.drive import PAPER_DRIVE
from seasim.exo import load_exo
from seasim.exo.control.cascade import ExoController
from seasim.exo.control.loops import ConditionedForceLoop, GroupedController
from seasim.params import PAPER_SEA
from seasim.runtime import Controller, ControllerBase, ControllerWrapper

RATE = 2000.0
DT = 1.0 / RATE
MEMBERS = sorted(name for name in vars(Controller) if not name.startswith("_"))


def _law(kind: str):
    return force_law(kind, "paper" if KINDS[kind].designed else None, RATE)


def _pid(n: int = 1):
    return force_law("pid", None, RATE).runtime(n, PAPER_SEA.f_max)


def _wrappers():
    k_s = PAPER_SEA.k_s
    return {
        "drive": DriveController(_pid(), [PAPER_DRIVE], [PAPER_SEA], DT),
        "safety": SafeController(_pid(), SafetyLimits.for_sea(PAPER_SEA), k_s, DT),
        "faults": FaultyController(_pid(), SensorFaults(), k_s, DT),
        "drive(safety(faults))": DriveController(
            SafeController(FaultyController(_pid(), SensorFaults(), k_s, DT), SafetyLimits.for_sea(PAPER_SEA), k_s, DT),
            [PAPER_DRIVE],
            [PAPER_SEA],
            DT,
        ),
        "conditioned": ConditionedForceLoop(_law("hinf").ss, 2, PAPER_SEA.f_max),
        "grouped": GroupedController([(_pid(), [0]), (_pid(), [1])], 2),
        "impedance": impedance_law("hinf", "paper", RATE).runtime(1),
    }


def test_the_protocol_lists_the_contract():
    assert MEMBERS == sorted(
        "kind inputs n n_states dt rate_hz v can_trip tripped reset update state_vector linear_core "
        "native_update conditioned_laws columns annotate joint_control".split()
    )


@pytest.mark.parametrize("kind", list(KINDS))
def test_every_registered_kind_is_a_controller(kind):
    ctrl = KINDS[kind].make(_law(kind), 3, PAPER_SEA.f_max)
    assert isinstance(ctrl, Controller) and isinstance(ctrl, ControllerBase)
    assert all(hasattr(ctrl, m) for m in MEMBERS)
    assert ctrl.n == 3 and ctrl.inputs == ("F_ref", "F_l") and ctrl.rate_hz == pytest.approx(RATE)
    assert ctrl.linear_core() is not None  # both paper kinds fuse into the loop
    assert not ctrl.can_trip and not ctrl.tripped and ctrl.columns(5) == {}


@pytest.mark.parametrize("name", list(_wrappers()))
def test_every_wrapper_is_a_controller(name):
    ctrl = _wrappers()[name]
    assert isinstance(ctrl, Controller), name
    assert all(hasattr(ctrl, m) for m in MEMBERS)
    out = np.zeros(ctrl.n)
    ctrl.reset()
    ctrl.update(np.zeros((ctrl.n, len(ctrl.inputs))), out)
    xs = np.zeros((ctrl.n, max(ctrl.n_states, 1)))
    ctrl.state_vector(xs[:, : ctrl.n_states])
    assert np.all(np.isfinite(out)) and isinstance(ctrl.columns(1), dict)


def test_wrappers_forward_the_optional_members():
    w = _wrappers()
    assert w["safety"].can_trip and w["drive(safety(faults))"].can_trip and not w["drive"].can_trip
    stack = w["drive(safety(faults))"]
    assert isinstance(stack, ControllerWrapper) and stack.n_states == 3
    laws = stack.conditioned_laws(np.arange(1))  # the PID's integrator, through drive, safety, faults
    assert len(laws) == 1 and laws[0][0].shape == (1, 1)
    assert len(w["grouped"].conditioned_laws(np.arange(2))) == 2
    assert w["conditioned"].conditioned_laws(np.arange(2))[0][0].shape == (2, w["conditioned"].nx)
    assert "the drive's inner controller SafeController can trip" in stack.native_update()


def test_the_exo_cascade_is_a_controller():
    import mujoco

    m, exo = load_exo(person=False)
    d = mujoco.MjData(m)
    ctrl = ExoController(m, d, exo, _pid(6), 100.0, 10.0, np.zeros(6))
    assert isinstance(ctrl, Controller) and ctrl.kind == "exo" and ctrl.dt == DT
    assert ctrl.n_states == 3 and len(ctrl.conditioned_laws(np.arange(6))) == 1
