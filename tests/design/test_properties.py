"""Property tests: random valid SEAs and weights either design and run, or fail with our error.

Never another exception, never a hang: each example is bounded by hypothesis' deadline and
the run is a short step (50 ms simulated).
"""

from __future__ import annotations

from datetime import timedelta

import numpy as np
import pytest

hypothesis = pytest.importorskip("hypothesis")
from hypothesis import HealthCheck, given, settings  # noqa: E402
from hypothesis import strategies as st  # noqa: E402

from seasim.controllers.laws import ForceLaw  # noqa: E402
from seasim.errors import SeasimError, SimulationDiverged  # noqa: E402
from seasim.params import SEAParams  # noqa: E402
from seasim.rig.force_run import run_force  # noqa: E402

RATE = 2000

seas = st.builds(
    SEAParams,
    m_m=st.floats(10.0, 200.0),
    k_s=st.floats(1e4, 3e5),
    b_m=st.floats(2e3, 5e4),
    f_max=st.floats(500.0, 5000.0),
    lead_m=st.floats(0.001, 0.02),
    nut_mass=st.floats(0.1, 2.0),
    ee_mass=st.floats(0.1, 1.0),
)


def _weights():
    from seasim.design import Weights

    return st.builds(
        Weights,
        ms_db=st.floats(0.0, 60.0),
        wb=st.floats(10.0, 2000.0),
        eps=st.floats(1e-4, 0.1),
        mu_db=st.floats(20.0, 80.0),
        wbc=st.floats(1e3, 1e6),
        eps1=st.floats(1e-3, 0.1),
        w_d=st.floats(0.5, 5.0),
    )


SETTINGS = settings(
    max_examples=12,
    deadline=timedelta(seconds=30),
    derandomize=True,
    database=None,
    suppress_health_check=[HealthCheck.too_slow],
)


@SETTINGS
@given(p=seas, data=st.data())
def test_random_sea_and_weights_design_and_run_or_fail_with_our_error(p, data):
    from seasim.design import design_force, runtime_ss

    w = data.draw(_weights())
    try:
        p = p.validate()
        design = design_force(p, w, RATE, analyse=False)
        law = ForceLaw("hinf", "custom", float(RATE), runtime_ss(design))
        tr = run_force(law, p, np.full(100, 10.0), predict_lti=False)
    except (SeasimError, SimulationDiverged):
        return  # our error: one line, a field or a diagnosis
    assert tr.complete and len(tr) == 100 and np.all(np.isfinite(tr["sea/F_l_N"]))


@settings(max_examples=25, deadline=timedelta(seconds=5), derandomize=True, database=None)
@given(
    st.dictionaries(
        st.sampled_from(["m_m", "k_s", "b_m", "f_max", "lead_m", "nut_mass", "spring_travel", "load_mass"]),
        st.one_of(st.floats(allow_nan=True, allow_infinity=True), st.integers(-10, 10), st.text(max_size=3), st.none()),
        max_size=3,
    )
)
def test_random_bad_parameters_fail_with_our_error(changes):
    try:
        SEAParams.from_dict(changes)
    except SeasimError as exc:
        assert exc.field.startswith("SEAParams.") and "allowed" in str(exc)
    except TypeError:
        pytest.fail(f"TypeError instead of our error for {changes!r}")
