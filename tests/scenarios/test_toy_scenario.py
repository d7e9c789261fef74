"""How to add a scenario (docs/architecture.md): a toy one, defined and registered in this file alone.

It is a real run (the paper's PID on the fixed-load bench, MuJoCo), its options class derives the
command-line parser, and the runner writes its trace and ``metrics.json`` like any built-in scenario's.
"""

from __future__ import annotations

import json

import numpy as np
import pytest

from seasim.design.laws import force_law
from seasim.errors import SeasimError, check
from seasim.params import PAPER_SEA
from seasim.rig.force_run import agreement_pct, run_step
from seasim.scenarios import SCENARIOS, Scenario, ScenarioOptions, ScenarioResult, parse_options, register, run
from seasim.scenarios.base import prepare
from seasim.scenarios.cli_options import opt, options_class


@options_class
class ToyStepOptions(ScenarioOptions):
    """Options of ``toy_step``."""

    force: float = opt(5.0, "force step, N, in (0, 100]")
    duration: float = opt(0.2, "simulated time, s, in (0, 2]")

    def validate(self):
        super().validate()
        check(0 < self.force <= 100, "--force", self.force, "a force in newtons in (0, 100]")
        check(0 < self.duration <= 2, "--duration", self.duration, "seconds in (0, 2]")
        return self


def run_toy(options: ToyStepOptions | None = None, out=None, observers=()) -> ScenarioResult:
    """A PID force step; metrics: the final force and the agreement with the sampled LTI loop."""
    options, out = prepare(options, ToyStepOptions, out, "toy_step")
    trace, _ = run_step(force_law("pid", None, 2000.0), PAPER_SEA, options.force, options.duration, observers=observers)
    metrics = {"final_F_l_N": float(trace["sea/F_l_N"][-1]), "agreement_pct": agreement_pct(trace, options.force)}
    return ScenarioResult(traces={"toy_step": trace}, metrics=metrics)


TOY = Scenario("toy_step", "a toy PID force step (docs/architecture.md)", ToyStepOptions, run_toy, ("final_F_l_N",))


@pytest.fixture
def registered():
    register(TOY)
    yield TOY
    SCENARIOS.pop(TOY.name)


def test_a_registered_scenario_runs_like_a_built_in_one(registered, tmp_path):
    options = parse_options("toy_step", ["--force", "8", "--native", "off"])  # the parser comes from the dataclass
    assert options.force == 8.0
    result = run("toy_step", options, out=tmp_path)
    saved = json.loads((tmp_path / "metrics.json").read_text())
    assert saved["final_F_l_N"] == result.metrics["final_F_l_N"]
    assert np.isclose(result.metrics["final_F_l_N"], 8.0, rtol=0.02)  # the PID has integral action
    assert result.metrics["agreement_pct"] < 0.1  # MuJoCo = the sampled LTI loop (README: 0.06 %)
    assert (tmp_path / "toy_step.npz").is_file()


def test_a_taken_name_or_a_bad_value_is_our_error(registered):
    with pytest.raises(SeasimError, match="not yet registered"):
        register(TOY)
    with pytest.raises(SeasimError, match="--force"):
        parse_options("toy_step", ["--force", "500"])
