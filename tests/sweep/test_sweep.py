"""Sweeps: the parallel map, seeded rows, resumability, and the sweep file's errors."""

import json
import os
import signal
import subprocess
import sys
import time

import pytest

from seasim.errors import SeasimError
from seasim.sweep import journal_path, load_spec, parse_spec, run_many, run_sweep

SPEC = """
scenario = "step"
seed = 11
samples = 3
metrics = ["rise_time_s", "overshoot_pct", "settling_time_s", "stable"]

[options]
duration_s = 0.05

[parameters]
m = { distribution = "uniform", low = 0.5, high = 1.5 }
b = { distribution = "normal", mean = 1.0, std = 0.2, low = 0.5, high = 1.5 }
k = { distribution = "grid", values = [0.5, 1.5] }
"""


def _square_plus(task):
    """A picklable task: its own seed, no shared random state."""
    import numpy as np

    seed, x = task
    return x * x + float(np.random.default_rng(seed).normal())


def _fails_on_three(x):
    if x == 3:
        raise ZeroDivisionError("three")
    return x


@pytest.fixture
def spec_file(tmp_path):
    path = tmp_path / "mc.toml"
    path.write_text(SPEC)
    return path


def test_run_many_keeps_task_order_and_is_the_same_for_any_worker_count():
    tasks = [(seed, x) for seed, x in enumerate(range(12, 0, -1))]
    seen = []
    one = run_many(_square_plus, tasks, workers=1, progress=False, on_result=lambda i, r: seen.append(i))
    two = run_many(_square_plus, tasks, workers=2, progress=False)
    assert one == two == [_square_plus(t) for t in tasks]
    assert sorted(seen) == list(range(12))


def test_run_many_reraises_a_task_error_and_rejects_bad_workers():
    with pytest.raises(ZeroDivisionError, match="three"):
        run_many(_fails_on_three, range(6), workers=2, progress=False)
    with pytest.raises(SeasimError, match="workers"):
        run_many(_fails_on_three, range(2), workers=0, progress=False)


def test_rows_are_seeded_per_row_and_cover_the_grid(spec_file):
    spec = load_spec(spec_file)
    rows = spec.rows()
    assert spec.n_rows == len(rows) == 6
    assert [r["k"] for r in rows] == [0.5, 0.5, 0.5, 1.5, 1.5, 1.5]
    assert all(0.5 <= r["m"] <= 1.5 and 0.5 <= r["b"] <= 1.5 for r in rows)
    assert len({r["m"] for r in rows}) == 6
    # a row depends only on (seed, grid point, sample): more samples keep the first rows' draws
    more = parse_spec({**_toml(SPEC), "samples": 5}).rows()
    assert [(r["m"], r["b"]) for r in more[:3]] == [(r["m"], r["b"]) for r in rows[:3]]
    other_seed = parse_spec({**_toml(SPEC), "seed": 12}).rows()
    assert other_seed[0]["m"] != rows[0]["m"]


def _toml(text):
    import tomllib

    return tomllib.loads(text)


def test_seeded_sweep_rows_identical_with_1_and_2_workers_and_dask(spec_file, tmp_path):
    spec = load_spec(spec_file)
    files = {}
    for name, kwargs in (("one", {"workers": 1}), ("two", {"workers": 2}), ("dask", {"workers": 2, "dask": "local"})):
        out = tmp_path / f"{name}.csv"
        result = run_sweep(spec, out, progress=False, **kwargs)
        assert result.complete and result.n_run == 6
        files[name] = out.read_bytes()
    assert files["one"] == files["two"] == files["dask"]
    lines = files["one"].decode().splitlines()
    assert lines[0] == "index,grid,sample,b,k,m,rise_time_s,overshoot_pct,settling_time_s,stable,status"
    assert len(lines) == 7 and all(line.endswith(",ok") for line in lines[1:])


def test_interrupted_sweep_resumes_to_the_same_file(spec_file, tmp_path):
    spec = load_spec(spec_file)
    whole = tmp_path / "whole.csv"
    run_sweep(spec, whole, workers=1, progress=False)

    part = tmp_path / "part.csv"
    first = run_sweep(spec, part, workers=1, progress=False, limit=2)  # stopped after 2 rows
    assert not first.complete and first.n_done == 2 and not part.exists()
    # a kill in the middle of writing a row leaves a torn last line: it is dropped and rerun
    with open(journal_path(part), "a") as f:
        f.write('{"index": 2, "grid": 0, "samp')
    second = run_sweep(spec, part, workers=2, progress=False)
    assert second.complete and second.n_run == 4
    assert part.read_bytes() == whole.read_bytes()
    # a rerun of a finished sweep runs nothing and writes the same file
    third = run_sweep(spec, part, workers=2, progress=False)
    assert third.n_run == 0 and part.read_bytes() == whole.read_bytes()


def test_killed_sweep_loses_at_most_the_runs_in_flight(cli, spec_file, tmp_path):
    text = SPEC.replace("samples = 3", "samples = 20")
    spec_file.write_text(text)
    whole = tmp_path / "whole.csv"
    run_sweep(load_spec(spec_file), whole, workers=2, progress=False)
    out = tmp_path / "killed.csv"
    journal = journal_path(out)
    from conftest import ROOT

    proc = subprocess.Popen(
        [
            sys.executable,
            "-m",
            "seasim.cli",
            "sweep",
            str(spec_file),
            "--out",
            str(out),
            "--workers",
            "1",
            "--no-progress",
        ],
        cwd=ROOT,
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
    )
    deadline = time.monotonic() + 120
    while time.monotonic() < deadline and proc.poll() is None:
        if journal.exists() and journal.read_text().count("\n") >= 4:  # header + 3 rows
            break
        time.sleep(0.01)
    proc.send_signal(signal.SIGKILL)
    proc.wait()
    done = journal.read_text().count("\n") - 1  # complete rows (a torn last line is not one)
    assert 3 <= done < 40 and not out.exists()
    r = cli("sweep", spec_file, "--out", out, "--workers", "2", "--no-progress")
    assert r.returncode == 0, r.stderr
    assert f"{40 - done} run now" in r.stdout or done == 40
    assert out.read_bytes() == whole.read_bytes()


def test_changed_spec_is_refused_when_resuming(spec_file, tmp_path):
    out = tmp_path / "r.csv"
    run_sweep(load_spec(spec_file), out, workers=1, progress=False, limit=1)
    changed = parse_spec({**_toml(SPEC), "seed": 99})
    with pytest.raises(SeasimError, match="--fresh"):
        run_sweep(changed, out, workers=1, progress=False, limit=0)
    assert run_sweep(changed, out, workers=1, progress=False, limit=0, fresh=True).n_done == 0


def test_invalid_parameters_give_a_row_status_not_a_crash(tmp_path):
    # a constant m = -1 is refused when the spec is read; an unbounded normal can still draw one
    spec = parse_spec(
        {
            "scenario": "step",
            "samples": 3,
            "seed": 1,
            "parameters": {"m": {"distribution": "normal", "mean": 0.002, "std": 1.0}},
        }
    )
    result = run_sweep(spec, tmp_path / "bad.csv", workers=1, progress=False)
    bad = [r for r in result.rows if r["m"] <= 0]
    assert result.complete and bad and all(r["status"].startswith("invalid:") for r in bad)
    assert "nan" in (tmp_path / "bad.csv").read_text().splitlines()[1 + bad[0]["index"]]


def test_parquet_results(spec_file, tmp_path):
    pq = pytest.importorskip("pyarrow.parquet")
    spec = parse_spec({**_toml(SPEC), "samples": 1})
    out = tmp_path / "r.parquet"
    run_sweep(spec, out, workers=1, progress=False)
    table = pq.read_table(out)
    assert table.num_rows == 2 and table.column_names[-1] == "status"


@pytest.mark.parametrize(
    "change, field",
    [
        ({"scenario": "walk"}, "scenario"),
        ({"parameters": {"mass": {"distribution": "uniform", "low": 0.5, "high": 1.5}}}, "parameters.mass"),
        ({"samples": -3}, "samples"),
        ({"samples": 2.5}, "samples"),
        ({"seed": -1}, "seed"),
        ({"metrics": ["rise_time_s", "speed"]}, "metrics"),
        ({"options": {"controller": "lqr"}}, "options.controller"),
        ({"options": {"colour": "red"}}, "options.colour"),
        ({"parameters": {"m": {"distribution": "beta"}}}, "parameters.m.distribution"),
        ({"parameters": {"m": {"distribution": "uniform", "low": 1.5, "high": 0.5}}}, "parameters.m.high"),
        ({"parameters": {"m": {"distribution": "uniform", "low": 0.5}}}, "parameters.m.high"),
        ({"parameters": {"m": {"distribution": "normal", "mean": 1.0, "std": 0}}}, "parameters.m.std"),
        ({"parameters": {"k": {"distribution": "grid", "values": []}}}, "parameters.k.values"),
        ({"runs": 5}, "runs"),
    ],
)
def test_malformed_spec_names_the_field(change, field):
    data = {**_toml(SPEC), **change}
    with pytest.raises(SeasimError) as info:
        parse_spec(data)
    assert info.value.field == field


@pytest.mark.parametrize(
    "text, field",
    [
        ('scenario = "walk"\n', "scenario"),
        ('scenario = "step"\n[parameters]\nmass = 1.0\n', "parameters.mass"),
        ('scenario = "step"\nsamples = -4\n', "samples"),
        ('scenario = "step"\nsamples = \n', "sweep file"),
    ],
)
def test_malformed_spec_file_names_the_field(tmp_path, text, field):
    path = tmp_path / "bad.toml"
    path.write_text(text)
    with pytest.raises(SeasimError) as info:
        load_spec(path)
    assert info.value.field == field and field in str(info.value)


@pytest.mark.parametrize(
    "text, field", [('scenario = "walk"\n', "scenario"), ('scenario = "step"\nsamples = -4\n', "samples")]
)
def test_malformed_spec_file_exits_2_with_one_line(cli, tmp_path, text, field):
    path = tmp_path / "bad.toml"
    path.write_text(text)
    r = cli("sweep", path, "--out", tmp_path / "r.csv", "--no-progress")
    assert r.returncode == 2, (r.stdout, r.stderr)
    assert field in r.stderr and "Traceback" not in r.stderr
    assert len(r.stderr.strip().splitlines()) == 1
    assert not (tmp_path / "r.csv").exists()


def test_missing_spec_file_and_bad_out_are_our_errors(tmp_path, spec_file):
    with pytest.raises(SeasimError, match="sweep file"):
        load_spec(tmp_path / "nope.toml")
    with pytest.raises(SeasimError, match="--out"):
        run_sweep(load_spec(spec_file), tmp_path / "r.xlsx", workers=1, progress=False)


def test_journal_lines_are_json_rows(spec_file, tmp_path):
    out = tmp_path / "r.csv"
    run_sweep(load_spec(spec_file), out, workers=1, progress=False, limit=2)
    lines = journal_path(out).read_text().splitlines()
    header = json.loads(lines[0])
    assert header["fingerprint"] == load_spec(spec_file).fingerprint
    assert [json.loads(line)["index"] for line in lines[1:]] == [0, 1]
    assert os.path.getsize(journal_path(out)) > 0


def test_step_study_runs_the_hinf_law(tmp_path):
    pytest.importorskip("seasim.design")
    spec = parse_spec(
        {
            "scenario": "step",
            "samples": 1,
            "options": {"controller": "hinf", "duration_s": 0.1},
            "parameters": {"m": 1.5, "b": 0.5, "k": 1.5},
        }
    )
    result = run_sweep(spec, tmp_path / "h.csv", workers=1, progress=False)
    row = result.rows[0]
    assert row["status"] == "ok" and row["stable"] and 0 < row["rise_time_s"] < 0.1
