"""The sweep files in examples/sweeps/ run (reduced: --limit rows; the exo study in full)."""

import csv

import pytest
from conftest import ROOT

from seasim.sweep.spec import load_spec
from seasim.sweep.studies import STUDIES

SWEEPS = sorted((ROOT / "examples" / "sweeps").glob("*.toml"))


def test_three_studies_ship():
    assert {p.stem for p in SWEEPS} >= {"force_step", "impedance", "exo_torque"}
    assert {"step", "impedance", "exo_torque"} <= set(STUDIES)


@pytest.mark.parametrize("path", SWEEPS, ids=lambda p: p.stem)
def test_example_sweep_runs_reduced(cli, tmp_path, path):
    spec = load_spec(path)
    out = tmp_path / f"{path.stem}.csv"
    r = cli("sweep", path, "--out", out, "--limit", "2", "--workers", "1", "--no-progress")
    assert r.returncode == 0, r.stderr
    rows = [ln for ln in (tmp_path / f"{path.stem}.csv.rows.jsonl").read_text().splitlines()[1:]]
    assert len(rows) == 2 and all('"status": "ok"' in row for row in rows), rows
    assert spec.scenario in STUDIES


def test_exo_torque_sweep_full_is_r_times_force_inside_the_range(cli, tmp_path):
    out = tmp_path / "t.csv"
    r = cli("sweep", ROOT / "examples" / "sweeps" / "exo_torque.toml", "--out", out, "--workers", "1", "--no-progress")
    assert r.returncode == 0, r.stderr
    rows = list(csv.DictReader(out.open()))
    assert len(rows) == 16 and all(row["status"] == "ok" for row in rows)
    inside = [row for row in rows if 0.0 <= float(row["q_deg"]) <= 90.0]
    assert max(float(row["rel_err"]) for row in inside) < 0.01
    assert all(abs(abs(float(row["F_l_N"])) - 500.0) < 5.0 for row in inside)


def test_step_study_takes_an_sea_file(tmp_path):
    from seasim.errors import SeasimError
    from seasim.sweep.studies import run_row

    opts = {k: o.default for k, o in STUDIES["step"].options.items()}
    params = {"m": 1.0, "b": 1.0, "k": 1.0}
    metrics = ("rise_time_s", "overshoot_pct")
    paper = run_row(("step", params, opts, metrics))
    same = run_row(("step", params, {**opts, "sea_params": str(ROOT / "examples" / "sea" / "paper.toml")}, metrics))
    stiff = tmp_path / "stiff.toml"
    stiff.write_text("[sea]\nk_s = 200000.0\n")
    other = run_row(("step", params, {**opts, "sea_params": str(stiff)}, metrics))
    assert paper == same and other["rise_time_s"] != paper["rise_time_s"]
    with pytest.raises(SeasimError, match="options.sea_params"):
        STUDIES["step"].prepare({**opts, "sea_params": str(tmp_path / "missing.toml")})
