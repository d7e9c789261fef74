"""Implementation chain: balanced reduction (DC gain kept), Tustin, the sampled-data loop with a
one-sample delay against the continuous design, and the runtime controller's form."""

import control
import numpy as np
import pytest

from seasim.design.analysis import bandwidth, corners, is_stable, loop_functions, lti_step_metrics, sampled_loop
from seasim.design.controller import runtime_ss
from seasim.design.implement import (
    TOLERANCE,
    check_rate,
    discretize,
    implementation_check,
    implementation_table,
    reduce_controller,
)
from seasim.design.pipeline import design_force
from seasim.design.plant import force_tf
from seasim.errors import SeasimError
from seasim.params import PAPER_SEA

G = force_tf(PAPER_SEA)
CORNERS = [(label, force_tf(pc)) for label, pc in corners(PAPER_SEA)]


@pytest.fixture(scope="module", params=["paper", "tuned"])
def design(request):
    return design_force(PAPER_SEA, request.param, 10000, analyse=False)


def _reference(k):
    lf = loop_functions(G, k)
    bw = bandwidth(lf["T"])
    return {"bandwidth_rad_s": bw, "overshoot_pct": lti_step_metrics(lf["T"], bw=bw)["overshoot_pct"]}


def test_synthesis_poles_are_beyond_any_rate_and_reduction_removes_them(design):
    fastest = np.max(np.abs(design.k_full.poles()))
    assert fastest > 1e8  # the near-optimal central controller (measured 2e9 / 3e10 rad/s)
    assert design.order_reduced == 3
    assert np.max(np.abs(design.k_reduced.poles())) < 2e5


def test_reduction_keeps_the_dc_gain(design):
    """matchdc keeps K(0) to the precision of a realisation whose poles span 12 decades (measured:
    3.3e-6 tuned, 1.8e-7 paper); plain balanced truncation misses it by 4e-5 to 1e-1 (so 1e-5 tells them apart)."""
    k = design.k_full
    for r in range(1, k.nstates):
        kr = reduce_controller(k, r)
        assert kr.nstates == r
        assert control.dcgain(kr) == pytest.approx(control.dcgain(k), rel=1e-5)
        assert abs(control.dcgain(control.balred(k, r, method="truncate")) / control.dcgain(k) - 1) > 1e-5
    # Tustin keeps the DC gain exactly
    assert control.dcgain(design.k_discrete) == pytest.approx(control.dcgain(design.k_reduced), rel=1e-9)


def test_discrete_loop_within_tolerance_of_continuous(design):
    """Sampled-data loop (ZOH plant, Tustin controller, one-sample delay) at 10 kHz: bandwidth within
    5 % and overshoot within 5 percentage points of the continuous full-order loop, stable at all
    8 corners. Measured: paper 69.4 -> 70.2 rad/s, 2.17 -> 2.19 %; tuned 320.6 -> 335.4 rad/s, 8.98 -> 9.33 %."""
    ref = _reference(design.k_full)
    chk = implementation_check(G, design.k_discrete, design.dt, ref, CORNERS, delay_samples=1)
    assert chk["stable"] and chk["corners_stable"]
    assert abs(chk["bandwidth_error"]) <= TOLERANCE
    assert abs(chk["overshoot_error_pct_points"]) <= 100 * TOLERANCE
    assert chk["passes"]


def test_the_delay_is_what_limits_the_rate():
    """Tuned weights at 5 kHz: the one-sample delay lifts the bandwidth by more than 5 % (so 10 kHz is
    the minimum rate); without the delay the same 5 kHz controller stays within 5 %."""
    d = design_force(PAPER_SEA, "tuned", 5000, order=3, analyse=False)
    ref = _reference(d.k_full)
    with_delay = implementation_check(G, d.k_discrete, d.dt, ref, (), delay_samples=1)
    without = implementation_check(G, d.k_discrete, d.dt, ref, (), delay_samples=0)
    assert with_delay["stable"] and with_delay["bandwidth_error"] > TOLERANCE
    assert abs(without["bandwidth_error"]) <= TOLERANCE


def test_minimum_rate_and_order_of_the_paper_design():
    """Table 1 weights: order 3 at 2.5 kHz is the cheapest implementation that keeps the result
    (2 kHz: bandwidth +5.8 %); order <= 2 is never enough (bandwidth +9 % at 10 kHz)."""
    d = design_force(PAPER_SEA, "paper", 10000, analyse=False)
    tab = implementation_table(
        G, d.k_full, _reference(d.k_full), rates=(2000, 2500, 10000), orders=[2, 3], corner_plants=CORNERS
    )
    assert tab["min_order_at_rate"] == {2000: None, 2500: 3, 10000: 3}
    assert tab["min_rate_hz"] == 2500 and tab["min_order"] == 3


def test_runtime_ss_form(design):
    k = runtime_ss(design)
    ke = design.k_discrete
    assert control.isdtime(k, strict=True) and k.dt == pytest.approx(1e-4, rel=0, abs=0)
    assert list(k.input_labels) == ["F_ref", "F_l"] and list(k.output_labels) == ["F_m"]
    assert np.array_equal(k.B, np.hstack([ke.B, -ke.B])) and np.array_equal(k.D, np.hstack([ke.D, -ke.D]))
    # no computation delay inside: the direct feedthrough is the controller's own
    assert k.D[0, 0] == pytest.approx(float(np.squeeze(ke.D)), rel=0)
    # the runtime form closed around the ZOH plant with the runtime's one-sample delay is the checked loop
    loops = sampled_loop(G, ke, design.dt, 1)
    assert is_stable(loops["T"])


def test_bad_rates_and_orders_raise_our_error():
    for bad in (3000, 0, -10000, 12.5, float("nan"), True):
        with pytest.raises(SeasimError) as err:
            check_rate(bad)
        assert err.value.field == "rate_hz" and "10 kHz" in err.value.allowed
    with pytest.raises(SeasimError) as err:
        reduce_controller(G, 0)
    assert err.value.field == "order"
    with pytest.raises(SeasimError):
        discretize(G, 1e-4, "bogus")
