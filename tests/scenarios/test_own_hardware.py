"""Your own hardware: --sea-params FILE.toml (one loader), --controller FILE from seasim design --out,
seasim compare MEASURED.csv --scenario NAME."""

import dataclasses
import json

import numpy as np
import pytest
from conftest import ROOT

from seasim.design.ctrlfile import save_controller
from seasim.design.laws import force_law
from seasim.design.pipeline import design
from seasim.drive.model import DriveParams, ThermalParams
from seasim.drive.motors import PAPER_DRIVE
from seasim.drive.params_file import load_sea_file, load_sea_joints
from seasim.drive.presets import resolve_sea
from seasim.errors import SeasimError
from seasim.params import PAPER_SEA, SEAParams
from seasim.scenarios.exo_gait import ExoGaitOptions
from seasim.scenarios.force_disturbance import ForceDisturbanceOptions
from seasim.scenarios.impedance_zero_ref import ImpedanceZeroRefOptions
from seasim.scenarios.pid_step import PidStepOptions
from seasim.scenarios.step_uncertainty import StepUncertaintyOptions

EXAMPLE = ROOT / "examples" / "sea" / "paper.toml"


def test_example_file_is_the_paper_sea_with_every_field_and_its_unit():
    assert load_sea_file(EXAMPLE) == (PAPER_SEA, PAPER_DRIVE)
    lines = EXAMPLE.read_text().splitlines()
    for cls in (SEAParams, DriveParams, ThermalParams):
        for f in dataclasses.fields(cls):
            if f.name == "thermal":
                continue
            i = next(k for k, ln in enumerate(lines) if ln.startswith(f"{f.name} = "))
            assert lines[i - 1].startswith("# "), f.name  # its meaning and unit on the line above


@pytest.mark.parametrize(
    "text,match",
    [
        ("[sea]\nk_s = -5.0\n", r"paper.toml: sea: SEAParams.k_s"),
        ("[sea]\nspring = 3.0\n", r"sea.spring.*SEAParams field"),
        ('[sea]\nk_s = "stiff"\n', r"sea.k_s.*a number"),
        ("[drive]\nsupply_V = 3.0\n", r"drive.supply_V"),
        ("[drive]\nwinding_lag = 1\n", r"drive.winding_lag = 1 .*true or false"),
        ("[motor]\nx = 1\n", r"\[motor\]"),
        ("[sea\n", r"valid TOML"),
    ],
)
def test_bad_sea_files_are_one_line_errors(tmp_path, text, match):
    f = tmp_path / "paper.toml"
    f.write_text(text)
    with pytest.raises(SeasimError, match=match) as exc:
        load_sea_file(f)
    assert "\n" not in str(exc.value)


def test_one_loader_for_every_spelling(tmp_path):
    f = tmp_path / "stiff.toml"
    f.write_text("[sea]\nk_s = 150000.0\n[joint.knee]\nf_max = 1200.0\n")
    sea, drive = load_sea_file(f)
    assert sea == PAPER_SEA.replace(k_s=150000.0) and drive == PAPER_DRIVE
    assert resolve_sea(str(f))[1] == resolve_sea("paper", f)[1] == sea
    assert PidStepOptions(sea_params=f).sea_setup()[1] == sea
    assert ExoGaitOptions(sea_params=f).sea_setup()[1] == ExoGaitOptions(sea=str(f)).sea_setup()[1] == sea
    joints = load_sea_joints(f, ["hip", "knee"])
    assert joints["hip"] == sea and joints["knee"] == sea.replace(f_max=1200.0)
    with pytest.raises(SeasimError, match="--sea"):
        ExoGaitOptions(sea="gait", sea_params=f).validate()
    assert StepUncertaintyOptions(sea_params=f).validate().sea_setup()[1] == sea  # reproduce's step stage


def test_validate_and_design_take_sea_params(cli, tmp_path):
    r = cli("validate", "--sea-params", EXAMPLE)
    assert r.returncode == 0 and "PASSED" in r.stdout, r.stderr
    bad = tmp_path / "bad.toml"
    bad.write_text("[sea]\nm_m = 0.0\n")
    r = cli("design", "force", "--sea-params", bad)
    assert r.returncode == 2 and r.stderr.count("\n") == 1 and "m_m" in r.stderr


@pytest.fixture(scope="module")
def force_file(tmp_path_factory):
    path = tmp_path_factory.mktemp("ctrl") / "force.json"
    save_controller(design("force", PAPER_SEA, "paper", 10000), path)
    return path


def test_controller_file_runs_the_same_law_as_the_design(force_file):
    options = ForceDisturbanceOptions(controller=force_file).resolved()
    assert options.rate == 10000.0
    law, ref = options.file_law(), force_law("hinf", "paper", 10000.0)
    assert law.kind == "hinf" and "force.json" in law.weights
    for a, b in zip((law.ss.A, law.ss.B, law.ss.C, law.ss.D), (ref.ss.A, ref.ss.B, ref.ss.C, ref.ss.D)):
        np.testing.assert_allclose(a, b, rtol=1e-12, atol=1e-12)


def test_controller_file_mismatches_are_one_line(force_file, tmp_path):
    with pytest.raises(SeasimError, match="a impedance controller file|an impedance controller file"):
        ImpedanceZeroRefOptions(controller=force_file).validate()
    with pytest.raises(SeasimError, match="--rate 5000"):
        ForceDisturbanceOptions(controller=force_file, rate=5000.0).validate()
    stiff = tmp_path / "stiff.toml"
    stiff.write_text("[sea]\nk_s = 100000.0\n")
    with pytest.raises(SeasimError, match="k_s 78900 .run: 100000"):
        ForceDisturbanceOptions(controller=force_file, sea_params=stiff).validate()
    with pytest.raises(SeasimError, match="--controller"):
        StepUncertaintyOptions(controller=force_file).validate()


def test_run_force_disturbance_with_a_designed_controller_file(cli, tmp_path):
    path = tmp_path / "f.json"
    assert cli("design", "force", "--out", path).returncode == 0
    r = cli("run", "force_disturbance", "--controller", path, "--duration", "2.5", "--out", tmp_path / "o")
    assert r.returncode == 0, r.stderr
    metrics = json.loads((tmp_path / "o" / "metrics.json").read_text())
    assert metrics["controller_file"] == "f.json" and metrics["rate_hz"] == 10000.0
    r = cli("run", "impedance_zero_ref", "--controller", path, "--duration", "1")
    assert r.returncode == 2 and r.stderr.count("\n") == 1


def _measured(path, trace, gain=1.0, noise=0.0):
    rng = np.random.default_rng(3)
    F = gain * trace["sea/F_l_N"][::2] + noise * rng.standard_normal(len(trace.t[::2]))
    rows = "\n".join(f"{t:.17g},{v:.17g}" for t, v in zip(trace.t[::2], F))
    path.write_text("# bench log\nt_s,F_l_N\n" + rows + "\n")
    return path


def test_compare_reports_the_error_of_a_measured_trace(cli, tmp_path):
    from seasim.scenarios import run

    sim = run("pid_step", PidStepOptions(duration=0.2), out=tmp_path / "sim").traces["pid_step"]
    m = _measured(tmp_path / "m.csv", sim, noise=0.1)
    r = cli(
        "compare", m, "--scenario", "pid_step", "--duration", "0.2", "--out", tmp_path / "c", "--figure-format", "svg"
    )
    assert r.returncode == 0, r.stderr
    rep = json.loads((tmp_path / "c" / "compare.json").read_text())["signals"]["F_l_N"]
    assert rep["simulated_column"] == "sea/F_l_N" and 0.08 < rep["rms_error"] < 0.12  # the 0.1 N noise
    assert (tmp_path / "c" / "compare.svg").read_text().lstrip().startswith("<?xml")
    from seasim.commands.compare import compare_traces, read_measured

    off = compare_traces(read_measured(_measured(tmp_path / "g.csv", sim, gain=1.1)), sim)["F_l_N"]
    assert off["rms_error"] > 5 * rep["rms_error"]  # a 10 % gain error is seen
    bad = tmp_path / "bad.csv"
    bad.write_text("time,F_l_N\n0,1\n1,2\n")
    r = cli("compare", bad, "--scenario", "pid_step")
    assert r.returncode == 2 and "t_s" in r.stderr and r.stderr.count("\n") == 1
