"""Rerun recordings: the file verifies with the bundled CLI and holds the scene and SEA signals."""

import subprocess

import pytest
from shared import rrd_entities

from seasim.scenarios import main
from seasim.viz.rerun_log import rerun_executable, signal_path

RERUN = rerun_executable()
pytestmark = pytest.mark.skipif(RERUN is None, reason="the rerun CLI of rerun-sdk is not installed")


def test_rrd_verifies_and_holds_scene_and_signals(tmp_path):
    rrd = tmp_path / "run.rrd"
    assert main("pid_step", ["--duration", "0.3", "--out", str(tmp_path / "o"), "--rerun-save", str(rrd)]) == 0
    r = subprocess.run([RERUN, "rrd", "verify", str(rrd)], capture_output=True, text=True, timeout=120)
    assert r.returncode == 0, r.stdout + r.stderr
    paths = rrd_entities(rrd)
    for signal in (
        "F_ref",
        "F_l",
        "F_m_cmd",
        "F_m",
        "w",
        "spring_deflection",
        "omega",
        "x_l",
        "x_m",
        "ctrl_x0",
        "ctrl_x1",
        "ctrl_x2",
    ):
        assert f"/sea/sea/{signal}" in paths, signal
    for body in ("rotor", "nut", "end_effector", "load"):
        assert f"/world/{body}" in paths, body
    assert {
        "/world/rotor/motor_can",
        "/world/rotor/screw_shaft",
        "/world/nut/nut_platform",
        "/world/end_effector/ee_platform",
        "/world/tendons/spring_upper",
        "/world/tendons/spring_lower",
    } <= paths
    assert (
        sum(p.startswith("/view/") and "/" not in p[6:] for p in paths) == 6
    )  # 3D + one plot per unit: N, m, m/s, rad/s, controller state (no unit)
    assert not [p for p in tmp_path.iterdir() if p.name.startswith(".")]


def test_live_viewer_without_a_display_is_a_one_line_error(tmp_path, capsys, monkeypatch):
    monkeypatch.delenv("DISPLAY", raising=False)
    monkeypatch.delenv("WAYLAND_DISPLAY", raising=False)
    rc = main("pid_step", ["--duration", "0.05", "--out", str(tmp_path), "--rerun"])
    err = capsys.readouterr().err.strip()
    assert rc == 2 and len(err.splitlines()) == 1 and "--rerun" in err and "--rerun-save" in err, err


@pytest.mark.parametrize(
    "column, parts",
    [
        ("sea/F_l_N", ("sea", "F_l", "N")),
        ("knee_l/omega_rad_per_s", ("knee_l", "omega", "rad_per_s")),
        ("sea/v_l_m_per_s", ("sea", "v_l", "m_per_s")),
        ("sea/ctrl_x3", ("sea", "ctrl_x3", "")),
        ("t_s", None),
    ],
)
def test_signal_paths(column, parts):
    assert signal_path(column) == parts


def test_several_traces_become_children_and_other_prefixes_stay_outside_sea(tmp_path):
    import numpy as np

    from seasim.trace import Trace
    from seasim.viz.rerun_log import RerunSink

    t = np.arange(50) / 1000.0

    def trace(gain):
        return Trace(
            {"t_s": t, "knee_l/F_l_N": gain * t, "knee_l/x_l_m": 0 * t, "knee_l/x_m_m": t, "sensor/cuff_x_pos": t}
        )

    sink = RerunSink("seasim_test", save_path=tmp_path / "two.rrd")
    assert sink.finish({"run_a": trace(1.0), "run_b": trace(2.0)}) == [tmp_path / "two.rrd"]
    paths = rrd_entities(tmp_path / "two.rrd")
    assert {
        "/sea/knee_l/F_l/run_a",
        "/sea/knee_l/F_l/run_b",
        "/sea/knee_l/spring_deflection/run_b",
        "/sensor/cuff_x_pos/run_a",
    } <= paths
    assert not any(p.startswith("/sea/sensor") for p in paths)
