"""mu bounds on textbook examples with known answers, and the LFT plants against the physical ones."""

import control
import numpy as np
import pytest

from seasim.design.impedance import free_load_plant
from seasim.design.plant import force_tf
from seasim.design.robust.mu import complex_upper, mixed_upper_curve, rank_one_real_mu
from seasim.design.robust.uncertainty import force_uncertain_plant, impedance_uncertain_plant

W = np.array([0.5, 30.0, 300.0, 3000.0])


def test_force_lft_is_eq5_at_every_parameter_set():
    up = force_uncertain_plant(pct=50)
    rng = np.random.default_rng(3)
    for delta in rng.uniform(-1, 1, (5, 3)):
        g = control.ss(*up.closed_delta(delta))
        ref = force_tf(up.sea_params(delta))
        assert np.allclose(np.squeeze(g(1j * W)), np.squeeze(ref(1j * W)), rtol=1e-9)
    p = up.sea_params([1, -1, -1])
    assert (p.m_m, p.b_m, p.k_s) == pytest.approx((105.0, 6500.0, 39450.0))


def test_impedance_lft_is_the_free_load_plant_with_load_and_environment():
    up = impedance_uncertain_plant(pct=50)
    rng = np.random.default_rng(4)
    for delta in rng.uniform(-1, 1, (5, 5)):
        g = control.ss(*up.closed_delta(delta))
        full = free_load_plant(up.sea_params(delta))
        ref = control.ss(full.A, full.B[:, :1], full.C, full.D[:, :1])
        assert np.allclose(g(1j * W), ref(1j * W), rtol=1e-7)
    lo, hi = up.sea_params([0, 0, 0, -1, -1]), up.sea_params([0, 0, 0, 1, 1])
    assert (lo.load_mass, lo.env_stiffness) == pytest.approx((0.0, 0.0), abs=1e-9)
    assert (hi.load_mass, hi.env_stiffness) == pytest.approx((20.0, 120000.0))


def test_rank_one_real_mu_matches_youngs_formula():
    """Real mu of M = a b^H is min_x sum |Re c_i + x Im c_i| (Young, Automatica 30(12), 1994); the
    mixed (D, G) upper bound is exact for rank-one matrices, the complex bound is not."""
    rng = np.random.default_rng(1)
    ms, exact = [], []
    for _ in range(3):
        a = rng.normal(size=3) + 1j * rng.normal(size=3)
        b = rng.normal(size=3) + 1j * rng.normal(size=3)
        ms.append(np.outer(a, b.conj()))
        exact.append(rank_one_real_mu(a, b))
    n = np.stack(ms, axis=2)
    blocks = [("real", 1)] * 3
    up = mixed_upper_curve(n, blocks)
    cx = mixed_upper_curve(n, blocks, use_g=False)
    assert exact == pytest.approx([1.32885, 0.21883, 3.89636], rel=1e-4)  # this seed's analytic values
    assert np.all(up >= np.array(exact) * (1 - 1e-9))  # an upper bound ...
    assert up == pytest.approx(exact, rel=2e-3)  # ... and tight
    assert np.all(cx > 1.3 * up)  # complex mu is far larger here


def test_real_mu_of_an_imaginary_scalar_is_zero():
    """Packard & Doyle (Automatica 29(1), 1993): for a real delta, 1 - m delta = 0 needs m real,
    so mu_R(2j) = 0 while the complex mu is |m| = 2."""
    n = np.array([[[2j, 2.0]]])
    up = mixed_upper_curve(n, [("real", 1)])
    assert up[0] < 1e-2 and up[1] == pytest.approx(2.0, rel=1e-3)
    assert mixed_upper_curve(n, [("real", 1)], use_g=False) == pytest.approx([2.0, 2.0], rel=1e-3)


def test_skogestad_postlethwaite_p325_with_dkpy_and_our_lmi():
    """Skogestad & Postlethwaite, Multivariable Feedback Control (2nd ed., 2005), p. 325, as
    shipped with dkpy 0.1.9 (``example_skogestad2006_p325``; its docstring: peak mu = 5.77 for
    blocks 1x1, 1x1, 2x2 complex). dkpy's LMI and our D-only LMI agree at the peak."""
    import dkpy

    ex = dkpy.example_skogestad2006_p325()
    n_sys = ex["P"].lft(ex["K"])
    omega = np.logspace(-3, 3, 31)
    blocks = [("complex", 1), ("complex", 1), ("complex", 2)]
    ours = mixed_upper_curve(n_sys(1j * omega), blocks)
    i = int(np.argmax(ours))
    theirs = complex_upper(n_sys(1j * omega[i : i + 1]), blocks)
    assert ours[i] == pytest.approx(5.7726, rel=1e-3)
    assert theirs[0] == pytest.approx(5.7726, rel=1e-3)
