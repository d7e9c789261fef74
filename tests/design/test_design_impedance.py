"""Impedance control (section 4, Figure 6) on the free-load SEA: rigid-body pole, the sign of Z F_l,
the achieved X_l/F_l against Z(s), sampled-data implementation and robust stability."""

import dataclasses
import math

import control
import numpy as np
import pytest

from seasim.design.analysis import is_stable
from seasim.design.impedance import (
    PAPER_IMPEDANCE,
    TUNED_IMPEDANCE,
    ImpedanceSpec,
    free_load_plant,
    impedance_analysis,
    impedance_augmented_plant,
    impedance_closed_loop,
    impedance_controller,
    impedance_tf,
)
from seasim.design.implement import impedance_sampled_passes
from seasim.design.pipeline import design_impedance
from seasim.design.synthesis import synthesize
from seasim.design.weights import PAPER_WEIGHTS, TUNED_IMPEDANCE_WEIGHTS
from seasim.errors import SeasimError
from seasim.params import PAPER_SEA


@pytest.fixture(scope="module")
def tuned():
    return design_impedance(PAPER_SEA, "tuned", 10000, analyse=False)


@pytest.fixture(scope="module")
def paper():
    return design_impedance(PAPER_SEA, "paper", 10000, analyse=False)


def test_free_load_has_a_rigid_body_pole():
    p = np.sort(np.abs(free_load_plant(PAPER_SEA).poles()))
    assert p[0] < 1e-9 and p[1] > 100.0  # s = 0, then the load resonance (123 rad/s for 5.3 kg)


def test_rigid_body_pole_breaks_hinfsyn_without_the_disturbance_channel():
    """With no input-disturbance channel (w_d = 0) and k_e -> 0, assumption A4 fails in slycot; the small
    design environment stiffness (1000 N/m) removes the jw-axis pole and synthesis works."""
    w0 = TUNED_IMPEDANCE_WEIGHTS.replace(w_d=0.0)
    rigid = dataclasses.replace(TUNED_IMPEDANCE, design_env_stiffness=1e-300)
    with pytest.raises(Exception) as err:
        control.hinfsyn(impedance_augmented_plant(PAPER_SEA, w0, rigid), 1, 1)
    assert "full row rank" in str(err.value)
    res = synthesize(impedance_augmented_plant(PAPER_SEA, w0, TUNED_IMPEDANCE), method="hinfsyn")
    assert res.gamma < 1.0


def test_paper_sign_puts_a_rhp_zero_in_the_impedance_plant():
    """x_ref + Z F_l with F_l the spring force on the load: G_imp has the zero of m_L s^2 - B_v s - (K_v - k_e),
    (B_v + sqrt(B_v^2 + 4 m_L (K_v - k_e)))/(2 m_L) = 235.9 rad/s for m_L = 5.3 kg, k_e = 1000 N/m."""

    def zeros(spec):
        P = impedance_augmented_plant(PAPER_SEA, PAPER_WEIGHTS, spec)
        g = control.minreal(control.ss(P.A, P.B[:, 2:3], P.C[2:3, :], P.D[2:3, 2:3]), verbose=False)
        return g.zeros()  # of the minimal u -> e map (the weights' states are not in it)

    ml, bv, kv, ke = 5.3, 1000.0, 60000.0, 1000.0
    expected = (bv + math.sqrt(bv**2 + 4 * ml * (kv - ke))) / (2 * ml)
    rhp = [z for z in zeros(PAPER_IMPEDANCE) if z.real > 0]
    # rel 1e-4: zeros of a realisation with modes from 1e-3 to 1e7 rad/s are accurate to ~1e-5
    assert len(rhp) == 1 and rhp[0].real == pytest.approx(expected, rel=1e-4) and abs(rhp[0].imag) < 1e-6
    assert not [z for z in zeros(TUNED_IMPEDANCE) if z.real > 0]


@pytest.mark.parametrize("which", ["paper", "tuned"])
def test_nominal_free_load_loop_is_stable(which, request):
    d = request.getfixturevalue(which)
    assert d.gamma < 1.0
    assert is_stable(impedance_closed_loop(PAPER_SEA, impedance_controller(d.k_full, d.spec)))
    assert is_stable(impedance_closed_loop(PAPER_SEA, d.runtime, d.dt, delay_samples=1))


def test_tuned_follows_Z_within_3_dB_up_to_30_rad_s(tuned):
    """Achieved X_l/F_l (response to a force on the load, free load, continuous design) within 3 dB of
    |Z| and 30 deg of the phase of -Z (tuned reads F_l with sigma = -1) from 0.1 to 30 rad/s.
    Measured: holds up to 32.8 rad/s (Z's corner K_v/B_v is 60 rad/s)."""
    cl = impedance_closed_loop(PAPER_SEA, impedance_controller(tuned.k_full, tuned.spec))
    w = np.logspace(-1, math.log10(30.0), 200)
    h = cl(1j * w)
    ratio = h[0, 1] / h[1, 1] / (tuned.spec.z_sign * np.squeeze(impedance_tf(tuned.spec)(1j * w)))
    assert np.max(np.abs(20 * np.log10(np.abs(ratio)))) <= 3.0
    assert np.max(np.abs(np.angle(ratio, deg=True))) <= 30.0
    # and it does fail beyond: at 100 rad/s the error exceeds 3 dB or 30 deg (the test can fail)
    h100 = cl(100j)
    r100 = h100[0, 1] / h100[1, 1] / (-impedance_tf(tuned.spec)(100j))
    assert abs(20 * np.log10(abs(r100))) > 3.0 or abs(np.angle(r100, deg=True)) > 30.0


def test_paper_weights_do_not_render_Z(paper):
    """Table 1 (in mm) asks for ~2 rad/s of bandwidth: |K(0)| is far below the ~3.4 K_v needed, so X_l/F_l
    is off by more than 3 dB already at 0.1 rad/s (measured +10.7 dB)."""
    a = impedance_analysis(
        PAPER_SEA, impedance_controller(paper.k_full, paper.spec), paper.spec, PAPER_WEIGHTS, robustness=False
    )
    assert a["stable"] and a["weights_met"]
    assert a["z_fit_rad_s"] == 0.0


def test_sampled_impedance_loop_within_tolerance(tuned):
    ref = impedance_analysis(
        PAPER_SEA, impedance_controller(tuned.k_full, tuned.spec), tuned.spec, None, robustness=False
    )
    got = impedance_analysis(PAPER_SEA, tuned.runtime, tuned.spec, None, tuned.dt, 1, robustness=False)
    assert impedance_sampled_passes(ref, got)
    assert got["z_fit_rad_s"] == pytest.approx(ref["z_fit_rad_s"], rel=0.05)


def test_robust_stability_findings(tuned):
    """Robust stability over +-50 % (m_m, b_m, K_s) and load masses, as documented in docs/design.md:
    the tuned design phase-stabilises the lightly damped load resonance of its 5 kg design load and is
    stable only near it (and at 2 of 8 corners). The report agrees with a direct pole check."""
    k = impedance_controller(tuned.k_full, tuned.spec)
    a = impedance_analysis(PAPER_SEA, k, tuned.spec, None)
    assert a["load_masses_stable"] == {"0": False, "1": False, "5": True, "10": False, "20": False}
    assert sorted(a["corners_unstable"]) == sorted(["m-b-k-", "m-b-k+", "m-b+k-", "m+b-k-", "m+b-k+", "m+b+k-"])
    assert not is_stable(impedance_closed_loop(PAPER_SEA.scaled(m=0.5, b=0.5, k=0.5), k))
    assert is_stable(impedance_closed_loop(PAPER_SEA.scaled(m=1.5, b=1.5, k=1.5), k))


def test_impedance_runtime_inputs_and_bad_spec(tuned):
    k = tuned.runtime
    assert list(k.input_labels) == ["x_ref", "x_l", "F_l"] and list(k.output_labels) == ["F_m"]
    assert k.dt == pytest.approx(1e-4, rel=1e-12)
    # x_ref and x_l enter with opposite signs (e = x_ref - x_l + ...)
    assert np.allclose(k.D[0, 0], -k.D[0, 1], rtol=1e-12)
    with pytest.raises(SeasimError) as err:
        ImpedanceSpec(z_sign=2).validate()
    assert err.value.field == "ImpedanceSpec.z_sign"
    with pytest.raises(SeasimError) as err:
        ImpedanceSpec(k_v=-1.0).validate()
    assert err.value.field == "ImpedanceSpec.k_v"


def test_order_4_loses_the_margin_at_the_load_resonance(tuned):
    """Why the tuned impedance controller keeps 5 states: at order 4 bandwidth, overshoot and Z fit
    still pass, but the peak sensitivity at the load resonance (123 rad/s) jumps from 1.45 to ~12
    (gain margin 0.8 dB): only the ||S||inf criterion catches it."""
    from seasim.design.implement import discretize, reduce_controller

    ref = impedance_analysis(
        PAPER_SEA, impedance_controller(tuned.k_full, tuned.spec), tuned.spec, None, robustness=False
    )
    assert tuned.order_reduced == 5
    k4 = impedance_controller(discretize(reduce_controller(tuned.k_full, 4), tuned.dt), tuned.spec, tuned.dt)
    got = impedance_analysis(PAPER_SEA, k4, tuned.spec, None, tuned.dt, 1, robustness=False)
    assert got["stable"] and abs(got["bandwidth_rad_s"] / ref["bandwidth_rad_s"] - 1) < 0.05
    assert got["hinf_norm_S"] > 5 * ref["hinf_norm_S"] and got["gain_margin_db"] < 2.0
    assert not impedance_sampled_passes(ref, got)
