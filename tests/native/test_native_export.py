"""seasim export-c: the generated C99 module compiles strictly and replays the Python controller."""

import json
import subprocess

import numpy as np
import pytest

from seasim.cli import main
from seasim.commands.export_c import TOLERANCE, claw_from_design, python_commands, reference_inputs
from seasim.design.ctrlfile import load_controller, save_controller
from seasim.design.pipeline import design_force, design_impedance
from seasim.native.build import STRICT_FLAGS, build, find_compiler
from seasim.native.export import compare, run_test_program
from seasim.params import PAPER_SEA

needs_cc = pytest.mark.skipif(find_compiler() is None, reason="no C compiler on PATH")


@pytest.fixture(scope="module", params=["force", "impedance"])
def ctrl_file(request, tmp_path_factory):
    f = design_force if request.param == "force" else design_impedance
    path = tmp_path_factory.mktemp("ctrl") / f"{request.param}.json"
    save_controller(f(PAPER_SEA, "paper", 2000, analyse=False), path)
    return path


@needs_cc
def test_export_compiles_strictly_and_matches_python(ctrl_file, tmp_path, capsys):
    out = tmp_path / "c"
    assert main(["export-c", str(ctrl_file), "--out", str(out), "--prefix", "drive", "--json"]) == 0
    report = json.loads(capsys.readouterr().out)
    assert {"drive.h", "drive.c", "drive_test.c", "drive_ref.csv"} <= {p.name for p in out.iterdir()}
    assert report["checked"] and report["passed"]
    assert report["float64_vs_python"]["max_rel_diff"] <= TOLERANCE
    text = (out / "drive.c").read_text()
    for needle in ("gamma:", "weights:", "seasim version:", "exported:", "Rate: 2000 Hz", "+-2600 N"):
        assert needle in text
    # the written files alone, compiled by hand with the strict flags, replay the written trace
    exe = tmp_path / "drive_test"
    subprocess.run(
        ["cc", *STRICT_FLAGS, str(out / "drive.c"), str(out / "drive_test.c"), "-o", str(exe)],
        check=True,
        capture_output=True,
    )
    res = subprocess.run([str(exe), str(out / "drive_ref.csv")], capture_output=True, text=True, check=True)
    got = np.array([float(line.split(",")[0]) for line in res.stdout.splitlines()])
    rows = np.loadtxt(out / "drive_ref.csv", delimiter=",", comments="#")
    assert len(got) == len(rows) and np.max(np.abs(got)) == pytest.approx(PAPER_SEA.f_max)  # the clip ran
    assert compare(got, rows[:, -1])["max_rel_diff"] <= TOLERANCE


@needs_cc
def test_float32_deviation_is_reported_and_small(ctrl_file, tmp_path, capsys):
    assert main(["export-c", str(ctrl_file), "--out", str(tmp_path), "--float32", "--json"]) == 0
    report = json.loads(capsys.readouterr().out)
    dev = report["float32_vs_python_float64"]
    assert 0 < dev["max_rel_diff"] < 1e-4  # float32 differs, but by float32 rounding only
    assert "float " in (tmp_path / f"{report['prefix']}.h").read_text()


@needs_cc
def test_hanus_export_matches_the_exo_loop(tmp_path):
    path = tmp_path / "f.json"
    save_controller(design_force(PAPER_SEA, "paper", 2000, analyse=False), path)
    d = load_controller(path)
    law = claw_from_design(d, path, "hanus")
    v = reference_inputs(d)
    ref = python_commands(d, v, "hanus")
    assert compare(run_test_program(law, v, "hanus_t")[:, 0], ref[:, 0])["max_rel_diff"] <= TOLERANCE
    # the check can fail: the unconditioned law differs from the conditioned one after saturation
    plain = claw_from_design(d, path, "none")
    assert compare(run_test_program(plain, v, "plain_t")[:, 0], ref[:, 0])["max_rel_diff"] > 1e-6


@needs_cc
def test_strict_flags_reject_bad_c():
    from seasim.native.build import CompileError

    with pytest.raises(CompileError):
        build({"bad.c": "int f(void) { int unused; return 0; }\n"}, "bad", "program", flags=STRICT_FLAGS)


def test_bad_prefix_is_one_line_error(ctrl_file, tmp_path, capsys):
    assert main(["export-c", str(ctrl_file), "--out", str(tmp_path), "--prefix", "9bad"]) == 2
    assert "--prefix" in capsys.readouterr().err


def test_literals_round_trip():
    from seasim.native.codegen import c_number

    for x in (0.1, 1 / 3, -2.5e-300, 1e300, 7.0):
        assert float(c_number(x)) == x
