"""The ``robust`` weight set: the 2-DOF multi-model force law and the impedance cascade."""

import json

import control
import numpy as np
import pytest

from seasim.cli import main
from seasim.controllers.pid import PAPER_PID, pid_runtime_ss
from seasim.design import design_force, design_impedance
from seasim.design.impedance import impedance_analysis
from seasim.design.robust.synthesis import ROBUST_FORCE_GAINS, TwoDofGains, force_2dof_runtime, force_targets_cost
from seasim.design.robust.targets import force_loop_targets
from seasim.params import PAPER_SEA


def test_robust_force_law_tracks_and_beats_the_pid_where_the_search_says():
    d = design_force(PAPER_SEA, "robust", analyse=False)
    assert d.weights.name == "robust" and d.runtime.ninputs == 2 and d.runtime.dt == pytest.approx(1e-4)
    h = force_loop_targets(d.runtime, PAPER_SEA)
    q = force_loop_targets(pid_runtime_ss(PAPER_PID, 1e-4), PAPER_SEA)
    assert h is not None and q is not None
    k_slow = np.squeeze(control.ss(d.runtime)(np.exp(1j * 1e-3 * d.dt)))  # integral action on both paths
    assert abs(k_slow[0]) > 1e5 and abs(k_slow[1]) > 1e5 and abs(k_slow[0] + k_slow[1]) < 1e-3 * abs(k_slow[0])
    assert h["bandwidth_rad_s"] > q["bandwidth_rad_s"] and h["rise_time_s"] < q["rise_time_s"]
    assert h["disturbance_gain_at_2rad_s"] < q["disturbance_gain_at_2rad_s"]
    assert np.isfinite(d.gamma)


def test_the_multi_model_search_improved_on_its_start():
    """The shipped gains score far better than the paper PID (the optimiser's start) on the same cost."""
    start = TwoDofGains(PAPER_PID.kp, PAPER_PID.ki, PAPER_PID.kd, PAPER_PID.tau_d, 1.0)
    assert force_targets_cost(ROBUST_FORCE_GAINS) < 0.1 * force_targets_cost(start)
    assert force_2dof_runtime(ROBUST_FORCE_GAINS, 5e-4).dt == pytest.approx(5e-4)


def test_robust_impedance_is_stable_for_every_load_and_the_stiff_environment():
    d = design_impedance(PAPER_SEA, "robust", analyse=False)
    r = impedance_analysis(PAPER_SEA, d.runtime, d.spec, None, d.dt, 1, with_margins=False)
    assert r["stable"] and all(r["load_masses_stable"].values()) and r["stiff_env_stable"]
    assert r["z_fit_rad_s"] >= 30.0


def test_design_cli_robust_json(capsys):
    assert main(["design", "force", "--weights", "robust", "--json"]) == 0
    r = json.loads(capsys.readouterr().out)
    assert r["weights"] == "robust" and len(r["targets"]) == 9
    assert "paper_claims" in r and "implementation" in r and r["pid"]["bandwidth_rad_s"] > 0


def test_design_cli_robust_impedance_text(capsys):
    assert main(["design", "impedance", "--weights", "robust"]) == 0
    out = capsys.readouterr().out
    assert "weights 'robust'" in out and "gamma = n/a" in out and "claim robust_stability" in out
