"""Weights of the H-infinity designs: Table 1 values, the shapes of W_e^-1/W_u^-1, validation."""

import math

import numpy as np
import pytest

from seasim.design.weights import PAPER_WEIGHTS, TUNED_WEIGHTS, WEIGHT_SETS, Weights, weight_set
from seasim.errors import SeasimError


def test_paper_weights_are_table_1():
    # Source: paper Table 1 (M_s = 50 dB, w_b = 600 rad/s, eps = 0.0015, M_u = 50 dB, w_bc = 1e5, eps_1 = 0.01).
    w = PAPER_WEIGHTS
    assert (w.ms_db, w.wb, w.eps, w.mu_db, w.wbc, w.eps1, w.w_d) == (50.0, 600.0, 0.0015, 50.0, 1e5, 0.01, 1.0)
    assert set(WEIGHT_SETS) == {"paper", "tuned", "robust"}
    assert TUNED_WEIGHTS.name == "tuned" and TUNED_WEIGHTS != PAPER_WEIGHTS


@pytest.mark.parametrize("w", [PAPER_WEIGHTS, TUNED_WEIGHTS], ids=["paper", "tuned"])
def test_weight_asymptotes(w):
    # W_e^-1(0) = M_s eps, W_e^-1(inf) = M_s; W_u^-1(0) = M_u, W_u^-1(inf) = M_u eps_1 (from the formulas).
    tol = 1e-9
    assert abs(w.we_inv()(0j)) == pytest.approx(w.ms * w.eps, rel=tol)
    assert abs(w.we_inv()(1e12j)) == pytest.approx(w.ms, rel=1e-6)
    assert abs(w.wu_inv()(0j)) == pytest.approx(w.mu, rel=tol)
    assert abs(w.wu_inv()(1e14j)) == pytest.approx(w.mu * w.eps1, rel=1e-5)
    omega = np.logspace(-2, 7, 50)
    assert np.allclose(np.abs(w.we()(1j * omega) * w.we_inv()(1j * omega)), 1.0, rtol=1e-12)


def test_paper_weight_asks_for_about_2_rad_s():
    # |W_e^-1| crosses 0 dB near w_b / M_s = 600/316 = 1.9 rad/s (docs/design.md); check the crossing on a grid.
    omega = np.logspace(-2, 4, 20001)
    mag = np.abs(np.squeeze(PAPER_WEIGHTS.we_inv()(1j * omega)))
    crossing = omega[np.argmax(mag >= 1.0)]
    assert 1.5 < crossing < 2.0


@pytest.mark.parametrize(
    "field,value",
    [
        ("eps", 0.0),
        ("eps", 1.0),
        ("eps", -0.1),
        ("eps1", 1.5),
        ("wb", 0.0),
        ("wbc", -1.0),
        ("ms_db", math.nan),
        ("mu_db", math.inf),
        ("w_d", -1.0),
        ("ms_db", 500.0),
        ("name", ""),
    ],
)
def test_bad_weights_raise_naming_the_field(field, value):
    with pytest.raises(SeasimError) as err:
        Weights(**{field: value}).validate()
    assert err.value.field == f"Weights.{field}"
    assert f"Weights.{field}" in str(err.value) and "allowed" in str(err.value)


def test_from_dict_rejects_unknown_keys_and_round_trips():
    assert Weights.from_dict(TUNED_WEIGHTS.to_dict()) == TUNED_WEIGHTS
    with pytest.raises(SeasimError) as err:
        Weights.from_dict({"ms_db": 50.0, "bogus": 1})
    assert err.value.field == "Weights.bogus"


def test_weight_set_names():
    assert weight_set("paper") is PAPER_WEIGHTS
    with pytest.raises(SeasimError) as err:
        weight_set("literal")
    assert err.value.field == "weights" and "paper" in err.value.allowed


def test_the_weight_sets_are_one_list():
    """Force weights, impedance weights and impedance specs are keyed by the same names, each its object's own."""
    from seasim.design.impedance import IMPEDANCE_SPECS
    from seasim.design.weights import IMPEDANCE_WEIGHT_SETS, WEIGHT_SETS

    assert list(WEIGHT_SETS) == list(IMPEDANCE_WEIGHT_SETS) == list(IMPEDANCE_SPECS) == ["paper", "tuned", "robust"]
    for sets in (WEIGHT_SETS, IMPEDANCE_WEIGHT_SETS, IMPEDANCE_SPECS):
        assert all(obj.name == name for name, obj in sets.items())
