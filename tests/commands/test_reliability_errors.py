"""Exceptions survive a process pool; the CLI's one handler maps them (and signals, OS errors) to exit codes."""

from __future__ import annotations

import os
import pickle
import signal
import subprocess
import sys
import time

import numpy as np
import pytest
from conftest import ROOT

from seasim import cli
from seasim.design.synthesis import InfeasibleDesign
from seasim.errors import SeasimError, SimulationDiverged, short_repr
from seasim.runtime import ControllerError
from seasim.sweep import run_many
from seasim.trace import Trace


def _raise_user_error(i):
    if i == 3:
        raise SeasimError("--rate", 3000, "a rate dividing 10 kHz")
    return i


def _raise_diverged(i):
    if i == 2:
        trace = Trace({"t_s": np.arange(3.0)}, {"complete": False})
        raise SimulationDiverged(
            "qpos[0] = nan", 0.25, trace, sea="sea", quantity="qpos[0]", last_state=np.zeros(4), last_good_time=0.2
        )
    return i


@pytest.mark.parametrize(
    "exc",
    [
        SeasimError("--rate", 3000, "a rate"),
        SimulationDiverged("boom", 1.5, None, sea="knee", quantity="qacc", last_good_time=1.0),
        ControllerError(0.5, ZeroDivisionError("x")),
        InfeasibleDesign("weights", "paper", float("inf"), 10.0),
    ],
)
def test_exceptions_pickle_round_trip(exc):
    back = pickle.loads(pickle.dumps(exc))
    assert type(back) is type(exc) and str(back) == str(exc)
    assert {k: v for k, v in vars(back).items()}.keys() == vars(exc).keys()


def test_long_values_are_cut_in_messages():
    msg = str(SeasimError("spec", "x" * 100_000, "short"))
    assert len(msg) < 400 and "chars)" in msg and "\n" not in msg
    assert short_repr("a\nb") == "'a\\nb'"


def test_user_error_in_a_two_worker_pool_is_raised_not_hung():
    t = time.monotonic()
    with pytest.raises(SeasimError) as info:
        run_many(_raise_user_error, range(8), workers=2, progress=False)
    assert info.value.field == "--rate" and time.monotonic() - t < 30


def _deaf_or_failing(i):
    """Task 0 blocks SIGTERM and sleeps (a worker stuck where SIGTERM cannot reach it); task 1 fails."""
    if i == 0:
        signal.pthread_sigmask(signal.SIG_BLOCK, {signal.SIGTERM})
        time.sleep(60)
    time.sleep(0.5)
    raise SeasimError("--rate", 3000, "a rate")


def test_a_worker_deaf_to_sigterm_is_killed_not_waited_for():
    t = time.monotonic()
    with pytest.raises(SeasimError):
        run_many(_deaf_or_failing, range(2), workers=2, progress=False)
    assert time.monotonic() - t < 20  # the 5 s grace, then SIGKILL (without it: the 60 s sleep)


def test_divergence_in_a_two_worker_pool_exits_3():
    t = time.monotonic()
    code = cli.guarded(lambda: run_many(_raise_diverged, range(6), workers=2, progress=False))
    assert code == cli.EXIT_DIVERGED and time.monotonic() - t < 30


def test_user_error_in_a_two_worker_pool_exits_2(capsys):
    assert cli.guarded(lambda: run_many(_raise_user_error, range(8), workers=2, progress=False)) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "--rate = 3000" in err


def test_step_uncertainty_bad_rate_with_workers_exits_2_quickly():
    t = time.monotonic()
    res = subprocess.run(
        [
            sys.executable,
            "-m",
            "seasim.cli",
            "run",
            "step_uncertainty",
            "--rate",
            "3000",
            "--samples",
            "4",
            "--out",
            "unused",
        ],
        capture_output=True,
        text=True,
        cwd=ROOT,
        timeout=60,
        env={**os.environ, "PYTHONPATH": str(ROOT)},
    )
    assert res.returncode == 2, res.stderr
    assert "Traceback" not in res.stderr and time.monotonic() - t < 30


def test_sigterm_exits_143_with_one_line():
    code = """
import os, signal, time
from seasim import cli
def body():
    os.kill(os.getpid(), signal.SIGTERM)
    time.sleep(5)
raise SystemExit(cli.guarded(body))
"""
    res = subprocess.run(
        [sys.executable, "-c", code],
        capture_output=True,
        text=True,
        cwd=ROOT,
        timeout=60,
        env={**os.environ, "PYTHONPATH": str(ROOT)},
    )
    assert res.returncode == cli.EXIT_TERMINATED and res.stderr.strip() == "seasim: terminated (SIGTERM)"


def test_sigterm_handler_is_restored():
    before = signal.getsignal(signal.SIGTERM)
    assert cli.guarded(lambda: 0) == 0
    assert signal.getsignal(signal.SIGTERM) is before


def test_broken_pipe_on_stdout_is_one_line():
    res = subprocess.run(
        f"{sys.executable} -m seasim.cli list | true",
        shell=True,
        capture_output=True,
        text=True,
        cwd=ROOT,
        timeout=60,
        env={**os.environ, "PYTHONPATH": str(ROOT)},
    )
    assert "Traceback" not in res.stderr and res.stderr.count("\n") <= 1


def test_full_stdout_is_one_line_exit_2():
    if not os.path.exists("/dev/full"):
        pytest.skip("no /dev/full")
    with open("/dev/full", "w") as full:
        res = subprocess.run(
            [sys.executable, "-m", "seasim.cli", "list"],
            stdout=full,
            stderr=subprocess.PIPE,
            text=True,
            cwd=ROOT,
            timeout=60,
            env={**os.environ, "PYTHONPATH": str(ROOT)},
        )
    assert res.returncode == 2 and res.stderr.strip().startswith("seasim: error: standard output"), res.stderr
    assert res.stderr.count("\n") == 1


def test_every_command_module_is_registered():
    parser = cli.build_parser()
    sub = next(a for a in parser._actions if a.dest == "command")
    assert tuple(sub.choices) == cli.COMMANDS


def test_diverged_run_writes_mujoco_log_into_its_folder_and_exits_3(tmp_path, monkeypatch, capsys):
    from shared import nan_run_force as _nan_run_force

    import seasim.scenarios.force_disturbance as fd
    from seasim.scenarios import main

    monkeypatch.chdir(tmp_path)
    monkeypatch.setattr(fd, "run_force", _nan_run_force)
    rc = main("force_disturbance", ["--out", str(tmp_path / "out"), "--duration", "0.5", "--native", "off"])
    err = [x for x in capsys.readouterr().err.split("\n") if x.strip()]
    assert rc == 3 and len(err) == 1 and "partial trace kept" in err[0]
    assert not (tmp_path / "MUJOCO_LOG.TXT").exists()
    assert "Nan, Inf or huge value" in (tmp_path / "out" / "MUJOCO_LOG.TXT").read_text()


def test_sigterm_keeps_the_partial_trace_and_exits_143(tmp_path, monkeypatch, capsys):
    import seasim.scenarios.force_disturbance as fd
    from seasim.rig.force_run import run_force
    from seasim.scenarios import main
    from seasim.trace import load_trace

    class Term:
        period_s = 0.05

        def __call__(self, model, data, loop):
            if data.time >= 0.2:
                os.kill(os.getpid(), signal.SIGTERM)

    def terminated(law, p, F_ref, w=None, observers=(), **kw):
        return run_force(law, p, F_ref, w, observers=[Term()], **kw)

    monkeypatch.setattr(fd, "run_force", terminated)
    rc = main("force_disturbance", ["--out", str(tmp_path / "out"), "--duration", "1"])
    err = capsys.readouterr().err.strip()
    assert rc == cli.EXIT_TERMINATED and err.startswith("seasim: terminated (SIGTERM) (partial trace kept")
    tr = load_trace(tmp_path / "out" / "force_disturbance_incomplete.npz")
    assert not tr.complete and tr.meta["stop_reason"] == "interrupted" and tr.t[-1] < 0.3


def test_temporary_video_of_a_killed_run_is_cleaned_by_the_next_run(tmp_path):
    video = tmp_path / "v.mp4"
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    args = [sys.executable, "-m", "seasim.cli", "run", "pid_step", "--size", "64x48", "--video", str(video)]
    proc = subprocess.Popen(
        [*args, "--duration", "30", "--out", str(tmp_path / "a")],
        cwd=tmp_path,
        env=env,
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
    )
    try:
        deadline = time.monotonic() + 60
        while not list(tmp_path.glob(".v.mp4*")) and time.monotonic() < deadline:
            time.sleep(0.1)
        assert list(tmp_path.glob(".v.mp4*")), "the run never started its video"
    finally:
        proc.kill()
        proc.wait()
    assert not video.exists() and list(tmp_path.glob(".v.mp4*"))
    res = subprocess.run(
        [*args, "--duration", "0.1", "--out", str(tmp_path / "b")],
        cwd=tmp_path,
        env=env,
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert res.returncode == 0, res.stderr
    assert video.exists() and not list(tmp_path.glob(".v.mp4*"))


@pytest.mark.parametrize("sig, code", [(signal.SIGINT, cli.EXIT_INTERRUPTED), (signal.SIGTERM, cli.EXIT_TERMINATED)])
def test_signal_to_a_pooled_sweep_is_one_line_and_keeps_the_rows(tmp_path, sig, code):
    spec = tmp_path / "s.toml"
    spec.write_text('scenario = "step"\nsamples = 200\n[options]\nduration_s = 0.2\n')
    out = tmp_path / "r.csv"
    proc = subprocess.Popen(
        [sys.executable, "-m", "seasim.cli", "sweep", str(spec), "--out", str(out), "--workers", "2", "--no-progress"],
        stderr=subprocess.PIPE,
        text=True,
        cwd=tmp_path,
        env={**os.environ, "PYTHONPATH": str(ROOT)},
        start_new_session=True,
    )
    journal = tmp_path / "r.csv.rows.jsonl"
    deadline = time.monotonic() + 60
    while time.monotonic() < deadline and (not journal.exists() or journal.read_text().count("\n") < 3):
        time.sleep(0.1)
    os.killpg(proc.pid, sig)  # as a terminal (SIGINT) or a batch scheduler (SIGTERM) would
    _, err = proc.communicate(timeout=60)
    assert proc.returncode == code and err.strip().count("\n") == 0 and "Traceback" not in err, err
    assert "rerun the same command" in err and not out.exists() and journal.read_text().count("\n") >= 3


def test_an_impossible_allocation_is_one_line_exit_2(capsys):
    assert cli.guarded(lambda: np.empty((10**7, 10**7))) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and err.startswith("seasim: error: memory") and "Traceback" not in err


@pytest.mark.parametrize("argv", [["run", "--help"], ["run", "-h"], ["run", "pid_step", "--help"]])
def test_run_help_works(argv, capsys):
    with pytest.raises(SystemExit) as info:
        code = cli.main(argv)
        raise SystemExit(code)
    out = capsys.readouterr().out
    assert info.value.code == 0 and out.startswith("usage: seasim run")


def test_force_disturbance_shorter_than_its_metric_window_runs_and_says_so(tmp_path, capsys):
    import json

    assert cli.main(["run", "force_disturbance", "--duration", "1", "--native", "off", "--out", str(tmp_path)]) == 0
    m = json.loads((tmp_path / "metrics.json").read_text())
    assert m["window_covered"] is False and m["hinf"]["peak_error_N"] is None and m["pid"]["rms_error_N"] is None
    assert m["hinf"]["peak_error_N_whole_run"] > 0
