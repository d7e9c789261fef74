"""Plant models: eq. 6 as printed equals eq. 5; eq. 7 matrices as printed; augw's interconnection."""

import control
import numpy as np
import pytest

from seasim.design.plant import augw_plant, force_tf, paper_augmented_plant, sea_state_space
from seasim.design.weights import PAPER_WEIGHTS, TUNED_WEIGHTS
from seasim.params import PAPER_SEA

OMEGA = np.logspace(-2, 6, 200)


def test_eq6_as_printed_is_eq5():
    # Paper eq. 5: F_l/F_m = 1/(m/K s^2 + b/K s + 1); eq. 6 with B = [0; K_s/m_m], C = [1 0] must equal it.
    ss = sea_state_space(PAPER_SEA)
    g5 = force_tf(PAPER_SEA)
    for col in (0, 1):  # u and w enter alike (B_1p = B_2p)
        h6 = np.squeeze(ss[0, col](1j * OMEGA))
        assert np.allclose(h6, np.squeeze(g5(1j * OMEGA)), rtol=1e-9, atol=0)
    assert abs(g5(0j)) == pytest.approx(1.0, rel=1e-12)
    # overdamped: poles at about -6.3 and -179.4 rad/s (zeta = 2.77)
    assert np.allclose(np.sort(g5.poles().real), [-179.43, -6.28], rtol=1e-3)


@pytest.mark.parametrize("w", [PAPER_WEIGHTS, TUNED_WEIGHTS], ids=["paper", "tuned"])
def test_eq7_matrices_as_printed(w):
    p = PAPER_SEA
    P = paper_augmented_plant(p, w)
    we, wu = control.ss(w.we()), control.ss(w.wu())
    a_we, b_we, c_we, d_we = we.A[0, 0], we.B[0, 0], we.C[0, 0], we.D[0, 0]
    a_wu, b_wu, c_wu, d_wu = wu.A[0, 0], wu.B[0, 0], wu.C[0, 0], wu.D[0, 0]
    k, _m, b = p.k_s / p.m_m, p.m_m, p.b_m / p.m_m
    A = [[0, 1, 0, 0], [-k, -b, 0, 0], [0, 0, a_wu, 0], [b_we, 0, 0, a_we]]
    B1 = [[0, 0], [w.w_d * k, 0], [0, 0], [0, b_we]]
    B2 = [[0], [k], [b_wu], [0]]
    C1 = [[d_we, 0, 0, c_we], [0, 0, c_wu, 0]]
    C2 = [[1, 0, 0, 0]]
    D11, D12, D21, D22 = [[0, d_we], [0, 0]], [[0], [d_wu]], [[0, 1]], [[0]]
    assert np.allclose(P.A, A, rtol=1e-14, atol=0)
    assert np.allclose(P.B, np.hstack([B1, B2]), rtol=1e-14, atol=0)
    assert np.allclose(P.C, np.vstack([C1, C2]), rtol=1e-14, atol=0)
    assert np.allclose(
        P.D, np.block([[np.array(D11), np.array(D12)], [np.array(D21), np.array(D22)]]), rtol=1e-14, atol=0
    )


def test_eq7_measures_F_l_plus_w2_and_augw_measures_r_minus_y():
    g = np.squeeze(force_tf(PAPER_SEA)(1j * OMEGA))
    P = paper_augmented_plant(PAPER_SEA, PAPER_WEIGHTS)
    # y = F_l + w_2: dy/dw2 = 1, dy/du = G
    assert np.allclose(np.squeeze(P[2, 1](1j * OMEGA)), 1.0, rtol=1e-12)
    assert np.allclose(np.squeeze(P[2, 2](1j * OMEGA)), g, rtol=1e-9)
    Pa = augw_plant(PAPER_SEA, PAPER_WEIGHTS)
    # e = r - G u: de/dr = 1, de/du = -G
    assert np.allclose(np.squeeze(Pa[2, 0](1j * OMEGA)), 1.0, rtol=1e-12)
    assert np.allclose(np.squeeze(Pa[2, 1](1j * OMEGA)), -g, rtol=1e-9)
