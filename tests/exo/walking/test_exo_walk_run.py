"""Short real walks (two to four steps, PID at 2 kHz): the metrics, each claimed effect against a run without
its cause (same options otherwise)."""

import dataclasses
import math

import numpy as np
import pytest

from seasim.exo.walking import BWSParams, ContactParams, GaitParams, WalkSetup, walk

GAIT = GaitParams(steps=4, stand_s=0.4)
SHORT = GaitParams(steps=2, stand_s=0.4)
SETUP = WalkSetup(gait=GAIT, rate_hz=2000.0, inner="pid")


@pytest.fixture(scope="module")
def walked():
    return walk(SETUP)


@pytest.fixture(scope="module")
def short():
    return walk(WalkSetup(gait=SHORT, rate_hz=2000.0, inner="pid"))


def test_four_steps_walk_on_the_floor(walked):
    m = walked.metrics
    assert m["steps_completed"] == 4 and not m["fell"]
    assert m["mujoco_warnings"] == []
    assert m["zmp_in_support_pct"] == 100.0
    assert m["max_stance_slip_mm"] <= 2.0
    assert m["cop_zmp_rms_mm"] <= 30.0
    assert m["distance_walked_m"] == pytest.approx(m["planned_distance_m"], abs=0.03)
    assert set(m["saturation_pct"]) == {"hip_l", "knee_l", "ankle_l", "hip_r", "knee_r", "ankle_r"}
    assert 1.0 <= m["peak_vertical_grf_ratio"] < 2.0
    assert math.isfinite(m["energy_residual_pct"])


def test_the_ground_carries_what_the_bws_does_not(short):
    """Baseline: the same walk without BWS; the mean GRF rises by the supported 30 % of the weight."""
    base = walk(WalkSetup(gait=SHORT, rate_hz=2000.0, inner="pid", bws=BWSParams(0.0)))
    w = short.walk.weight
    fz = short.ground.fz[: short.ground.n].sum(axis=1).mean()
    fz0 = base.ground.fz[: base.ground.n].sum(axis=1).mean()
    assert short.metrics["bws_fraction"] == pytest.approx(0.3)
    assert base.metrics["bws_fraction"] == 0.0
    assert (fz0 - fz) / w == pytest.approx(0.3, abs=0.01)


def test_tuned_contact_stops_the_creep_that_default_contact_shows(short):
    """Baseline: MuJoCo's default contact (pyramidal, impratio 1, solref 0.02 s, no noslip) on the same walk."""
    loose = ContactParams(
        cone="pyramidal", impratio=1.0, noslip_iterations=0, timeconst=0.02, solimp=(0.9, 0.95, 0.001, 0.5, 2.0)
    )
    base = walk(WalkSetup(gait=SHORT, rate_hz=2000.0, inner="pid", contact=loose))
    assert base.metrics["max_stance_slip_mm"] > 2 * short.metrics["max_stance_slip_mm"]


def test_foot_placement_keeps_the_footholds_on_the_plan(walked):
    """Baseline: the same walk without foot placement; its foothold error adds up over the steps."""
    base = walk(WalkSetup(gait=GAIT, rate_hz=2000.0, inner="pid", foot_placement=False))
    with_fp = np.abs(walked.metrics["foothold_error_mm"][-2:]).max()
    without = np.abs(base.metrics["foothold_error_mm"][-2:]).max()
    assert with_fp < 0.5 * without


def test_the_cop_follows_the_planned_zmp_not_just_the_feet(walked):
    """Baseline: the same CoP against the planned ZMP delayed by a quarter cycle is much further off."""
    rec, plan = walked.ground, walked.plan
    n = rec.n
    cop = rec.cop_total
    ok = np.isfinite(cop) & (rec.fz[:n].sum(axis=1) > 50.0)
    late = np.interp(rec.t[:n] - 0.25 * GAIT.period_s, plan.t, plan.dyn.zmp_x)
    off = 1e3 * np.sqrt(np.mean((cop - late)[ok] ** 2))
    assert off > 1.5 * walked.metrics["cop_zmp_rms_mm"]


def _touchdown_ms(run):
    """Per planned step: when the landing foot first carries 10 % of the supported weight, ms after plan."""
    rec, n = run.ground, run.ground.n
    w = (1.0 - run.walk.bws.fraction) * run.walk.weight
    out = []
    for s in run.plan.swings:
        k = np.flatnonzero((rec.t[:n] > s.t0 + 0.2) & (rec.fz[:n, s.leg] > 0.1 * w))[0]
        out.append(1e3 * (rec.t[k] - s.t1))
    return np.array(out)


def test_swing_from_the_hips_odometry_lands_on_time_and_keeps_the_cop_on_the_plan():
    """Baseline: the same walk (gait SEA) with the swing leg solved from the planned pelvis instead of the hip's
    odometry: its feet land early or late with the pelvis' error, and the CoP leaves the planned ZMP."""
    setup = WalkSetup(sea="gait", gait=GAIT, rate_hz=2000.0, inner="pid")
    on = walk(setup)
    off = walk(dataclasses.replace(setup, swing_from_stance=False))
    # the baseline may miss steps (present gait preset, 2 kHz: 2 of 4, a foot landing 99 ms early); it never falls
    assert on.metrics["steps_completed"] == 4 and not on.metrics["fell"] and not off.metrics["fell"]
    td_on, td_off = _touchdown_ms(on), _touchdown_ms(off)
    assert np.abs(td_on).max() < 15.0 and np.ptp(td_on) < 0.5 * np.ptp(td_off)
    assert on.metrics["cop_zmp_rms_mm"] < 0.6 * off.metrics["cop_zmp_rms_mm"]
    assert on.metrics["max_stance_slip_mm"] <= 2.0


def test_steps_count_the_feet_that_made_progress(walked):
    steps = walked.metrics["steps"]
    assert [s["leg"] for s in steps] == ["l", "r", "l", "r"]
    assert all(s["completed"] and abs(s["step_error_mm"]) < 30 for s in steps)
    # the sole centres moved forward by the planned footholds
    x0 = walked.ground.sole[0, :, 0]
    x1 = walked.ground.sole[walked.ground.n - 1, :, 0]
    assert x1 - x0 == pytest.approx([0.6, 0.6], abs=0.03)


def test_exo_walk_cli_writes_metrics_video_and_grf_arrows(tmp_path, cli):
    """`seasim run exo_walk` end to end on one (closing) step: metrics keys, traces, figures, video, rerun arrows."""
    import json
    import subprocess
    import sys
    from pathlib import Path

    out = tmp_path / "walk"
    res = cli(
        "run",
        "exo_walk",
        "--steps",
        "1",
        "--inner",
        "pid",
        "--rate",
        "2000",
        "--out",
        out,
        "--video",
        tmp_path / "w.mp4",
        "--size",
        "320x240",
        "--fps",
        "10",
        "--rerun-save",
        tmp_path / "w.rrd",
        timeout=600,
    )
    assert res.returncode == 0, res.stderr
    m = json.loads((out / "metrics.json").read_text())
    for key in (
        "steps_completed",
        "fell",
        "bws_fraction",
        "peak_vertical_grf_ratio",
        "max_stance_slip_mm",
        "zmp_in_support_pct",
        "cop_zmp_rms_mm",
        "saturation_pct",
        "energy_residual_pct",
        "mujoco_warnings",
    ):
        assert key in m
    assert m["steps_completed"] == 1 and m["fell"] is False and m["sea"] == "paper"
    from seasim.scenarios import headline_misses

    assert headline_misses("exo_walk", m) == []
    assert res.stdout.splitlines()[1:4] == ["  sea: paper", "  inner_loop: PID", "  steps_completed: 1"]
    assert (out / "exo_walk.npz").is_file() and (out / "exo_walk_ground.npz").is_file()
    assert len(list(out.glob("exo_walk_*.png"))) == 4
    import imageio_ffmpeg

    frames, _ = imageio_ffmpeg.count_frames_and_secs(str(tmp_path / "w.mp4"))
    assert frames == math.ceil(m["duration_s"] * 10 - 1e-9)
    exe = str(Path(sys.executable).parent / "rerun")
    rrd = str(tmp_path / "w.rrd")
    assert subprocess.run([exe, "rrd", "verify", rrd], capture_output=True, text=True).returncode == 0
    printed = subprocess.run([exe, "rrd", "print", rrd], capture_output=True, text=True).stdout
    for side in "lr":
        assert f"/world/grf/{side} - data columns: [Arrows3D:origins Arrows3D:vectors]" in printed


def test_exo_walk_bad_option_is_one_line(tmp_path, cli):
    res = cli("run", "exo_walk", "--bws", "1.5", "--out", tmp_path)
    assert res.returncode == 2 and "--bws" in res.stderr and "Traceback" not in res.stderr
