"""The live viewer (seasim run NAME --viewer): a real passive MuJoCo viewer under a virtual X server,
its pacing and keys with a recording handle, every scenario accepting --viewer."""

import os
import shutil
import subprocess
import sys
import time

import numpy as np
import pytest
from conftest import ROOT

from seasim import scenarios
from seasim.errors import SeasimError
from seasim.scenarios.pid_step import PidStepOptions
from seasim.viz.viewer import KEY_PAUSE, KEY_STEP, LiveViewer


class RecordingHandle:
    """Stands in for mujoco.viewer.Handle: records what the observer shows (the real one is tested below)."""

    def __init__(self, model, data, key_callback):
        self.key = key_callback
        self.times, self.texts = [], []
        self.data = data
        self.running = True

    def is_running(self):
        return self.running

    def sync(self):
        self.times.append(float(self.data.time))

    def set_texts(self, texts):
        self.texts.append(texts)

    def close(self):
        self.running = False


def _launcher(store):
    def launch(model, data, key_callback):
        store.append(RecordingHandle(model, data, key_callback))
        return store[-1]

    return launch


@pytest.mark.skipif(shutil.which("xvfb-run") is None, reason="xvfb-run not installed (.ci/run installs xvfb)")
def test_viewer_under_xvfb_exits_0(tmp_path):
    env = {k: v for k, v in os.environ.items() if k != "DISPLAY"}
    proc = subprocess.run(
        [
            "xvfb-run",
            "-a",
            "-s",
            "-screen 0 640x480x24",
            sys.executable,
            "-m",
            "seasim.cli",
            "run",
            "pid_step",
            "--viewer",
            "--duration",
            "1",
            "--speed",
            "4",
            "--out",
            str(tmp_path),
        ],
        capture_output=True,
        text=True,
        cwd=ROOT,
        env=env,
        timeout=180,
    )
    assert proc.returncode == 0, proc.stderr[-2000:]
    assert (tmp_path / "pid_step.npz").exists()


def test_viewer_is_paced_and_shows_the_overlay(tmp_path):
    shown = []
    viewer = LiveViewer(speed=2.0, launch=_launcher(shown))
    t = time.perf_counter()
    scenarios.pid_step.run(PidStepOptions(duration=0.5), tmp_path, [viewer])
    wall = time.perf_counter() - t
    handle = shown[0]
    assert len(shown) == 1 and handle.times[0] == 0.0 and handle.times[-1] > 0.45
    assert wall >= 0.5 / 2.0 * 0.9  # 0.5 s at 2x real time takes at least 0.25 s
    left, right = handle.texts[-1][2], handle.texts[-1][3]
    assert "F_ref" in right and "F_l" in right and "2 x real time" in right and left.startswith("t\n")


def test_viewer_leaves_the_trace_bit_identical(tmp_path):
    shown = []
    plain = scenarios.pid_step.run(PidStepOptions(duration=0.2), tmp_path / "a").traces["pid_step"]
    viewed = scenarios.pid_step.run(
        PidStepOptions(duration=0.2), tmp_path / "b", [LiveViewer(speed=3, launch=_launcher(shown))]
    ).traces["pid_step"]
    assert len(shown[0].times) >= 3
    np.testing.assert_array_equal(plain["sea/F_l_N"], viewed["sea/F_l_N"])


def test_pause_and_step_keys(tmp_path):
    shown, fired = [], []
    viewer = LiveViewer(speed=3, launch=_launcher(shown))  # a display period of 0.05 s simulated

    class Pauser:
        period_s = viewer.period_s
        calls = 0

        def __call__(self, model, data, loop):
            Pauser.calls += 1
            if Pauser.calls == 3:  # pause, then release with two steps from another "key press"
                h = shown[0]
                h.key(KEY_PAUSE[0])
                import threading

                threading.Timer(
                    0.5, lambda: (fired.append(time.perf_counter()), h.key(KEY_STEP[0]), h.key(KEY_PAUSE[0]))
                ).start()

    # unpaused, 0.5 s simulated at 3 x real time take about 0.17 s: a run that ends after the keys came at 0.5 s waited
    scenarios.pid_step.run(PidStepOptions(duration=0.5), tmp_path, [Pauser(), viewer])
    assert (
        Pauser.calls >= 3 and fired and time.perf_counter() >= fired[0]
    )  # the run waited while paused, until the keys came
    assert not viewer.paused


def test_closing_the_window_lets_the_run_finish(tmp_path):
    shown = []
    viewer = LiveViewer(speed=1.0, launch=_launcher(shown))

    class Closer:
        period_s = 0.05

        def __call__(self, model, data, loop):
            if data.time > 0.1:
                shown[0].running = False

    t = time.perf_counter()
    scenarios.pid_step.run(PidStepOptions(duration=2.0), tmp_path, [Closer(), viewer])
    assert viewer.closed_by_user and time.perf_counter() - t < 1.9  # not paced after the close


@pytest.mark.parametrize("name", scenarios.names())
def test_every_scenario_accepts_viewer(name):
    options = scenarios.parse_options(name, ["--viewer", "--speed", "0.5"])
    assert options.viewer and options.speed == 0.5


def test_viewer_without_display_is_one_line(monkeypatch):
    monkeypatch.delenv("DISPLAY", raising=False)
    monkeypatch.delenv("WAYLAND_DISPLAY", raising=False)
    with pytest.raises(SeasimError, match="--viewer.*xvfb-run"):
        LiveViewer()
    with pytest.raises(SeasimError, match="--speed"):
        PidStepOptions(viewer=True, speed=-1).validate()
