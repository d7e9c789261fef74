"""The command line: scenarios, validation report, user errors (exit 2, one line, no traceback)."""

import json

import numpy as np
import pytest

from seasim.trace import load_trace


def test_list_names_the_scenarios(cli):
    r = cli("list")
    assert r.returncode == 0 and "pid_step" in r.stdout


def test_unknown_scenario_exits_2_with_the_list(cli):
    r = cli("run", "no_such_scenario")
    assert r.returncode == 2
    assert "Traceback" not in r.stderr
    assert "no_such_scenario" in r.stderr and "pid_step" in r.stderr
    assert len(r.stderr.strip().splitlines()) == 1


@pytest.mark.parametrize(
    "args, field",
    [
        (["run", "pid_step", "--step", "0"], "--step"),
        (["run", "pid_step", "--rate", "3000"], "rate_hz"),
        (["run", "pid_step", "--integrator", "leapfrog"], "integrator"),
        (["run", "pid_step", "--bogus"], "unrecognized"),
        (["validate", "--timestep", "1"], "timestep"),
    ],
)
def test_bad_options_exit_2(cli, tmp_path, args, field):
    r = cli(*args, "--out", tmp_path) if args[0] == "run" else cli(*args)
    assert r.returncode == 2, r.stderr
    assert field in r.stderr and "Traceback" not in r.stderr


def test_pid_step_writes_trace_plot_and_agrees_with_lti(cli, tmp_path):
    r = cli("run", "pid_step", "--out", tmp_path, "--duration", "0.5")
    assert r.returncode == 0, r.stderr
    tr = load_trace(tmp_path / "pid_step.npz")
    assert tr.complete and "sea/F_l_N" in tr.columns and "t_s" in tr.columns
    assert (tmp_path / "pid_step.png").stat().st_size > 10_000
    metrics = json.loads((tmp_path / "metrics.json").read_text())
    assert metrics["agreement_rms_pct_of_step"] <= 2.0  # acceptance: <= 2 % of the step
    assert np.isfinite(metrics["rise_time_s"])


def test_scenario_script_runs(tmp_path):
    import subprocess
    import sys

    from conftest import ROOT

    r = subprocess.run(
        [
            sys.executable,
            str(ROOT / "scenarios" / "pid_step.py"),
            "--out",
            str(tmp_path),
            "--duration",
            "0.2",
            "--trace-format",
            "csv",
        ],
        capture_output=True,
        text=True,
    )
    assert r.returncode == 0, r.stderr
    assert load_trace(tmp_path / "pid_step.csv").complete


def test_validate_json_keys(cli):
    r = cli("validate", "--json")
    assert r.returncode == 0, r.stderr
    report = json.loads(r.stdout)
    for key in (
        "frf_max_err_db",
        "frf_max_err_deg",
        "m_identified_kg",
        "b_identified_Ns_per_m",
        "k_identified_N_per_m",
        "timestep_s",
        "integrator",
    ):
        assert key in report
    assert report["passed"] and len(report["frequencies_rad_s"]) >= 20
    assert report["frequencies_rad_s"][0] == 1.0 and report["frequencies_rad_s"][-1] == 1000.0


def _fresh(code: str) -> str:
    import os
    import subprocess
    import sys

    from conftest import ROOT

    env = dict(os.environ, PYTHONPATH=str(ROOT) + os.pathsep + os.environ.get("PYTHONPATH", ""))
    proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=env, timeout=120)
    assert proc.returncode == 0, proc.stderr[-3000:]
    return proc.stdout


HEAVY = "print([m for m in ('control', 'scipy', 'matplotlib', 'cvxpy', 'seasim.scenarios') if m in sys.modules])"


def test_seasim_list_and_help_import_no_heavy_package():
    out = _fresh(f"import sys\nfrom seasim.cli import main\nmain(['list'])\n{HEAVY}")
    assert "pid_step" in out and out.strip().splitlines()[-1] == "[]", out
    out = _fresh(
        f"import sys\nfrom seasim.cli import main\ntry:\n    main(['--help'])\nexcept SystemExit:\n    pass\n{HEAVY}"
    )
    assert "COMMAND" in out and out.strip().splitlines()[-1] == "[]", out


def test_lazy_parser_help_and_listing_equal_the_full_ones(capsys):
    from seasim import cli
    from seasim.commands.list import _static_listing

    def helps(parser):
        [sub] = [a for a in parser._actions if a.dest == "command"]
        return [(a.dest, a.help) for a in sub._choices_actions]

    full = cli.build_parser()
    assert helps(full) == list(cli.COMMAND_HELP.items())
    assert cli.build_parser("list", lazy=True).format_help() == full.format_help()
    from seasim import scenarios

    assert _static_listing() == [(n, s.summary) for n, s in scenarios.SCENARIOS.items()]
