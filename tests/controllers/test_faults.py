"""Real-device faults: parsing, each fault's effect on what the controller sees, seeded reproducibility."""

from __future__ import annotations

import math

import numpy as np
import pytest

from seasim.controllers.faults import FAULT_PRESETS, FaultyController, SensorFaults, parse_faults
from seasim.design.laws import force_law
from seasim.errors import SeasimError
from seasim.params import PAPER_SEA
from seasim.rig.force_run import run_force
from seasim.runtime import ControllerBase

K_S = 1000.0
DT = 1e-3


class Echo(ControllerBase):
    """Inner controller that outputs the F_l it sees (so the test reads the faulty reading)."""

    inputs = ("F_ref", "F_l")
    n = 1
    n_states = 0

    def reset(self):
        pass

    def update(self, v, out):
        out[:] = v[:, 1]

    def state_vector(self, out):
        pass


def _seen(faults, F_l):
    c = FaultyController(Echo(), faults, K_S, DT)
    out, seen = np.zeros(1), []
    for f in F_l:
        v = np.array([[0.0, f]])
        c.update(v, out)
        seen.append(out[0])
    return np.array(seen)


def test_parse_presets_and_pairs():
    assert parse_faults("delay3") == FAULT_PRESETS["delay3"]
    f = parse_faults("adc8,delay_samples=2,seed=4")
    assert (f.adc_bits, f.delay_samples, f.seed) == (8, 2, 4)
    assert parse_faults("noise_std_m=5e-6").noise_std_m == 5e-6
    assert not parse_faults("none").active and parse_faults("noise").active


@pytest.mark.parametrize(
    "text, field",
    [
        ("bogus", "--faults"),
        ("volts=3", "--faults"),
        ("delay_samples=1.5", "faults.delay_samples"),
        ("noise_std_m=-1", "faults.noise_std_m"),
        ("adc_bits=40", "faults.adc_bits"),
        ("f_max_N=0", "faults.f_max_N"),
        ("adc_range_m=inf", "faults.adc_range_m"),
        ("", "--faults"),
        ("delay3,seed", "--faults"),
    ],
)
def test_bad_faults_name_the_field(text, field):
    with pytest.raises(SeasimError) as info:
        parse_faults(text)
    assert info.value.field == field and "allowed" in str(info.value)


def test_quantisation_delay_dropout_and_force_limit():
    F = np.linspace(0.0, 20.0, 21)
    q = 2 * 0.01 / 2**6  # 6 bits over +-10 mm: 0.3125 mm = 0.3125 N at K_s = 1000
    seen = _seen(SensorFaults(adc_bits=6, adc_range_m=0.01), F)
    assert np.allclose(seen / K_S / q, np.round(seen / K_S / q))
    assert np.max(np.abs(seen - F)[F < 9.5]) <= 0.5 * q * K_S + 1e-12
    assert np.all(seen[F >= 10] == 10.0 - q * K_S)  # beyond the ADC's range the reading clips
    assert np.array_equal(_seen(SensorFaults(delay_samples=3), F), np.r_[0, 0, 0, F[:-3]])
    held = _seen(SensorFaults(dropout_start_s=5 * DT, dropout_duration_s=4 * DT), F)
    assert np.array_equal(held[5:9], np.full(4, F[4])) and np.array_equal(held[9:], F[9:])
    assert _seen(SensorFaults(f_max_N=7.0), F).max() == 7.0


def test_noise_is_seeded_and_bit_identical():
    F = np.zeros(500)
    a = _seen(SensorFaults(noise_std_m=1e-3, seed=3), F)
    b = _seen(SensorFaults(noise_std_m=1e-3, seed=3), F)
    c = _seen(SensorFaults(noise_std_m=1e-3, seed=4), F)
    assert np.array_equal(a, b) and not np.array_equal(a, c)
    assert 0.9 < np.std(a) / (1e-3 * K_S) < 1.1  # the std asked for, in N of F_l
    ctrl = FaultyController(Echo(), SensorFaults(noise_std_m=1e-3, seed=3), K_S, DT)
    out = np.zeros(1)
    first = []
    for _ in range(5):
        ctrl.update(np.zeros((1, 2)), out)
        first.append(out[0])
    ctrl.reset()
    again = []
    for _ in range(5):
        ctrl.update(np.zeros((1, 2)), out)
        again.append(out[0])
    assert first == again == list(a[:5])


def test_faulty_runs_are_bit_identical_and_keep_the_true_force():
    law = force_law("pid", None, 2000.0)
    ref = np.full(400, 10.0)
    f = parse_faults("noise_std_m=2e-5,seed=1")
    a = run_force(law, PAPER_SEA, ref, predict_lti=False, faults=f)
    b = run_force(law, PAPER_SEA, ref, predict_lti=False, faults=f)
    clean = run_force(law, PAPER_SEA, ref, predict_lti=False)
    for col in a.columns:
        assert np.array_equal(a[col], b[col]), col
    assert a.meta["faults"]["noise_std_m"] == 2e-5 and "faults" not in clean.meta
    assert not np.array_equal(a["sea/F_m_N"], clean["sea/F_m_N"])  # the noise reached the command
    weak = run_force(law, PAPER_SEA, np.full(400, 1000.0), predict_lti=False, faults=parse_faults("weak_motor"))
    assert np.abs(weak["sea/F_m_N"]).max() <= 200.0 and np.abs(weak["sea/F_m_cmd_N"]).max() <= 200.0


def test_seeded_runs_are_identical_across_pool_workers():
    from seasim.reproduce.fault_table import fault_task
    from seasim.sweep import run_many

    tasks = [("step", "pid", None, 2000.0, (1.0, 1.0, 1.0), 0.1, "noise_std_m=1e-5,seed=%d" % s) for s in (1, 2)]
    serial = run_many(fault_task, tasks, workers=1, progress=False)
    pooled = run_many(fault_task, tasks, workers=2, progress=False)
    assert serial == pooled and serial[0] != serial[1]


def test_fault_table_structure_and_effect():
    from seasim.reproduce.fault_table import fault_table, format_table

    res = fault_table("paper", 2000.0, quick=True, workers=1, presets=("adc8",))
    row = res["rows"]["adc8"]
    assert set(row) == {"hinf", "pid"} and res["faults"]["adc8"]["adc_bits"] == 8
    for r in row.values():
        assert set(r) >= {
            "rise_time_s",
            "overshoot_pct",
            "settling_time_s",
            "stable",
            "corners_stable",
            "corners_stable_count",
            "peak_error_N",
            "rms_error_N",
        }
        # 8 bits over +-30 mm is an 18.5 N step of F_l: far above the healthy loops' < 1.5 N peak error
        assert r["rms_error_N"] > 1.0 and math.isfinite(r["peak_error_N"])
    assert "| adc8 | hinf |" in format_table(res)
    with pytest.raises(SeasimError, match="fault preset"):
        fault_table("paper", 2000.0, presets=("nope",))
