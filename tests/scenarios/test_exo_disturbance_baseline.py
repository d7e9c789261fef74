"""exo_disturbance measured against an undisturbed baseline run (issue 13, point 2), in short runs at 2 kHz."""

from __future__ import annotations

from seasim.scenarios import parse_options, run_scenario

SHORT = ["--duration", "1.0", "--t-f", "0.7", "--sigma", "0.08", "--omega", "8", "--rate", "2000"]


def _run(tmp_path, amplitude, *args):
    out = tmp_path / f"a{amplitude:g}"
    options = parse_options("exo_disturbance", ["--out", str(out), *SHORT, "--amplitude", str(amplitude), *args])
    return run_scenario("exo_disturbance", options).metrics


def test_zero_disturbance_gives_no_deviation_against_the_baseline(tmp_path):
    m = _run(tmp_path, 0.0, "--no-compare")
    for ch in ("output", "input"):
        assert m["deviation_vs_baseline_deg"][ch] < 1e-6, m["deviation_vs_baseline_deg"]
        assert m[ch]["mujoco_warnings"] == []
        assert m["force_error_vs_baseline_peak_N"]["hinf"][ch] < 1e-9
    assert "pid" not in m["force_error_peak_N"]  # --no-compare: the one inner loop only
    # the baseline itself creeps (soles under tangential load): reported on its own, not as deviation
    assert m["baseline_drift_deg"] > 0


def test_a_disturbance_deviates_from_the_baseline_and_the_force_loops_are_ranked(tmp_path):
    m = _run(tmp_path, 200.0)
    dev = m["deviation_vs_baseline_deg"]
    assert dev["output"] > 1e-2 and dev["input"] > 1e-4, dev
    for kind in ("hinf", "pid"):
        for ch in ("output", "input"):
            # the disturbance raises the force error at the knees above the undisturbed run's own
            assert m["force_error_peak_N"][kind][ch] > m["baseline_force_error_peak_N"][kind], (kind, ch)
            assert 0 < m["force_error_rms_N"][kind][ch] <= m["force_error_peak_N"][kind][ch]
            assert m["force_error_vs_baseline_peak_N"][kind][ch] > 1e-2, (kind, ch)
    assert set(m["hinf_better_than_pid"]) == set(m["hinf_better_than_pid_vs_baseline"]) == {"output", "input"}
    assert m["force_error_inner_loops"]["pid"] != m["force_error_inner_loops"]["hinf"]
