"""``seasim reproduce --quick``: every figure, trace, metrics.json (schema) and report.md, and
MuJoCo against the LTI prediction of the same sampled loop in every scenario."""

import copy
import json

import numpy as np
import pytest

from seasim.reproduce.claims import judge
from seasim.trace import load_trace

FIGURES = (
    [f"figure{n}_{kind}_{W}.png" for n in (5, 7) for kind in ("force", "impedance") for W in ("paper", "tuned")]
    + [f"figure8_step_{W}.png" for W in ("paper", "tuned")]
    + [f"figure9_bode_{W}.png" for W in ("paper", "tuned")]
    + ["figure10_disturbance.png"]
    + [f"figure11_disturbance_{W}.png" for W in ("paper", "tuned")]
    + [f"figure12_impedance_trapezoid_{W}.png" for W in ("paper", "tuned")]
    + [f"figure13_impedance_zero_ref_{W}.png" for W in ("paper", "tuned")]
)

# MuJoCo against the LTI prediction of the same discrete loop. The physics matches eq. 5 to 0.07 dB /
# 1.1 deg up to 500 rad/s (seasim validate), so the time-domain loops agree to far better than 2 % of
# the reference amplitude (the bench issue's limit, kept here). The Bode fit reaches 5000 rad/s, where
# the integrator's own error grows (2.8 deg at 1000 rad/s): 0.5 dB for the worst magnitude error.
AGREEMENT_LIMITS = {
    "step_uncertainty": 2.0,
    "force_disturbance": 2.0,
    "impedance_trapezoid": 2.0,
    "impedance_zero_ref": 2.0,
    "closed_loop_bode_db": 0.5,
}


@pytest.fixture(scope="module")
def run(tmp_path_factory):
    from conftest import run_cli

    out = tmp_path_factory.mktemp("reproduce")
    r = run_cli("reproduce", "--quick", "--out", out, timeout=600)
    assert r.returncode == 0, r.stderr[-3000:]
    return out, json.loads((out / "metrics.json").read_text()), r


def test_every_figure_is_written(run):
    out, _, _ = run
    for name in FIGURES:
        assert (out / "figures" / name).stat().st_size > 10_000, name


def test_traces_have_units_and_time(run):
    out, _, _ = run
    files = sorted((out / "traces").glob("*.npz"))
    assert len(files) >= 2 * (2 * 9 + 2 + 2 + 2 + 2)
    for f in files[:: max(1, len(files) // 8)]:
        tr = load_trace(f)
        assert tr.complete and "t_s" in tr.columns
        assert all(
            name == "t_s"
            or name.rsplit("_", 1)[-1] in {"N", "m", "s", "rad", "sec"}
            or "_per_" in name
            or name.split("/")[-1].startswith("ctrl_x")
            for name in tr.columns
        ), list(tr.columns)
    assert (out / "traces" / "paper_step_mc_hinf.csv").read_text().count("\n") == 8 + 16 + 1


def test_metrics_schema(run):
    _, m, _ = run
    for W in ("paper", "tuned"):
        for C in ("hinf", "pid"):
            for key in (
                "rise_time_s",
                "overshoot_pct",
                "settling_time_s",
                "corners_stable",
                "mc_overshoot_pct_median",
                "mc_rise_time_s_median",
            ):
                assert key in m[W]["step"][C]
            for key in ("lti_rad_s", "sim_rad_s"):
                assert m[W]["bandwidth"][C][key] > 0
            for key in ("peak_error_N", "rms_error_N"):
                assert m[W]["disturbance"][C][key] >= 0
        for case in ("trapezoid", "zero_ref"):
            for key in ("peak_error_mm", "rms_error_mm"):
                assert np.isfinite(m[W]["impedance"][case][key])
        assert set(AGREEMENT_LIMITS) <= set(m[W]["agreement"])
    ids = {(c["id"], c["weights"]) for c in m["claims"]}
    assert ids == {(i, W) for i in ("step_faster", "bandwidth", "disturbance", "impedance") for W in ("paper", "tuned")}
    for c in m["claims"]:
        assert set(c) >= {"id", "text", "weights", "holds", "evidence"}


@pytest.mark.parametrize("scenario", sorted(AGREEMENT_LIMITS))
def test_mujoco_agrees_with_the_lti_prediction(run, scenario):
    _, m, _ = run
    for W in ("paper", "tuned"):
        assert m[W]["agreement"][scenario] <= AGREEMENT_LIMITS[scenario], (W, m[W]["agreement"])


def test_report_has_the_claims_tables_and_figures(run):
    out, m, r = run
    text = (out / "report.md").read_text()
    assert "| weights | claim | verdict | evidence |" in text
    assert text.count("](figures/") == len(FIGURES) + 1  # fig10 is shown for both weight sets
    assert "## Assumptions where the paper is silent" in text
    for c in m["claims"]:
        assert ("HOLDS" if c["holds"] else "DOES NOT HOLD") in r.stdout


def test_verdicts_follow_the_metrics(run):
    _, m, _ = run
    assert [c["holds"] for c in judge("paper", m["paper"])] == [
        c["holds"] for c in m["claims"] if c["weights"] == "paper"
    ]
    # make the H-infinity bandwidth worse than the PID's and better: the verdict must follow
    mm = copy.deepcopy(m["tuned"])
    for sim, lti in ((1.0, 1.0), (1e6, 1e6)):
        mm["bandwidth"]["hinf"]["sim_rad_s"], mm["bandwidth"]["hinf"]["lti_rad_s"] = sim, lti
        verdict = next(c for c in judge("tuned", mm) if c["id"] == "bandwidth")["holds"]
        assert verdict == (sim > 1e3)


# ---- --sea-params: the paper's tests on the user's SEA -------------------------------------------------


def test_sea_params_of_the_paper_give_the_same_metrics_and_verdicts(run, tmp_path):
    """``reproduce --sea-params examples/sea/paper.toml`` (one weight set, quick) = the default run, to the bit."""
    from conftest import ROOT, run_cli

    _, m, _ = run
    r = run_cli(
        "reproduce",
        "--quick",
        "--weights",
        "paper",
        "--sea-params",
        ROOT / "examples/sea/paper.toml",
        "--out",
        tmp_path,
        timeout=600,
    )
    assert r.returncode == 0, r.stderr[-3000:]
    mf = json.loads((tmp_path / "metrics.json").read_text())
    assert json.dumps(mf["paper"], sort_keys=True) == json.dumps(m["paper"], sort_keys=True)
    assert [c for c in mf["claims"]] == [c for c in m["claims"] if c["weights"] == "paper"]
    assert mf["sea"]["source"].endswith("paper.toml") and m["sea"]["source"] == "paper"
    assert mf["sea"]["k_s"] == m["sea"]["k_s"] == 78900.0
    assert "SEA: `" in (tmp_path / "report.md").read_text() and "verdicts concern this SEA" in r.stdout


@pytest.mark.parametrize(
    "text,words",
    [
        (None, ["--sea-params", "nope.toml"]),
        ("[sea]\nk_s = -5.0\n", ["nope.toml", "k_s", "in [1, 1e+09] N/m"]),
        ("[sea]\nspring = 1.0\n", ["nope.toml", "spring"]),
    ],
)
def test_reproduce_bad_sea_file_is_one_line_exit_2(tmp_path, text, words):
    from conftest import run_cli

    f = tmp_path / "nope.toml"
    if text is not None:
        f.write_text(text)
    r = run_cli("reproduce", "--quick", "--sea-params", f, "--out", tmp_path / "out", timeout=120)
    assert r.returncode == 2 and r.stderr.count("\n") == 1 and "Traceback" not in r.stderr, r.stderr
    assert all(w in r.stderr for w in words), r.stderr
    assert not (tmp_path / "out" / "metrics.json").exists()


def test_step_uncertainty_runs_on_the_sea_of_the_file(tmp_path):
    """The step stage designs for and simulates the file's SEA: the paper's file = the default, a stiffer
    spring changes the nominal step (same seed, same options)."""
    from conftest import ROOT

    from seasim.scenarios.step_uncertainty import StepUncertaintyOptions
    from seasim.scenarios.step_uncertainty import run as step_run

    base = dict(samples=0, duration=0.05, workers=1, weights="paper")
    default = step_run(StepUncertaintyOptions(**base), tmp_path / "a").metrics
    paper = step_run(
        StepUncertaintyOptions(sea_params=ROOT / "examples/sea/paper.toml", **base), tmp_path / "b"
    ).metrics
    stiff_file = tmp_path / "stiff.toml"
    stiff_file.write_text("[sea]\nk_s = 100000.0\n")
    stiff = step_run(StepUncertaintyOptions(sea_params=stiff_file, **base), tmp_path / "c").metrics
    for kind in ("hinf", "pid"):  # (json: NaN medians of the empty Monte Carlo compare equal)
        assert json.dumps(paper[kind], sort_keys=True) == json.dumps(default[kind], sort_keys=True)
    assert stiff["pid"]["rise_time_s"] != default["pid"]["rise_time_s"]
    assert stiff["hinf"]["overshoot_pct"] != default["hinf"]["overshoot_pct"]
