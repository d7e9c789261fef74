"""The simulated bench against theory: eq. 5 frequency response, identified m, b, k, Hooke's law."""

import mujoco
import numpy as np
import pytest

from seasim import PAPER_SEA
from seasim.design.plant import force_frf as eq5
from seasim.rig.model import RigOptions, load_rig
from seasim.rig.validate import measure_frf

# Acceptance limits of the bench issue (default timestep 1e-4 s, implicitfast): <= 0.5 dB and <= 3 deg up
# to 500 rad/s, m, b, k within 1 %. A short grid of harmonics of 2 rad/s keeps the test quick.
GRID = np.array([2.0, 4, 10, 20, 34, 60, 100, 180, 300, 500])


@pytest.fixture(scope="module")
def frf():
    return measure_frf(PAPER_SEA, RigOptions(), w=GRID, settle_s=1.5, periods=1)


def test_frequency_response_matches_eq5(frf):
    assert frf.frf_max_err_db <= 0.5
    assert frf.frf_max_err_deg <= 3.0
    # and it is a real comparison: the response spans > 20 dB over the grid
    mag = 20 * np.log10(np.abs(eq5(PAPER_SEA, GRID)))
    assert mag.max() - mag.min() > 20


def test_identified_parameters(frf):
    assert frf.m_identified_kg == pytest.approx(PAPER_SEA.m_m, rel=0.01)
    assert frf.b_identified_Ns_per_m == pytest.approx(PAPER_SEA.b_m, rel=0.01)
    assert frf.k_identified_N_per_m == pytest.approx(PAPER_SEA.k_s, rel=0.01)


def test_frf_detects_a_wrong_model():
    # the same measurement, compared with eq. 5 of a plant with 20 % more mass, must fail the limit
    wrong = PAPER_SEA.scaled(m=1.2)
    r = measure_frf(wrong, RigOptions(), w=GRID, settle_s=1.5, periods=1)
    ratio = r.frf / eq5(PAPER_SEA, GRID)
    assert np.abs(20 * np.log10(np.abs(ratio))).max() > 0.5


@pytest.mark.parametrize("force", [-200.0, 30.0, 1000.0])
def test_hookes_law(force):
    # static: F_l = -K_s q_spring equals the motor force and the simulator's force sensor
    m = load_rig()
    d = mujoco.MjData(m)
    d.ctrl[0] = force
    mujoco.mj_step(m, d, 30000)  # 3 s, the slow pole is at 6.3 rad/s
    F_spring = -PAPER_SEA.k_s * d.sensor("spring_pos").data[0]
    assert F_spring == pytest.approx(force, rel=1e-4)
    assert d.sensor("ee_force").data[0] == pytest.approx(force, rel=1e-4)
