"""mu analysis of a design: bounds bracket each other, the destabilising set is real (exact
sampled loop and MuJoCo), the CLI reports the acceptance keys, bad input is one line."""

import functools
import json

import numpy as np
import pytest

from seasim.cli import main
from seasim.design import design_force
from seasim.design.robust.analyse import robust_analysis, uncertain_plant_for
from seasim.design.robust.loop import controller_parts, sampled_stability
from seasim.rig.robust_check import margin_crosscheck, monte_carlo
from seasim.sweep.engine import run_many


@pytest.fixture(scope="module")
def tuned():
    d = design_force(weights="tuned", analyse=False)
    return d, uncertain_plant_for("force"), controller_parts(d.runtime, "force")


def test_force_tuned_bounds_bracket_and_the_worst_set_is_on_the_margin(tuned):
    d, up, parts = tuned
    r = robust_analysis("force", d.runtime, d.weights, n_omega=8, with_complex=False, n_random=4)
    assert r["nominal_stable"]
    assert r["km_lower"] <= r["km_upper"] * (1 + 1e-3)  # guaranteed <= destabilising
    assert 1.0 < r["km_lower"] < 2.0  # robustly stable over +-50 % (8 corners agree)
    assert r["mu_rs_upper"] == pytest.approx(r["mu_rs_lower"], rel=0.02)
    wp = np.array(r["worst_params"]["delta"])
    assert sampled_stability(up, parts, 0.99 * wp)[0] < 1.0 < sampled_stability(up, parts, 1.01 * wp)[0]
    assert r["mu_rp_upper"] > r["nominal_performance"]


def test_mujoco_goes_unstable_just_past_the_margin_and_not_inside(tuned):
    d, up, parts = tuned
    r = robust_analysis("force", d.runtime, None, n_omega=6, with_complex=False, n_random=0)
    m = margin_crosscheck("force", d.runtime, None, up, parts, r["worst_params"]["delta"], eps_list=(0.1,))
    assert m["inside"]["growth_per_s"] < 0 < m["outside"]["growth_per_s"]
    for side in ("inside", "outside"):  # MuJoCo's growth rate is the exact sampled loop's
        assert m[side]["growth_per_s"] == pytest.approx(m[side]["predicted_growth_per_s"], rel=0.25)
    assert m["passes"]


def test_monte_carlo_small(tuned):
    d, up, parts = tuned
    mc = monte_carlo(
        "force",
        d.runtime,
        None,
        up,
        parts,
        n=6,
        seed=1,
        duration=0.2,
        map_fn=functools.partial(run_many, workers=1, progress=False),
    )
    assert mc["n"] == 6 and mc["unstable_runs"] == 0 and mc["lti_unstable"] == 0 and mc["passes"]


def test_cli_json_keys(capsys):
    rc = main(["robust", "analyse", "force", "--weights", "paper", "--omega", "6", "--no-physics", "--json"])
    assert rc == 0
    r = json.loads(capsys.readouterr().out)
    for key in (
        "mu_rs_upper",
        "mu_rs_lower",
        "km_lower",
        "km_upper",
        "worst_params",
        "mu_rp_upper",
        "mu_rs_upper_complex",
    ):
        assert key in r, key
    assert r["worst_params"]["frequency_rad_s"] > 0
    assert r["mu_rs_upper_complex"] >= r["mu_rs_upper"] * (1 - 1e-3)  # complex mu bounds real mu


@pytest.mark.parametrize(
    "args,field",
    [
        (["--uncertainty", "120"], "--uncertainty"),
        (["--omega", "2"], "--omega"),
        (["--controller", "no/such/file.json"], "controller file"),
    ],
)
def test_cli_bad_input_is_one_line(args, field, capsys):
    rc = main(["robust", "analyse", "force", "--no-physics", *args])
    err = capsys.readouterr().err.strip()
    assert rc == 2 and len(err.splitlines()) == 1 and field in err


def test_cli_controller_file_gives_the_same_margin_as_the_weights(tmp_path, capsys):
    path = tmp_path / "k.json"
    assert main(["design", "force", "--weights", "paper", "--out", str(path), "--json"]) == 0
    capsys.readouterr()
    args = ["--omega", "6", "--no-physics", "--json"]
    assert main(["robust", "analyse", "force", "--controller", str(path), *args]) == 0
    a = json.loads(capsys.readouterr().out)
    assert main(["robust", "analyse", "force", "--weights", "paper", *args]) == 0
    b = json.loads(capsys.readouterr().out)
    assert a["km_upper"] == pytest.approx(b["km_upper"], rel=1e-9) and a["km_lower"] == pytest.approx(b["km_lower"])
    assert main(["robust", "analyse", "impedance", "--controller", str(path), "--no-physics"]) == 2
