"""How to add a controller: a minimal law, registered, run in the rig's real control loop.

A controller implements :class:`seasim.runtime.Controller`; :class:`~seasim.runtime.ControllerBase`
gives every optional member its default, so a law only needs ``kind``, ``inputs``, ``n``, ``reset``
and ``update``. :func:`seasim.controllers.register` makes it a kind that :meth:`ForceLaw.runtime`
(and the ``--controller`` / ``--inner`` options built after it) can make.
"""

from __future__ import annotations

import numpy as np
import pytest

from seasim.controllers import KINDS, ControllerKind, ForceLaw, pid_runtime_ss, register, unregister
from seasim.rig.model import load_rig
from seasim.runtime import Controller, ControllerBase, simulate

RATE = 2000.0


class ProportionalForce(ControllerBase):
    """F_m = kp (F_ref - F_l), for ``n`` SEAs: the whole controller."""

    kind = "p_toy"
    inputs = ("F_ref", "F_l")

    def __init__(self, n: int, kp: float, dt: float) -> None:
        self.n, self.kp, self.dt = n, kp, dt

    def reset(self) -> None:
        pass

    def update(self, v: np.ndarray, out: np.ndarray) -> None:
        np.subtract(v[:, 0], v[:, 1], out=out)
        out *= self.kp


@pytest.fixture
def toy_kind():
    kind = register(ControllerKind("p_toy", lambda law, n, f_max: ProportionalForce(n, 2.0, 1.0 / law.rate_hz), "P"))
    yield kind
    unregister("p_toy")


def test_toy_controller_runs_in_the_rig(toy_kind):
    assert KINDS["p_toy"] is toy_kind
    law = ForceLaw("p_toy", None, RATE, pid_runtime_ss(dt=1.0 / RATE))  # ss: only for LTI predictions
    assert law.label == "P"
    ctrl = law.runtime(1)
    assert isinstance(ctrl, ProportionalForce) and isinstance(ctrl, Controller)
    assert ctrl.rate_hz == RATE and ctrl.linear_core() is None and ctrl.native_update() is None

    n = int(0.5 * RATE)
    tr = simulate(load_rig(), ctrl, n / RATE, RATE, {"F_ref": np.full(n, 10.0)}, native="auto")
    assert len(tr) == n and "Python path" in tr.meta["native"]
    F_ref, F_l, cmd = tr["sea/F_ref_N"], tr["sea/F_l_N"], tr["sea/F_m_cmd_N"]
    np.testing.assert_array_equal(cmd, 2.0 * (F_ref - F_l))  # the law, on what the controller saw
    np.testing.assert_array_equal(tr["sea/F_m_N"][1:], cmd[:-1])  # one sample of computation delay
    assert F_l[-1] == pytest.approx(10.0 * 2.0 / 3.0, rel=1e-3)  # P control: F_l -> kp / (1 + kp) F_ref


def test_unregistered_kind_is_gone(toy_kind):
    unregister("p_toy")
    assert "p_toy" not in KINDS and list(KINDS)[:2] == ["hinf", "pid"]


def test_the_design_layer_designs_only_what_it_can(toy_kind):
    """``force_law`` designs the PID and H-infinity kinds; a fixed-gain kind brings its own law (one line)."""
    from seasim.design.laws import force_law, impedance_law
    from seasim.errors import SeasimError

    with pytest.raises(SeasimError, match="controller = 'p_toy'.*fixed-gain kind brings its own law"):
        force_law("p_toy", "tuned")
    with pytest.raises(SeasimError, match="controller = 'p_toy'"):
        impedance_law("p_toy", "tuned")
    assert force_law("hinf", "tuned").kind == "hinf" and force_law("pid", None).kind == "pid"
