"""Synthesis: gamma of eq. 7 vs mixsyn, the sign convention, stability over the corners, weight bounds,
the bisection fallback and infeasible weights."""

import control
import numpy as np
import pytest

import seasim.design.synthesis as synthesis
from seasim.design.analysis import corners, is_stable, loop_functions, weight_check
from seasim.design.pipeline import design_force, force_controller_from_plant
from seasim.design.plant import augw_plant, force_tf, paper_augmented_plant, sea_state_space
from seasim.design.synthesis import InfeasibleDesign, closed_loop, fixed_gamma, synthesize
from seasim.design.weights import PAPER_WEIGHTS, TUNED_WEIGHTS, Weights
from seasim.params import PAPER_SEA

G = force_tf(PAPER_SEA)


@pytest.fixture(scope="module")
def paper_eq7():
    return synthesize(paper_augmented_plant(PAPER_SEA, PAPER_WEIGHTS))


@pytest.mark.filterwarnings("ignore:connect:FutureWarning")
def test_gamma_eq7_vs_mixsyn(paper_eq7):
    """Relation: gamma_mixsyn <= ||T_{z w2}(K_eq7)||_inf <= gamma_eq7.

    eq. 7's T_zw has the mixsyn map [W_e S; W_u K S] (up to signs) as its w_2 column, plus the
    input-disturbance column; so the eq. 7 optimum can only be larger, and the eq. 7 controller is a
    (suboptimal) mixsyn controller. Measured (python-control 0.10.2, slycot 0.7.1): gamma_eq7 = 0.03709,
    gamma_mixsyn = 0.03607 (ratio 1.028).
    """
    we, wu = PAPER_WEIGHTS.we(), PAPER_WEIGHTS.wu()
    _k, _cl, (gamma_mix, _rcond) = control.mixsyn(G, we, wu)
    gamma7 = paper_eq7.gamma
    kp = paper_eq7.controller
    cl7 = closed_loop(paper_augmented_plant(PAPER_SEA, PAPER_WEIGHTS), kp)
    ref_column = control.norm(control.ss(cl7.A, cl7.B[:, 1:2], cl7.C, cl7.D[:, 1:2]), "inf")
    assert gamma_mix <= ref_column * (1 + 1e-6)
    assert ref_column <= gamma7 * (1 + 1e-6)
    assert gamma7 == pytest.approx(0.03709, rel=1e-3)
    assert gamma_mix == pytest.approx(0.03607, rel=1e-3)
    # our augw synthesis is mixsyn
    assert synthesize(augw_plant(PAPER_SEA, PAPER_WEIGHTS)).gamma == pytest.approx(gamma_mix, rel=1e-6)


def test_without_disturbance_channel_eq7_and_augw_give_the_same_controller():
    """With w_d = 0 eq. 7 is augw up to signs: equal gamma, and at a fixed gamma -K_eq7 == K_augw."""
    w0 = PAPER_WEIGHTS.replace(w_d=0.0)
    p7, pa = paper_augmented_plant(PAPER_SEA, w0), augw_plant(PAPER_SEA, w0)
    assert synthesize(p7).gamma == pytest.approx(synthesize(pa).gamma, rel=1e-6)
    g = 1.2 * synthesize(pa).gamma
    k7, ka = fixed_gamma(p7, g), fixed_gamma(pa, g)
    omega = np.logspace(-2, 8, 300)
    h7, ha = np.squeeze((-k7)(1j * omega)), np.squeeze(ka(1j * omega))
    assert np.max(np.abs(h7 - ha) / np.abs(ha)) < 1e-6
    t7, ta = control.feedback(G * -k7, 1), control.feedback(G * ka, 1)
    assert np.allclose(np.squeeze(t7(1j * omega)), np.squeeze(ta(1j * omega)), rtol=1e-6, atol=1e-12)


def test_sign_convention_by_simulation(paper_eq7):
    """eq. 7 regulates y = F_l + w_2: with w_2 = -r the loop u = K_p y tracks r (so e = r - y needs -K_p)."""
    kp = paper_eq7.controller
    sea = sea_state_space(PAPER_SEA)
    plant = control.ss(sea.A, sea.B[:, :1], sea.C, sea.D[:, :1], inputs=["u"], outputs=["F_l"])
    meas = control.summing_junction(inputs=["F_l", "w2"], output="y")
    ctrl = control.ss(kp.A, kp.B, kp.C, kp.D, inputs=["y"], outputs=["u"])
    loop = control.interconnect([plant, meas, ctrl], inplist=["w2"], outlist=["F_l"])
    t = np.linspace(0, 0.5, 5001)
    f_l = np.squeeze(control.step_response(-loop, t).outputs)  # w_2 = -r, r = unit step
    assert is_stable(loop)
    # steady state 1 - |S(0)|: S(0) = 1/(1 + K_e(0)) with the weight's pole at 0.9 rad/s, about 0.012
    assert 0.95 < f_l[-1] <= 1.0
    # the same controller on e = r - y without the sign flip destabilises the loop
    assert is_stable(control.feedback(G * -kp, 1))
    assert not is_stable(control.feedback(G * kp, 1))


@pytest.mark.parametrize("weights", [PAPER_WEIGHTS, TUNED_WEIGHTS], ids=["paper", "tuned"])
@pytest.mark.parametrize("plant", ["paper", "augw"])
def test_closed_loop_stable_nominal_and_corners(weights, plant):
    k, res = force_controller_from_plant(PAPER_SEA, weights, plant)
    assert res.gamma < 1.0
    assert is_stable(control.feedback(G * k, 1))
    labels = []
    for label, pc in corners(PAPER_SEA):
        labels.append(label)
        assert is_stable(control.feedback(force_tf(pc) * k, 1)), label
    assert len(set(labels)) == 8


@pytest.mark.parametrize("weights", [PAPER_WEIGHTS, TUNED_WEIGHTS], ids=["paper", "tuned"])
def test_weight_bounds_hold_on_a_dense_grid(weights):
    """Figure 7: |S| <= |W_e^-1| and |KS| <= |W_u^-1| on 2000 points, 1e-2..1e7 rad/s."""
    k, res = force_controller_from_plant(PAPER_SEA, weights)
    lf = loop_functions(G, k)
    chk = weight_check(lf["S"], lf["KS"], weights)
    assert chk["S_below_We_inv"] and chk["KS_below_Wu_inv"]
    # gamma < 1 is what guarantees it: the margin is at least -20 log10(gamma) on the S channel
    assert chk["S_margin_db"] >= -20 * np.log10(res.gamma) - 0.1


def test_bisection_matches_hinfsyn_and_is_the_fallback(monkeypatch, paper_eq7):
    plant = paper_augmented_plant(PAPER_SEA, PAPER_WEIGHTS)
    bis = synthesize(plant, method="bisection", rtol=1e-4)
    assert bis.method == "bisection" and bis.iterations > 5
    assert bis.gamma == pytest.approx(paper_eq7.gamma, rel=2e-4)
    assert is_stable(closed_loop(plant, bis.controller))

    def broken(*args, **kw):
        raise ArithmeticError("sb10ad gamma search failed")

    monkeypatch.setattr(synthesis.control, "hinfsyn", broken)
    fb = synthesize(plant)
    assert fb.method == "bisection" and fb.gamma == pytest.approx(paper_eq7.gamma, rel=2e-3)


def test_infeasible_weights_give_the_best_gamma():
    # M_s = -6 dB asks |S| <= 0.5 at all high frequencies, impossible (S -> 1): gamma >= 2.
    bad = Weights(ms_db=-6.0, wb=600.0, eps=0.01, mu_db=50.0, wbc=1e4, eps1=0.01, name="bad")
    with pytest.raises(InfeasibleDesign) as err:
        design_force(PAPER_SEA, bad, analyse=False)
    assert err.value.field == "weights"
    assert err.value.gamma >= 2.0 * (1 - 1e-3)
    assert "best gamma found is" in str(err.value) and f"{err.value.gamma:.6g}" in str(err.value)
