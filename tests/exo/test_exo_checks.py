"""Physics checks on the exo: locked-joint F_l/F_m against the bench's eq. 5, static torque = r(q) F_l."""

from __future__ import annotations

import pytest

from seasim.exo import load_exo
from seasim.exo.checks.locked import locked_frf, static_torque


@pytest.mark.parametrize("sea", ["knee_l", "ankle_r"])
def test_locked_joint_frf_matches_bench_within_1db(sea):
    m, exo = load_exo(person=False)
    f = locked_frf(m, exo, sea)
    assert f.w_rad_s.max() == pytest.approx(300.0)
    assert f.max_err_db < 1.0, f.max_err_db
    assert f.max_err_deg < 5.0, f.max_err_deg


def test_static_torque_is_r_times_force_within_1pct():
    m, exo = load_exo(person=False)
    for q in (0.2, 1.0, 1.8):
        c = static_torque(m, exo, "knee_l", q, F_m=500.0, settle_s=1.0)
        assert abs(c.F_l_N - 500.0) < 5.0  # settled: springs carry the motor force
        assert c.rel_err < 0.01, c
    c = static_torque(m, exo, "hip_r", 0.5, F_m=-300.0, settle_s=1.0)
    assert c.rel_err < 0.01, c
