"""The exact fast path of the LTI predictions (issue 28): discrete_response against control.forced_response (dlsim)."""

import control
import numpy as np
import pytest

from seasim.design import design_force, design_impedance
from seasim.design.impedance import impedance_closed_loop
from seasim.design.prediction import discrete_response, predict, sampled_force_loop
from seasim.params import PAPER_SEA

TOL = 1e-12
"""Largest difference allowed, relative to the largest |output| of dlsim's response."""


@pytest.fixture(scope="module")
def laws():
    return design_force(PAPER_SEA, analyse=False), design_impedance(PAPER_SEA, analyse=False)


def _inputs(n_in, n, dt, seed=0):
    rng = np.random.default_rng(seed)
    t = np.arange(n) * dt
    u = np.zeros((n_in, n))
    u[0, n // 10 :] = 10.0  # a step
    for i in range(1, n_in):
        u[i] = 5 * np.sin(2 * np.pi * 3 * t) + rng.normal(size=n)  # disturbance: a sine in noise
    return t, u


def _rel(y, ref):
    ref = np.asarray(ref, float).reshape(y.shape)
    return float(np.max(np.abs(y - ref)) / np.max(np.abs(ref)))


def _loops(laws):
    force, imp = laws
    yield "force", sampled_force_loop(PAPER_SEA, force.runtime, 1)
    yield "force, 3 samples delay", sampled_force_loop(PAPER_SEA, force.runtime, 3)
    yield "force, perturbed plant", sampled_force_loop(PAPER_SEA.scaled(m=1.5, b=0.5, k=1.5), force.runtime, 1)
    yield "impedance", impedance_closed_loop(PAPER_SEA, imp.runtime, imp.dt, 1)


def test_discrete_response_matches_dlsim(laws):
    for name, loop in _loops(laws):
        for n in (2, 3, 1001, 6000):
            t, u = _inputs(loop.ninputs, n, loop.dt)
            ref = control.forced_response(loop, t, u).outputs
            y = discrete_response(loop, t, u)
            assert y.shape == (loop.noutputs, n)
            assert _rel(y, ref) <= TOL, (name, n, _rel(y, ref))


def test_siso_transfer_function_and_offset_time(laws):
    """A SISO transfer function (the impedance filter's kind), a time grid not starting at 0."""
    _force, imp = laws
    zd = control.c2d(control.tf([0.02, 1.0], [1.0, 30.0, 900.0]), imp.dt, "tustin")
    t, u = _inputs(1, 4000, imp.dt, seed=1)
    u = u[0] + np.cos(t)
    for tt in (t, t + 0.25):
        ref = control.forced_response(zd, tt, u).outputs
        y = discrete_response(zd, tt, u)
        assert y.shape == (1, len(tt)) and _rel(y, ref) <= TOL


def test_predict_is_forced_response(laws):
    force, _imp = laws
    loop = sampled_force_loop(PAPER_SEA, force.runtime, 1)
    t, (ref, w) = _inputs(2, 3000, loop.dt, seed=2)
    out = predict(loop, ref, w)
    res = control.forced_response(loop, t, np.vstack([ref, w]))
    assert np.array_equal(out["t_s"], t)
    for i, name in enumerate(("F_l_N", "F_m_N")):
        assert _rel(out[name], res.outputs[i]) <= TOL


def test_continuous_and_odd_grids_fall_back():
    """What the fast path does not cover goes to forced_response, same numbers."""
    g = control.ss(control.tf([1.0], [1.0, 2.0, 1.0]))
    t = np.linspace(0, 5, 501)
    u = np.sin(t)
    assert _rel(discrete_response(g, t, u), control.forced_response(g, t, u).outputs) == 0.0
    gd = control.c2d(g, 0.01)
    t2 = np.arange(0, 300) * 0.02  # every second sample of the system
    u2 = np.sin(t2)
    assert _rel(discrete_response(gd, t2, u2), control.forced_response(gd, t2, u2).outputs) == 0.0
    static = control.ss([], [], [], [[2.0]], 0.01)
    t3 = np.arange(50) * 0.01
    assert np.array_equal(discrete_response(static, t3, np.cos(t3))[0], 2 * np.cos(t3))
