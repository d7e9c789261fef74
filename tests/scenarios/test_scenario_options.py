"""Scenario options: typed dataclasses, the parser derived from them, and plain Python runs."""

from __future__ import annotations

import argparse
import dataclasses
import json
import re
from pathlib import Path

import pytest

from seasim import cli as seasim_cli
from seasim import scenarios
from seasim.errors import SeasimError
from seasim.scenarios import SCENARIOS, parser_for, run
from seasim.scenarios.closed_loop_bode import ClosedLoopBodeOptions
from seasim.scenarios.exo_disturbance import ExoDisturbanceOptions
from seasim.scenarios.exo_gait import ExoGaitOptions
from seasim.scenarios.exo_transparency import ExoTransparencyOptions
from seasim.scenarios.force_disturbance import ForceDisturbanceOptions
from seasim.scenarios.impedance_zero_ref import ImpedanceZeroRefOptions
from seasim.scenarios.pid_step import PidStepOptions
from seasim.scenarios.step_uncertainty import StepUncertaintyOptions

SEASIM = Path(scenarios.__file__).resolve().parents[1]


@pytest.mark.parametrize("name", list(SCENARIOS))
def test_parser_has_exactly_the_dataclass_fields(name):
    cls = SCENARIOS[name].options
    parser = parser_for(name)
    actions = [a for a in parser._actions if a.dest != "help"]
    fields = dataclasses.fields(cls)
    assert [a.dest for a in actions] == [f.name for f in fields]
    for a, f in zip(actions, fields):
        assert a.option_strings[0] == "--" + f.name.replace("_", "-")
        assert a.default == f.default and f.metadata["help"], f.name
    # no arguments: the parsed options are the dataclass defaults, and they are valid
    assert scenarios.parse_options(name, []) == cls().validate()


@pytest.mark.parametrize("name", list(SCENARIOS))
def test_run_name_help_exits_0(name, capsys):
    with pytest.raises(SystemExit) as exc:
        seasim_cli.main(["run", name, "--help"])
    assert exc.value.code == 0
    out = capsys.readouterr().out
    assert f"seasim run {name}" in out and "--out" in out and "--video" in out


def test_run_help_without_a_name_lists_the_scenarios(cli):
    r = cli("run", "--help")
    assert r.returncode == 0 and all(name in r.stdout for name in SCENARIOS)


@pytest.mark.parametrize(
    "options, flag",
    [
        (lambda: PidStepOptions(step=0.0), "--step"),
        (lambda: PidStepOptions(duration=float("nan")), "--duration"),
        (lambda: PidStepOptions(rate=1e9), "--rate"),
        (lambda: PidStepOptions(delay=2), "--delay"),
        (lambda: PidStepOptions(integrator="leapfrog"), "--integrator"),
        (lambda: PidStepOptions(trace_format="hdf5"), "--trace-format"),
        (lambda: PidStepOptions(fps=-1.0), "--fps"),
        (lambda: PidStepOptions(size="100"), "--size"),
        (lambda: ForceDisturbanceOptions(weights="fancy"), "--weights"),
        (lambda: ForceDisturbanceOptions(faults="gremlins"), "--faults"),
        (lambda: ForceDisturbanceOptions(duration=61.0), "--duration"),
        (lambda: ImpedanceZeroRefOptions(disturbance_at="roof"), "--disturbance-at"),
        (lambda: ClosedLoopBodeOptions(frequencies=2), "--frequencies"),
        (lambda: ClosedLoopBodeOptions(settle=1e6), "--settle"),
        (lambda: StepUncertaintyOptions(samples=-1), "--samples"),
        (lambda: StepUncertaintyOptions(workers=0), "--workers"),
        (lambda: ExoGaitOptions(inner="lqr"), "--inner"),
        (lambda: ExoGaitOptions(stiffness=(1.0, 2.0)), "--stiffness"),
        (lambda: ExoGaitOptions(damping=(1.0, -2.0, 3.0)), "--damping"),
        (lambda: ExoGaitOptions(cycles=100.0, period=10.0), "--cycles"),  # 1e7 samples: refused, not run
        (lambda: ExoGaitOptions(period=0.1), "--period"),
        (lambda: ExoGaitOptions(rtf_s=float("inf")), "--rtf-s"),
        (lambda: ExoDisturbanceOptions(t_f=9.5), "--t-f"),
        (lambda: ExoTransparencyOptions(clearance=-1.0), "--clearance"),
    ],
)
def test_validate_names_the_option(options, flag):
    with pytest.raises(SeasimError) as exc:
        options().validate()
    assert exc.value.field == flag and len(str(exc.value).splitlines()) == 1


def test_options_are_frozen_and_keyword_only():
    with pytest.raises(dataclasses.FrozenInstanceError):
        PidStepOptions().step = 3.0
    with pytest.raises(TypeError):
        PidStepOptions(None)


def test_python_call_writes_the_outputs_and_returns_the_result(tmp_path):
    res = run("pid_step", PidStepOptions(duration=0.05, step=5.0), out=tmp_path)
    assert isinstance(res, scenarios.ScenarioResult)
    assert res.traces["pid_step"].meta["step_N"] == 5.0
    assert json.loads((tmp_path / "metrics.json").read_text())["rate_hz"] == 2000.0
    assert (tmp_path / "pid_step.npz").is_file() and (tmp_path / "pid_step.png").is_file()
    # the module-level run computes the same thing without saving traces
    direct = scenarios.pid_step.run(PidStepOptions(duration=0.05, step=5.0), out=tmp_path / "direct")
    assert direct.metrics["agreement_rms_pct_of_step"] == res.metrics["agreement_rms_pct_of_step"]


def test_run_refuses_a_namespace_and_bad_options_before_running(tmp_path):
    with pytest.raises(SeasimError, match="PidStepOptions"):
        run("pid_step", argparse.Namespace(duration=0.05), out=tmp_path)
    with pytest.raises(SeasimError, match="PidStepOptions"):
        scenarios.pid_step.run(ForceDisturbanceOptions(), out=tmp_path)
    with pytest.raises(SeasimError, match="--step"):
        run("pid_step", PidStepOptions(step=1e6), out=tmp_path)
    assert not (tmp_path / "metrics.json").exists()


def test_no_getattr_defaults_on_options():
    pattern = re.compile(r"getattr\((options|opts|args|ns)\s*,[^)]*,")
    hits = [
        f"{p.relative_to(SEASIM)}:{i}"
        for p in SEASIM.rglob("*.py")
        for i, line in enumerate(p.read_text().splitlines(), 1)
        if pattern.search(line)
    ]
    assert hits == []


def test_exo_scenarios_import_no_sibling_scenario():
    for name in ("exo_gait", "exo_disturbance", "exo_transparency"):
        text = (SEASIM / "scenarios" / f"{name}.py").read_text()
        assert not re.search(r"from \.(exo_gait|exo_disturbance|exo_transparency) import", text), name
