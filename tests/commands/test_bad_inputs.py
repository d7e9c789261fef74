"""Table of bad inputs across the CLI: each ends with one line naming the field, exit code 2, no traceback.

The rows run in this process (``seasim.cli.main``); three subprocess rows prove the end-to-end
behaviour (no traceback; ``--debug`` shows it).
"""

from __future__ import annotations

import pytest

from seasim import cli

URDF_OK_HEAD = '<robot name="r"><link name="a"/><link name="b"/>'

FILES = {
    "bad_syntax.toml": 'scenario = "step"\nseed = \n',
    "unknown_key.toml": 'scenario = "step"\nbogus = 1\n',
    "bad_seed.toml": 'scenario = "step"\nseed = -1\n',
    "bad_samples.toml": 'scenario = "step"\nsamples = 0\n',
    "bad_range.toml": 'scenario = "step"\n[parameters]\nm = { distribution = "uniform", low = 1.5, high = 0.5 }\n',
    "bad_dist.toml": 'scenario = "step"\n[parameters]\nm = { distribution = "cauchy", low = 0.5 }\n',
    "bad_study.toml": 'scenario = "walk"\n',
    "bad_param.toml": 'scenario = "step"\n[parameters]\nmass = 1.0\n',
    "bad_metric.toml": 'scenario = "step"\nmetrics = ["speed"]\n',
    "malformed.urdf": "<robot name='r'><link name='a'>",
    "not_robot.urdf": "<sdf/>",
    "dangling.urdf": URDF_OK_HEAD + '<joint name="j" type="revolute"><parent link="a"/><child link="zz"/>'
    '<axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint></robot>',
    "bad_type.urdf": URDF_OK_HEAD + '<joint name="j" type="wobbly"><parent link="a"/><child link="b"/></joint></robot>',
}

# (argv, substrings the one-line message must contain); {d} is the folder holding FILES
ROWS = [
    (["frobnicate"], ["invalid choice", "frobnicate"]),
    (["run", "nope"], ["scenario = 'nope'", "allowed one of"]),
    (["run", "step_uncertainty", "--weights", "bogus"], ["--weights", "invalid choice"]),
    (["run", "step_uncertainty", "--samples", "-1"], ["--samples = -1", "an integer >= 0"]),
    (["run", "step_uncertainty", "--duration", "0"], ["--duration = 0.0", "(0, 10]"]),
    (["run", "step_uncertainty", "--samples", "many"], ["--samples", "invalid int value"]),
    (["run", "step_uncertainty", "--faults", "gremlins"], ["--faults = 'gremlins'", "a preset"]),
    (["run", "force_disturbance", "--rate", "-5"], ["--rate = -5.0", "[10, 100000] Hz"]),
    (["run", "force_disturbance", "--rate", "nan"], ["--rate = nan", "a finite number"]),
    (["run", "force_disturbance", "--duration", "100"], ["--duration = 100.0", "(0, 60]"]),
    (["run", "force_disturbance", "--omega", "-1"], ["disturbance.omega = -1.0", ">= 0 rad/s"]),
    (["run", "force_disturbance", "--amplitude", "inf"], ["disturbance.amplitude = inf", "finite"]),
    (["run", "force_disturbance", "--delay", "2"], ["--delay", "invalid choice"]),
    (["run", "force_disturbance", "--faults", "delay_samples=-1"], ["faults.delay_samples = -1", "[0, 1000]"]),
    (["run", "force_disturbance", "--faults", "adc_bits=99"], ["faults.adc_bits = 99", "[0, 32]"]),
    (["run", "force_disturbance", "--faults", "noise_std_m=abc"], ["faults.noise_std_m = 'abc'", "a number"]),
    (["run", "force_disturbance", "--faults", "volts=3"], ["--faults = 'volts'", "a fault field"]),
    (["run", "force_disturbance", "--faults", "f_max_N=-200"], ["faults.f_max_N = -200.0", "> 0 N"]),
    (["run", "force_disturbance", "--faults", "dropout_duration_s=nan"], ["faults.dropout_duration_s = nan"]),
    (["run", "closed_loop_bode", "--frequencies", "3"], ["--frequencies = 3", "[15, 200]"]),
    (["run", "closed_loop_bode", "--amplitude", "50"], ["--amplitude = 50.0", "(0, 5] N"]),
    (["run", "closed_loop_bode", "--settle", "0.01"], ["--settle = 0.01", "[0.2, 60] s"]),
    (["run", "exo_gait", "--cycles", "0"], ["--cycles = 0.0", "(0, 100]"]),
    (["run", "exo_gait", "--clearance", "5"], ["--clearance = 5.0", "[0, 0.3]"]),
    (["run", "exo_gait", "--inner", "lqr"], ["--inner", "invalid choice"]),
    (["run", "exo_disturbance", "--duration", "-1"], ["--duration = -1.0", "(0, 60]"]),
    (["run", "exo_transparency", "--cycles", "1000"], ["--cycles = 1000.0", "(0, 100]"]),
    (["run", "exo_gait", "--cycles", "100", "--period", "10"], ["--cycles = 100.0", "2000000 control samples"]),
    (["run", "exo_gait", "--stiffness", "400,abc,200"], ["--stiffness", "comma-separated numbers"]),
    (["run", "step_uncertainty", "--samples", "10000", "--rate", "100000"], ["--samples = 10000", "control samples"]),
    (["run", "pid_step", "--fps", "0"], ["--fps = 0.0", "(0, 1000]"]),
    (["run", "pid_step", "--size", "641x480"], ["--size = '641x480'", "even integers"]),
    (["run", "pid_step", "--video", "clip.avi"], ["--video", ".mp4"]),
    (["design", "warp"], ["invalid choice", "warp"]),
    (["design", "force", "--order", "0"], ["--order = 0", "an integer in [1, "]),
    (["reproduce", "--workers", "0"], ["--workers = 0", "an integer in [1, "]),
    (["sweep", "{d}/missing.toml"], ["sweep file", "missing.toml", "readable TOML"]),
    (["sweep", "{d}/bad_syntax.toml"], ["sweep file", "valid TOML"]),
    (["sweep", "{d}/unknown_key.toml"], ["bogus = 1", "a known key"]),
    (["sweep", "{d}/bad_seed.toml"], ["seed = -1", "an integer in [0, "]),
    (["sweep", "{d}/bad_samples.toml"], ["samples = 0"]),
    (["sweep", "{d}/bad_range.toml"], ["parameters.m.high = 0.5", "> low = 1.5"]),
    (["sweep", "{d}/bad_dist.toml"], ["parameters.m.distribution = 'cauchy'", "one of"]),
    (["sweep", "{d}/bad_study.toml"], ["scenario", "walk"]),
    (["sweep", "{d}/bad_param.toml"], ["parameters.mass"]),
    (["sweep", "{d}/bad_metric.toml"], ["metrics", "speed"]),
    (["import-urdf", "{d}/missing.urdf", "--sea", "j", "--out", "{d}/o1"], ["urdf", "an existing URDF file"]),
    (["import-urdf", "{d}/malformed.urdf", "--sea", "j", "--out", "{d}/o2"], ["urdf", "well-formed XML"]),
    (["import-urdf", "{d}/not_robot.urdf", "--sea", "j", "--out", "{d}/o3"], ["urdf root element = 'sdf'", "<robot>"]),
    (["import-urdf", "{d}/dangling.urdf", "--sea", "j", "--out", "{d}/o4"], ["urdf joint 'j' child = 'zz'"]),
    (["import-urdf", "{d}/bad_type.urdf", "--sea", "j", "--out", "{d}/o5"], ["urdf joint 'j' type = 'wobbly'"]),
    (["import-urdf", "{d}/dangling.urdf", "--out", "{d}/o6"], ["--sea", "required"]),
]


@pytest.fixture(scope="module")
def files(tmp_path_factory):
    d = tmp_path_factory.mktemp("bad_inputs")
    for name, text in FILES.items():
        (d / name).write_text(text)
    return d


def _call(argv):
    try:
        return cli.main(argv)
    except SystemExit as exc:  # argparse usage errors
        return exc.code


def test_the_table_is_large_enough():
    assert len(ROWS) >= 30


@pytest.mark.parametrize("argv, expected", ROWS, ids=[" ".join(r[0][:3]) for r in ROWS])
def test_bad_input_ends_in_one_line_and_exit_2(argv, expected, files, capsys, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    argv = [a.format(d=files) for a in argv]
    rc = _call(argv)
    err = capsys.readouterr().err.strip()
    assert rc == 2, (argv, rc, err)
    lines = err.splitlines()
    assert len(lines) >= 1 and lines[-1].startswith("seasim: error:"), err
    assert "Traceback" not in err
    msg = lines[-1] if not lines[-1].endswith(":") else err
    for part in expected:
        assert part in msg, (part, err)
    if not any(x in err for x in ("invalid choice", "invalid int", "required")):  # ours, not argparse's
        assert len(lines) == 1 and "is invalid: allowed" in msg, err


@pytest.mark.parametrize("argv", [["run", "nope"], ["run", "force_disturbance", "--faults", "gremlins"]])
def test_no_traceback_end_to_end(cli, argv):
    res = cli(*argv)
    assert res.returncode == 2 and "Traceback" not in res.stderr
    assert res.stderr.strip().count("\n") == 0 and res.stderr.startswith("seasim: error:")


def test_debug_shows_the_traceback(cli):
    res = cli("--debug", "run", "nope")
    assert res.returncode != 0 and "Traceback" in res.stderr and "SeasimError" in res.stderr
