"""A battery of hostile inputs: sweep files and journals, output paths, numbers, controller files.

Every row runs through the CLI's one error handler (``seasim.cli.main`` in this process, or
:func:`seasim.cli.guarded` for the library entry points; a few rows in a subprocess) and is
checked for: exit code 2 (or 3 for divergence), exactly one line on standard error naming the
option or path, no traceback, no new regular file (nothing incomplete under a final name, no
temporary file left), every special file of the folder still what it was, and under 30 s.
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import time
from pathlib import Path

import pytest
from bad_inputs_sweep_specs import OK_SPEC, SPEC_FIELDS, SPECS
from conftest import ROOT

from seasim import cli
from seasim.atomic import TEMP_TAG

# (argv, words the line must contain, exit code); {d}: the folder of SPECS and special files
SWEEP_ROWS = [(["sweep", "{d}/" + name], [SPEC_FIELDS[name]], 2) for name in SPECS]

OUTPUT_ROWS = [
    # sweep --out and options
    (["sweep", "{d}/ok.toml", "--out", "{d}/dir.csv"], ["--out", "dir.csv", "directory"], 2),
    (["sweep", "{d}/ok.toml", "--out", "{d}/fifo.csv"], ["--out", "fifo.csv", "FIFO"], 2),
    (["sweep", "{d}/ok.toml", "--out", "{d}/link.csv"], ["--out", "link.csv", "symbolic link"], 2),
    (["sweep", "{d}/ok.toml", "--out", "{d}/dangling.csv"], ["--out", "dangling.csv"], 2),
    (["sweep", "{d}/ok.toml", "--out", "{d}/file/x.csv"], ["--out", "x.csv"], 2),
    (["sweep", "{d}/ok.toml", "--out", "{d}/x.txt"], ["--out", "x.txt", ".csv"], 2),
    (["sweep", "{d}/ok.toml", "--out", "{d}/jdir.csv"], ["journal", "jdir.csv.rows.jsonl", "directory"], 2),
    (["sweep", "{d}/ok.toml", "--out", "{d}/jfifo.csv"], ["journal", "jfifo.csv.rows.jsonl", "FIFO"], 2),
    (["sweep", "{d}/ok.toml", "--out", "{d}/j_garbage.csv"], ["journal", "line 2"], 2),
    (["sweep", "{d}/ok.toml", "--out", "{d}/j_array.csv"], ["journal", "not a row"], 2),
    (["sweep", "{d}/ok.toml", "--out", "{d}/j_index_str.csv"], ["journal", "not a row"], 2),
    (["sweep", "{d}/ok.toml", "--out", "{d}/j_index_big.csv"], ["journal", "not a row"], 2),
    (["sweep", "{d}/ok.toml", "--out", "{d}/j_no_status.csv"], ["journal", "not a row"], 2),
    (["sweep", "{d}/ok.toml", "--out", "{d}/j_header.csv"], ["journal"], 2),
    (["sweep", "{d}/ok.toml", "--out", "{d}/j_binary.csv"], ["journal"], 2),
    (["sweep", "{d}/ok.toml", "--out", "{d}/j_deep.csv"], ["journal"], 2),
    (["sweep", "{d}/ok.toml", "--out", "{d}/j_other_spec.csv"], ["sweep file", "--fresh"], 2),
    (["sweep", "{d}/ok.toml", "--dask", "not a url"], ["--dask", "not a url"], 2),
    (["sweep", "{d}/ok.toml", "--dask", "http://host:8786"], ["--dask", "http"], 2),
    (["sweep", "{d}/ok.toml", "--dask", "tcp://host"], ["--dask", "tcp://host"], 2),
    (["sweep", "{d}/ok.toml", "--dask", "tcp://host:99999"], ["--dask"], 2),
    (["sweep", "{d}/ok.toml", "--dask", ""], ["--dask"], 2),
    (["sweep", "{d}/ok.toml", "--dask", "tcp://:8786"], ["--dask"], 2),
    (["sweep", "{d}/ok.toml", "--workers", "0"], ["--workers"], 2),
    (["sweep", "{d}/ok.toml", "--workers", "-1"], ["--workers"], 2),
    (["sweep", "{d}/ok.toml", "--workers", "100000"], ["--workers"], 2),
    (["sweep", "{d}/ok.toml", "--workers", "two"], ["--workers"], 2),
    (["sweep", "{d}/ok.toml", "--limit", "-1"], ["--limit"], 2),
    (["sweep", "{d}/ok.toml", "--limit", "1e3"], ["--limit"], 2),
    (["sweep", "{d}/ok.toml", "--out", "{d}/" + "n" * 300 + ".csv"], ["--out", "File name too long"], 2),
    (["design", "force", "--out", "{d}/" + "n" * 300 + ".json"], ["--out", "File name too long"], 2),
    (["run", "pid_step", "--out", "{d}/o", "--video", "{d}/" + "n" * 300 + ".mp4"], ["--video", "too long"], 2),
    (["sweep", "{d}/missing.toml"], ["sweep file", "missing.toml"], 2),
    (["sweep", "{d}/dir.csv"], ["sweep file", "dir.csv"], 2),
    (["sweep", "{d}/fifo.toml"], ["sweep file", "fifo.toml", "FIFO"], 2),
    (["sweep", "/dev/zero"], ["sweep file", "/dev/zero", "character device"], 2),
    (["sweep", "{d}/loop.toml"], ["sweep file", "loop.toml"], 2),
    # design
    (["design", "force", "--order", "1000000"], ["--order = 1000000"], 2),
    (["design", "force", "--order", "-1"], ["--order = -1"], 2),
    (["design", "force", "--order", "1e3"], ["--order", "invalid int"], 2),
    (["design", "force", "--rate", "0"], ["--rate = 0"], 2),
    (["design", "force", "--rate", "-1000"], ["--rate = -1000"], 2),
    (["design", "force", "--rate", "3000"], ["--rate = 3000"], 2),
    (["design", "force", "--rate", "99999999999999999999"], ["--rate = 99999999999999999999"], 2),
    (["design", "force", "--rate", "1e9"], ["--rate", "invalid int"], 2),
    (["design", "force", "--rate", "nan"], ["--rate", "invalid int"], 2),
    (["design", "force", "--weights", "magic"], ["--weights", "invalid choice"], 2),
    (["design", "force", "--out", "{d}/fifo.json"], ["--out", "fifo.json", "FIFO"], 2),
    (["design", "force", "--out", "{d}/link.json"], ["--out", "link.json", "symbolic link"], 2),
    (["design", "force", "--out", "{d}/dangling.json"], ["--out", "dangling.json"], 2),
    (["design", "force", "--out", "{d}/dir.json"], ["--out", "dir.json", "directory"], 2),
    (["design", "impedance", "--out", "{d}/fifo.json"], ["--out", "fifo.json"], 2),
    (["design", "force", "--plots", "{d}/file"], ["--plots", "file"], 2),
    # reproduce
    (["reproduce", "--rate", "0", "--out", "{d}/r"], ["--rate = 0.0"], 2),
    (["reproduce", "--rate", "nan", "--out", "{d}/r"], ["--rate = nan"], 2),
    (["reproduce", "--rate", "inf", "--out", "{d}/r"], ["--rate = inf"], 2),
    (["reproduce", "--rate", "1e-400", "--out", "{d}/r"], ["--rate = 0.0"], 2),
    (["reproduce", "--rate", "1e308", "--out", "{d}/r"], ["--rate = 1e+308"], 2),
    (["reproduce", "--rate", "-5", "--out", "{d}/r"], ["--rate = -5.0"], 2),
    (["reproduce", "--rate", "3000", "--out", "{d}/r"], ["--rate = 3000.0"], 2),
    (["reproduce", "--rate", "2500.5", "--out", "{d}/r"], ["--rate = 2500.5"], 2),
    (["reproduce", "--workers", "100000", "--out", "{d}/r"], ["--workers = 100000"], 2),
    (["reproduce", "--workers", "-3", "--out", "{d}/r"], ["--workers = -3"], 2),
    (["reproduce", "--weights", "", "--out", "{d}/r"], ["--weights"], 2),
    (["reproduce", "--weights", "paper,paper", "--out", "{d}/r"], ["--weights"], 2),
    (["reproduce", "--weights", "bogus", "--out", "{d}/r"], ["--weights"], 2),
    (["reproduce", "--out", "{d}/file"], ["--out", "file"], 2),
    (["reproduce", "--out", "{d}/file/sub"], ["--out", "sub"], 2),
    # validate, bench
    (["validate", "--timestep", "0"], ["--timestep = 0.0"], 2),
    (["validate", "--timestep", "nan"], ["--timestep = nan"], 2),
    (["validate", "--timestep", "inf"], ["--timestep = inf"], 2),
    (["validate", "--timestep", "1"], ["--timestep = 1.0"], 2),
    (["validate", "--timestep=-1e-4"], ["--timestep = -0.0001"], 2),
    (["validate", "--timestep", "1e-400"], ["--timestep = 0.0"], 2),
    (["validate", "--timestep", "fast"], ["--timestep", "invalid float"], 2),
    (["validate", "--integrator", "leapfrog"], ["--integrator", "invalid choice"], 2),
    (["bench", "--bogus"], ["unrecognized arguments", "--bogus"], 2),
    (["bench", "extra"], ["unrecognized arguments", "extra"], 2),
    # scenario output paths (checked before anything runs)
    (["run", "pid_step", "--out", "{d}/o", "--video", "{d}/fifo.mp4"], ["--video", "fifo.mp4", "FIFO"], 2),
    (["run", "pid_step", "--out", "{d}/o", "--video", "{d}/link.mp4"], ["--video", "link.mp4"], 2),
    (["run", "pid_step", "--out", "{d}/o", "--video", "{d}/dir.mp4"], ["--video", "dir.mp4"], 2),
    (["run", "pid_step", "--out", "{d}/o", "--video", "{d}/file/v.mp4"], ["--video", "v.mp4"], 2),
    (["run", "pid_step", "--out", "{d}/o", "--rerun-save", "{d}/fifo.rrd"], ["--rerun-save", "fifo.rrd"], 2),
    (["run", "pid_step", "--out", "{d}/o", "--rerun-save", "{d}/link.rrd"], ["--rerun-save", "link.rrd"], 2),
    (["run", "pid_step", "--out", "{d}/o", "--rerun-save", "{d}/dir.rrd"], ["--rerun-save", "dir.rrd"], 2),
    (["run", "pid_step", "--out", "{d}/file"], ["--out", "file"], 2),
    (["run", "pid_step", "--out", "{d}/file/sub"], ["--out", "sub"], 2),
    (["run", "pid_step", "--trace-format", "hdf5"], ["--trace-format", "invalid choice"], 2),
    (["run"], ["scenario = None"], 2),
    # scenario options: finite, in range, bounded work (typed scenario options)
    (["run", "closed_loop_bode", "--frequencies", "100000000"], ["--frequencies = 100000000"], 2),
    (["run", "exo_gait", "--rate", "1e9"], ["--rate = 1000000000.0"], 2),
    (["run", "exo_gait", "--rate", "nan"], ["--rate = nan"], 2),
    (["run", "force_disturbance", "--rate", "1e-400"], ["--rate = 0.0"], 2),
    (["run", "force_disturbance", "--rate", "1e308"], ["--rate = 1e+308"], 2),
    (["run", "force_disturbance", "--rate", "nan"], ["--rate = nan"], 2),
    (["run", "impedance_trapezoid", "--rate", "inf"], ["--rate = inf"], 2),
    (["run", "exo_transparency", "--rate", "1e9"], ["--rate = 1000000000.0"], 2),
    (["run", "step_uncertainty", "--seed", "-1"], ["--seed = -1"], 2),
    (["run", "step_uncertainty", "--samples", "100000000"], ["--samples = 100000000"], 2),
    (["run", "pid_step", "--duration", "1e308"], ["--duration = 1e+308"], 2),
    (["run", "pid_step", "--duration", "nan"], ["--duration = nan"], 2),
    (["run", "--bogus"], ["unrecognized arguments", "--bogus"], 2),
]

# issue 29, round three: classes 3 to 9 (docs/reliability.md, "Round three")
ROUND_THREE_ROWS = [
    # 3: --workers bounded for every command when parsed (OneLineParser), before any work
    (["robust", "analyse", "force", "--workers", "100000"], ["--workers = 100000", "[1, 1024]"], 2),
    (["robust", "analyse", "force", "--workers", "0"], ["--workers = 0", "[1, 1024]"], 2),
    (["robust", "check", "force", "--workers", "-1"], ["--workers = -1"], 2),
    (["run", "step_uncertainty", "--workers", "5000"], ["--workers = 5000"], 2),
    (["reproduce", "--workers", "0", "--out", "{d}/r"], ["--workers = 0"], 2),
    # 4: a number beyond float in a --float32 export: refused before anything is generated
    (["export-c", "{d}/f32_overflow.json", "--out", "{d}/e", "--float32"], ["f32_overflow.json", "--float32"], 2),
    # 6, 7: huge values in a measured CSV; checks that need the run leave no simulated run behind
    (["compare", "{d}/m_huge.csv", "--scenario", "pid_step", "--out", "{d}/c1"], ["m_huge.csv", "1e+09"], 2),
    (
        ["compare", "{d}/m_badcol.csv", "--scenario", "pid_step", "--duration", "0.2", "--out", "{d}/c2"],
        ["MEASURED.csv column", "bogus"],
        2,
    ),
    (
        ["compare", "{d}/m_ok.csv", "--scenario", "pid_step", "--duration", "0.2", "--trace", "no", "--out", "{d}/c3"],
        ["--trace = 'no'"],
        2,
    ),
    # 8: typed text fields in SEA files; 9 and ranges: every SEA / drive field in a physical range
    (["size", "--sea", "{d}/motor_list.toml", "--out", "{d}/s"], ["motor_list.toml", "drive.motor", "string"], 2),
    (["size", "--sea", "{d}/motor_escape.toml", "--out", "{d}/s"], ["drive.motor", "printable"], 2),
    (["size", "--sea", "{d}/mode_number.toml", "--out", "{d}/s"], ["drive.mode"], 2),
    (["size", "--sea", "{d}/mass_huge.toml", "--out", "{d}/s"], ["SEAParams.m_m = 1e+308", "kg"], 2),
    (["run", "pid_step", "--sea-params", "{d}/k_absurd.toml", "--out", "{d}/o"], ["SEAParams.k_s", "N/m"], 2),
    (["design", "force", "--sea-params", "{d}/ee_tiny.toml"], ["SEAParams.ee_mass", "kg"], 2),
    (["size", "--sea", "{d}/supply_huge.toml", "--out", "{d}/s"], ["drive.supply_voltage_V", "V"], 2),
    (["size", "--sea", "{d}/tau_huge.toml", "--out", "{d}/s"], ["drive.thermal.tau_winding_s", " s"], 2),
]

CONTROLLER_FILES = {  # name -> change to a valid controller file (a dict -> dict function), or raw bytes
    "not_json.json": b"{ not json",
    "binary.json": bytes(range(256)),
    "empty.json": b"",
    "list_root.json": b"[1, 2, 3]",
    "deep.json": b"[" * 100_000 + b"]" * 100_000,
    "nan_A.json": lambda d: d["runtime"]["A"][0].__setitem__(0, float("nan")),
    "inf_B.json": lambda d: d["runtime"]["B"][0].__setitem__(0, float("inf")),
    "huge_C.json": lambda d: d["runtime"]["C"][0].__setitem__(0, 1e300),
    "unstable_A.json": lambda d: d["runtime"]["A"][0].__setitem__(0, 5.0),
    "unstable_cont.json": lambda d: d["continuous"]["A"][0].__setitem__(0, 1e3),
    "missing_runtime.json": lambda d: d.pop("runtime"),
    "missing_params.json": lambda d: d.pop("params"),
    "A_string.json": lambda d: d["runtime"].__setitem__("A", "eye"),
    "A_wrong_shape.json": lambda d: d["runtime"].__setitem__("A", [[1.0]]),
    "n_huge.json": lambda d: d["runtime"].__setitem__("n", 10**9),
    "n_negative.json": lambda d: d["runtime"].__setitem__("n", -1),
    "n_bool.json": lambda d: d["runtime"].__setitem__("n", True),
    "runtime_list.json": lambda d: d.__setitem__("runtime", [1, 2]),
    "rate_bool.json": lambda d: d.__setitem__("rate_hz", True),
    "rate_nan.json": lambda d: d.__setitem__("rate_hz", float("nan")),
    "rate_zero.json": lambda d: d.__setitem__("rate_hz", 0),
    "gamma_nan.json": lambda d: d.__setitem__("gamma", float("nan")),
    "gamma_str.json": lambda d: d.__setitem__("gamma", "small"),
    "kind_bad.json": lambda d: d.__setitem__("kind", "position"),
    "version_bad.json": lambda d: d.__setitem__("version", 99),
    "format_bad.json": lambda d: d.__setitem__("format", "matlab"),
    "params_str.json": lambda d: d.__setitem__("params", "paper"),
    "destabilising.json": lambda d: [
        row.__setitem__(i, -50 * v) for row in d["runtime"]["D"] for i, v in enumerate(row)
    ],
}


def _special_files(d: Path) -> None:
    (d / "file").write_text("not a folder")
    (d / "real.txt").write_text("keep")
    for name in ("fifo.csv", "fifo.json", "fifo.mp4", "fifo.rrd", "fifo.toml", "jfifo.csv.rows.jsonl"):
        os.mkfifo(d / name)
    for name in ("link.csv", "link.json", "link.mp4", "link.rrd"):
        (d / name).symlink_to(d / "real.txt")
    for name in ("dangling.csv", "dangling.json"):
        (d / name).symlink_to(d / "nowhere")
    (d / "loop.toml").symlink_to(d / "loop.toml")
    for name in ("dir.csv", "dir.json", "dir.mp4", "dir.rrd", "jdir.csv.rows.jsonl"):
        (d / name).mkdir()


def _journals(d: Path) -> None:
    from seasim.sweep import parse_spec
    from seasim.sweep.spec import tomllib

    fp = parse_spec(tomllib.loads(OK_SPEC)).fingerprint
    head = json.dumps({"seasim_sweep_journal": 1, "fingerprint": fp}) + "\n"
    journals = {
        "j_garbage": head + "{{{ not json\n" + '{"index": 0, "status": "ok"}\n',
        "j_array": head + "[1, 2]\n",
        "j_index_str": head + '{"index": "0", "status": "ok"}\n',
        "j_index_big": head + '{"index": 1000000000, "status": "ok"}\n',
        "j_no_status": head + '{"index": 0}\n',
        "j_header": '{"hello": 1}\n',
        "j_binary": "\x00\x01\x02\n\x03\n",
        "j_deep": head + "[" * 100_000 + "]" * 100_000 + "\n",
        "j_other_spec": json.dumps({"seasim_sweep_journal": 1, "fingerprint": "0" * 64}) + "\n",
    }
    for name, text in journals.items():
        (d / f"{name}.csv.rows.jsonl").write_text(text)


def _controller_files(d: Path) -> None:
    from seasim.design.ctrlfile import design_to_dict
    from seasim.design.pipeline import design
    from seasim.params import PAPER_SEA

    good = design_to_dict(design("force", PAPER_SEA, "paper", 10000, order=3))
    (d / "good.json").write_text(json.dumps(good))
    for name, change in CONTROLLER_FILES.items():
        if isinstance(change, bytes):
            (d / name).write_bytes(change)
            continue
        data = json.loads(json.dumps(good))
        change(data)
        (d / name).write_text(json.dumps(data))


SEA_FILES = {
    "motor_list.toml": "[drive]\nmotor = [1, 2]\n",
    "motor_escape.toml": '[drive]\nmotor = "RE 40 \\u001b[2J"\n',
    "mode_number.toml": "[drive]\nmode = 3\n",
    "mass_huge.toml": "[sea]\nm_m = 1e308\n",
    "k_absurd.toml": "[sea]\nk_s = 1e15\n",
    "ee_tiny.toml": "[sea]\nee_mass = 1e-9\n",
    "supply_huge.toml": "[drive]\nsupply_voltage_V = 1e9\n",
    "tau_huge.toml": "[drive.thermal]\ntau_winding_s = 1e300\n",
}

MEASURED_FILES = {
    "m_huge.csv": "t_s,F_l_N\n0,0\n0.1,1e308\n0.2,-1e308\n",
    "m_badcol.csv": "t_s,F_l_N,bogus\n0,0,0\n0.1,1,1\n0.2,2,2\n",
    "m_ok.csv": "t_s,F_l_N\n0,0\n0.1,1\n0.2,2\n",
}


def _round_three_files(d: Path) -> None:
    for name, text in {**SEA_FILES, **MEASURED_FILES}.items():
        (d / name).write_text(text)
    good = json.loads((d / "good.json").read_text())
    rt = good["runtime"]  # the same transfer function, a realisation whose B does not fit a float
    rt["B"] = [[v * 1e45 for v in row] for row in rt["B"]]
    rt["C"] = [[v * 1e-45 for v in row] for row in rt["C"]]
    (d / "f32_overflow.json").write_text(json.dumps(good))


@pytest.fixture(scope="module")
def battery(tmp_path_factory):
    d = tmp_path_factory.mktemp("battery")
    for name, content in SPECS.items():
        (d / name).write_bytes(content if isinstance(content, bytes) else content.encode())
    (d / "ok.toml").write_text(OK_SPEC)
    _special_files(d)
    _journals(d)
    _controller_files(d)
    _round_three_files(d)
    return d


def _snapshot(d: Path) -> dict:
    out = {}
    for root, dirs, files in os.walk(d):
        for name in dirs + files:
            p = Path(root) / name
            st = os.lstat(p)
            out[str(p.relative_to(d))] = (st.st_mode, st.st_size, st.st_mtime_ns)
    return out


def _stderr_lines(err: str) -> list[str]:
    """What a terminal shows: the last carriage-return segment of each line (progress bars), non-empty."""
    return [line.split("\r")[-1].strip() for line in err.split("\n") if line.split("\r")[-1].strip()]


def _check(d: Path, before: dict, rc, err: str, words, code, seconds):
    lines = _stderr_lines(err)
    assert rc == code, (rc, err)
    assert len(lines) == 1, err
    assert "Traceback" not in err
    assert lines[0].startswith("seasim: "), lines
    for w in words:
        assert w in lines[0], (w, lines[0])
    after = _snapshot(d)
    for path, (mode, size, mtime) in before.items():  # nothing replaced, nothing changed
        assert path in after and after[path][0] == mode, path
        if not path.endswith("rows.jsonl"):
            assert after[path] == (mode, size, mtime), path
    new = [p for p in after if p not in before]
    assert not [p for p in new if TEMP_TAG in p], new
    assert all(os.path.isdir(d / p) for p in new), new  # folders may be made, no file under a final name
    assert (d / "real.txt").read_text() == "keep"
    assert seconds < 30


def _call(argv):
    try:
        return cli.main(argv)
    except SystemExit as exc:  # argparse usage errors
        return exc.code


ROWS = SWEEP_ROWS + OUTPUT_ROWS + ROUND_THREE_ROWS


def test_the_battery_is_large_enough():
    assert set(SPEC_FIELDS) == set(SPECS)
    assert len(ROWS) + len(CONTROLLER_FILES) + len(SUBPROCESS_ROWS) >= 150


@pytest.mark.parametrize("argv, words, code", ROWS, ids=[" ".join(r[0])[:60] for r in ROWS])
def test_bad_input(argv, words, code, battery, capsys, monkeypatch, tmp_path):
    monkeypatch.chdir(tmp_path)
    argv = [a.replace("{d}", str(battery)) for a in argv]
    words = [w.replace("{d}", str(battery)) for w in words]
    before = _snapshot(battery)
    t = time.monotonic()
    rc = _call(argv)
    seconds = time.monotonic() - t
    _check(battery, before, rc, capsys.readouterr().err, words, code, seconds)
    assert not (tmp_path / "MUJOCO_LOG.TXT").exists()


@pytest.mark.parametrize("name", sorted(CONTROLLER_FILES))
def test_bad_controller_file(name, battery, capsys):
    from seasim.design.ctrlfile import load_controller

    before = _snapshot(battery)
    t = time.monotonic()
    rc = cli.guarded(lambda: load_controller(battery / name))
    _check(battery, before, rc, capsys.readouterr().err, [], 2, time.monotonic() - t)


def test_the_good_controller_file_loads(battery):
    from seasim.design.ctrlfile import load_controller

    assert load_controller(battery / "good.json").kind == "force"


def test_order_above_the_synthesised_one_is_refused_not_clamped(battery, capsys):
    before = _snapshot(battery)
    rc = _call(["design", "force", "--order", "40", "--out", str(battery / "new.json")])
    _check(battery, before, rc, capsys.readouterr().err, ["--order = 40", "order of the synthesised"], 2, 0)


def test_a_second_sweep_on_the_same_out_is_refused(battery, capsys, tmp_path):
    from seasim.sweep import RowStore, journal_path, parse_spec
    from seasim.sweep.spec import tomllib

    out = tmp_path / "r.csv"
    spec = parse_spec(tomllib.loads(OK_SPEC))
    with RowStore(journal_path(out), spec.fingerprint):
        rc = _call(["sweep", str(battery / "ok.toml"), "--out", str(out)])
    err = _stderr_lines(capsys.readouterr().err)
    assert rc == 2 and len(err) == 1 and "another seasim sweep" in err[0] and not out.exists()


SUBPROCESS_ROWS = [
    (["sweep", "/dev/zero"], ["sweep file", "/dev/zero"]),
    (["design", "force", "--out", "{d}/fifo.json"], ["--out", "fifo.json"]),
    (["run", "pid_step", "--out", "{d}/o", "--video", "{d}/fifo.mp4"], ["--video", "fifo.mp4"]),
    (["reproduce", "--rate", "nan", "--out", "{d}/r"], ["--rate = nan"]),
]


def test_file_too_large_is_one_line_naming_the_path(battery, tmp_path):
    out = tmp_path / "big.json"
    res = subprocess.run(
        f"ulimit -f 1; exec {sys.executable} -m seasim.cli design force --out {out}",
        shell=True,
        capture_output=True,
        text=True,
        cwd=tmp_path,
        timeout=120,
        env={**os.environ, "PYTHONPATH": str(ROOT)},
    )
    lines = _stderr_lines(res.stderr)
    assert res.returncode == 2 and len(lines) == 1 and "big.json" in lines[0] and "File too large" in lines[0], (
        res.stderr
    )
    assert not out.exists() and not list(tmp_path.glob(f".big.json{TEMP_TAG}*"))


@pytest.mark.parametrize("argv, words", SUBPROCESS_ROWS, ids=[" ".join(r[0])[:40] for r in SUBPROCESS_ROWS])
def test_bad_input_end_to_end(argv, words, battery, tmp_path):
    argv = [a.replace("{d}", str(battery)) for a in argv]
    before = _snapshot(battery)
    t = time.monotonic()
    res = subprocess.run(
        [sys.executable, "-m", "seasim.cli", *argv],
        capture_output=True,
        text=True,
        cwd=tmp_path,
        timeout=60,
        env={**os.environ, "PYTHONPATH": str(ROOT)},
    )
    _check(battery, before, res.returncode, res.stderr, words, 2, time.monotonic() - t)
    assert not (tmp_path / "MUJOCO_LOG.TXT").exists()


def _run_shell(command: str, cwd: Path, **env: str) -> subprocess.CompletedProcess:
    return subprocess.run(
        command,
        shell=True,
        capture_output=True,
        text=True,
        cwd=cwd,
        timeout=120,
        env={**os.environ, "PYTHONPATH": str(ROOT), **env},
    )


SEASIM = f"{sys.executable} -m seasim.cli"

ROUND_THREE_SUBPROCESS = [
    # 5: a closed standard output: one line, exit 2, before any work (no controller file written)
    ("design force --json --out {d}/closed.json >&-", ["standard output", "closed"], {}),
    ("list >&-", ["standard output"], {}),
    # 4: a C compiler that fails (--native on): one line naming CC, exit 2
    ("run pid_step --native on --duration 0.1 --out {d}/n", ["CC", "'false'", "--native off"], {"CC": "false"}),
    # 9: --viewer on a display that cannot be reached: exit 2, not MuJoCo's exit 1 and three lines
    ("run pid_step --viewer --duration 0.1 --out {d}/v", ["--viewer", ":99"], {"DISPLAY": ":99"}),
]


@pytest.mark.parametrize("command, words, env", ROUND_THREE_SUBPROCESS, ids=[r[0][:40] for r in ROUND_THREE_SUBPROCESS])
def test_round_three_end_to_end(command, words, env, battery, tmp_path):
    if "SEASIM_CACHE" not in env:  # a fresh build cache: CC=false must really be asked
        env = {**env, "SEASIM_CACHE": str(tmp_path / "cache")}
    before = _snapshot(battery)
    t = time.monotonic()
    res = _run_shell(f"exec {SEASIM} {command.replace('{d}', str(battery))}", tmp_path, **env)
    _check(battery, before, res.returncode, res.stderr, words, 2, time.monotonic() - t)
    assert not (battery / "closed.json").exists()


def test_non_ascii_out_under_an_ascii_locale_runs(tmp_path):
    """6: a path the terminal cannot encode is printed with backslash escapes, not a UnicodeEncodeError."""
    out = tmp_path / "\u00e9t\u00e9"
    res = _run_shell(
        f"exec {SEASIM} run pid_step --duration 0.2 --out '{out}'", tmp_path, LC_ALL="C", PYTHONIOENCODING="ascii"
    )
    assert res.returncode == 0 and not res.stderr.strip(), res.stderr
    assert "\\xe9t\\xe9" in res.stdout and (out / "metrics.json").is_file()


def test_tex_markup_in_a_motor_name_is_drawn_as_text(battery, tmp_path, capsys):
    """6: text from an input file that mathtext cannot parse is escaped by the one sanitiser (viz.plotting)."""
    (tmp_path / "tex.toml").write_text('[drive]\nmotor = "$\\\\frac{$ RE 40"\n')
    rc = cli.main(["size", "--sea", str(tmp_path / "tex.toml"), "--out", str(tmp_path / "s"), "--no-propose"])
    assert rc == 0, capsys.readouterr().err
    assert (tmp_path / "s" / "size_envelopes.png").stat().st_size > 0

    from seasim.viz.plotting import plain_texts, plt

    fig, ax = plt.subplots()
    ax.set_title("$\\frac{$")
    ax.set_ylabel("$W_e^{-1}$")
    assert plain_texts(fig) == 1
    assert ax.get_title() == "\\$\\frac{\\$" and ax.get_ylabel() == "$W_e^{-1}$"
    plt.close(fig)


def test_every_workers_option_is_bounded_when_parsed():
    """3: one place bounds --workers (seasim.errors.OneLineParser): every command and scenario that has one."""
    from seasim import scenarios
    from seasim.errors import MAX_WORKERS, SeasimError, check_workers

    assert check_workers(None) is None and check_workers(MAX_WORKERS) == MAX_WORKERS
    for bad in (0, -1, MAX_WORKERS + 1, True, 2.0):
        with pytest.raises(SeasimError):
            check_workers(bad)
    parsers = []

    def walk(parser):
        parsers.append(parser)
        for action in parser._actions:
            if isinstance(action, argparse._SubParsersAction):  # subcommands (and robust's actions)
                for sub in action.choices.values():
                    walk(sub)

    walk(cli.build_parser())
    for name in scenarios.SCENARIOS:
        walk(scenarios.parser_for(name))
    from seasim.errors import OneLineParser

    assert all(isinstance(p, OneLineParser) for p in parsers)
    assert sum("--workers" in a.option_strings for p in parsers for a in p._actions) >= 4
