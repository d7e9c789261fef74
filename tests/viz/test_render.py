"""Headless video: frame count and size, frames not blank and moving, traces unchanged, errors."""

import os
import subprocess
import sys

import imageio_ffmpeg
import numpy as np
import pytest
from conftest import ROOT

from seasim.errors import SeasimError
from seasim.scenarios import main
from seasim.trace import load_trace
from seasim.viz.render import FrameClock, parse_size


def _frames(path):
    reader = imageio_ffmpeg.read_frames(str(path))
    meta = next(reader)
    w, h = meta["size"]
    return meta, [np.frombuffer(f, np.uint8).reshape(h, w, 3) for f in reader]


def test_bench_video_has_duration_times_fps_frames_that_show_motion(tmp_path):
    video = tmp_path / "bench.mp4"
    rc = main(
        "pid_step",
        ["--duration", "1", "--out", str(tmp_path), "--video", str(video), "--size", "320x240", "--fps", "30"],
    )
    assert rc == 0
    meta, frames = _frames(video)
    assert meta["codec"] == "h264"
    assert meta["size"] == (320, 240)
    assert len(frames) == 30 == imageio_ffmpeg.count_frames_and_secs(str(video))[0]
    assert min(float(f.std()) for f in frames) > 10  # not blank
    first, last = frames[0].astype(int), frames[-1].astype(int)
    # the motor's mark turns with the screw: a few hundred pixels change, codec noise is far weaker
    assert (np.abs(first - last) > 30).sum() > 50
    assert not [p for p in tmp_path.iterdir() if p.name.startswith(".")]  # no temporary left


def test_overlay_is_a_panel_below_the_scene_with_the_signals(tmp_path):
    plain, text = tmp_path / "plain.mp4", tmp_path / "text.mp4"
    for path, extra in ((plain, []), (text, ["--overlay"])):
        assert (
            main(
                "pid_step",
                ["--duration", "0.1", "--out", str(tmp_path), "--video", str(path), "--size", "320x240", *extra],
            )
            == 0
        )
    a, b = _frames(plain)[1][-1].astype(int), _frames(text)[1][-1].astype(int)
    assert len(_frames(text)[1]) == 3
    strip = b[-40:]  # the panel: dark, with bright text
    assert np.median(strip) < 40 and (strip > 200).sum() > 100
    assert np.median(a[-40:]) > 40  # without it the scene reaches the bottom
    assert float(b[:150].std()) > 10  # the scene above the panel is drawn


def _inside(pos, forward, up, fovy_deg, aspect, centres, radius):
    """Whether every sphere (centre, radius) lies inside the view frustum of a camera."""
    f = forward / np.linalg.norm(forward)
    u = up - (up @ f) * f
    u /= np.linalg.norm(u)
    r = np.cross(f, u)
    d = centres - pos
    z = d @ f
    t_v = np.tan(np.radians(fovy_deg) / 2)
    ok_v = np.abs(d @ u) + radius <= t_v * z
    ok_h = np.abs(d @ r) + radius <= t_v * aspect * z
    return bool(np.all(ok_v & ok_h & (z > radius)))


def test_fitted_camera_holds_the_whole_exo_and_person_where_the_front_camera_cuts_it():
    import mujoco

    from seasim.exo.control.gait import CPG, gait_reference
    from seasim.exo.model.shipped import EXO_SEA_NAMES, build_exo
    from seasim.viz.framing import fit_camera, subject_geoms
    from seasim.viz.offscreen import _camera

    q_ref, _ = gait_reference(200, 100.0, CPG(1.6), EXO_SEA_NAMES)
    model, exo = build_exo(q_ref[::10], 0.02)
    data = mujoco.MjData(model)
    mujoco.mj_forward(model, data)
    geoms = subject_geoms(model)
    assert len(geoms) > 20
    centres, radius = data.geom_xpos[geoms], model.geom_rbound[geoms]
    aspect = 640 / 480
    front = _camera(model, "front")
    i = front.fixedcamid
    xmat = data.cam_xmat[i].reshape(3, 3)
    assert not _inside(data.cam_xpos[i], -xmat[:, 2], xmat[:, 1], model.cam_fovy[i], aspect, centres, radius)
    for name in ("front", "track", "side", None):
        cam = fit_camera(model, data, _camera(model, name), aspect, geoms)
        a, e = np.radians(cam.azimuth), np.radians(cam.elevation)
        f = np.array([np.cos(e) * np.cos(a), np.cos(e) * np.sin(a), np.sin(e)])
        up = np.array([-np.sin(e) * np.cos(a), -np.sin(e) * np.sin(a), np.cos(e)])
        pos = np.asarray(cam.lookat) - cam.distance * f
        assert _inside(pos, f, up, model.vis.global_.fovy, aspect, centres, radius), name
        assert not _inside(pos + 0.3 * cam.distance * f, f, up, model.vis.global_.fovy, aspect, centres, radius)


def test_sky_fills_only_the_empty_background():
    import mujoco

    from seasim.viz.offscreen import OffscreenRenderer
    from seasim.viz.panel import SKY_TOP

    # no skybox (as the exo's scene): a floor, a box and a transparent sphere above the horizon
    m = mujoco.MjModel.from_xml_string("""<mujoco><worldbody><light pos="0 0 3"/>
      <geom type="plane" size="0 0 1" rgba="0.3 0.4 0.5 1"/>
      <camera name="c" pos="0 -3 0.5" xyaxes="1 0 0 0 0 1"/>
      <body pos="0 0 0.3"><geom type="box" size="0.2 0.2 0.3" rgba="0.8 0.3 0.2 1"/>
        <geom type="sphere" pos="0 0 0.8" size="0.15" rgba="0.9 0.9 0.2 0.5"/></body></worldbody></mujoco>""")
    d = mujoco.MjData(m)
    mujoco.mj_forward(m, d)
    frames = {}
    for sky in (False, True):
        r = OffscreenRenderer(m, 160, 120, "c", sky=sky, fit=False)
        try:
            frames[sky] = r.render(d).astype(int)
        finally:
            r.close()
    black = frames[False].max(axis=2) <= 2  # (MSAA leaves 1-2 on some background pixels)
    assert black[:10].mean() > 0.5  # MuJoCo's background above the horizon: black
    changed = np.abs(frames[True] - frames[False]).max(axis=2) > 0
    assert np.array_equal(changed, black & changed) and changed[black].mean() > 0.95
    assert np.abs(frames[True][0, 0] - 255 * SKY_TOP).max() <= 3
    ball = frames[False][25:40, 75:85]  # the transparent sphere is kept, not painted over
    drawn = ball.max(axis=2) > 50
    assert drawn.sum() > 20 and np.array_equal(frames[True][25:40, 75:85][drawn], ball[drawn])


@pytest.mark.parametrize("integrator", ["implicitfast", "RK4"])
def test_traces_identical_with_and_without_video_and_rerun(tmp_path, integrator):
    base = ["--duration", "0.2", "--integrator", integrator, "--log-states"]
    assert main("pid_step", [*base, "--out", str(tmp_path / "plain")]) == 0
    assert (
        main(
            "pid_step",
            [
                *base,
                "--out",
                str(tmp_path / "video"),
                "--video",
                str(tmp_path / "v.mp4"),
                "--size",
                "160x120",
                "--fps",
                "50",
                "--rerun-save",
                str(tmp_path / "r.rrd"),
            ],
        )
        == 0
    )
    a, b = load_trace(tmp_path / "plain" / "pid_step.npz"), load_trace(tmp_path / "video" / "pid_step.npz")
    assert a.columns.keys() == b.columns.keys() and "sea/ctrl_x0" in a.columns
    for name in a.columns:
        assert np.array_equal(a[name], b[name]), name  # bit-identical
    assert len(_frames(tmp_path / "v.mp4")[1]) == 10


def test_frame_clock_polls_finely_and_rejects_bad_fps():
    clock = FrameClock(30.0, [])
    assert clock.period_s == pytest.approx(1 / 960)
    for fps in (0, -1, float("nan"), 1e6):
        with pytest.raises(SeasimError, match="--fps"):
            FrameClock(fps, [])


@pytest.mark.parametrize("text", ["1280", "1280x", "axb", "1281x720", "8x8", "99999x720"])
def test_bad_size_names_the_option(text):
    with pytest.raises(SeasimError, match="--size.*WIDTHxHEIGHT"):
        parse_size(text)


@pytest.mark.parametrize(
    "args, words",
    [
        (["--size", "641x480"], ["--size", "even"]),
        (["--fps", "0"], ["--fps", "(0, 1000]"]),
        (["--camera", "nope"], ["--camera", "side", "top", "free"]),
        (["--video", "{tmp}/x.avi"], ["--video", ".mp4"]),
        (["--video", "{tmp}/file/x.mp4"], ["--video", "writable"]),
    ],
)
def test_bad_video_options_exit_2_naming_the_option(tmp_path, capsys, args, words):
    (tmp_path / "file").write_text("not a folder")
    args = [a.replace("{tmp}", str(tmp_path)) for a in args]
    video = [] if "--video" in args else ["--video", str(tmp_path / "v.mp4")]
    rc = main("pid_step", ["--duration", "0.05", "--out", str(tmp_path / "o"), "--size", "160x120", *video, *args])
    err = capsys.readouterr().err.strip()
    assert rc == 2
    assert len(err.splitlines()) == 1 and all(w in err for w in words), err
    assert not (tmp_path / "v.mp4").exists()
    assert not [p for p in tmp_path.iterdir() if p.name.startswith(".")]


def test_no_gl_gives_one_line_with_the_install_hint_and_exit_2(tmp_path):
    env = dict(os.environ, MUJOCO_GL="no-such-platform")
    cmd = [sys.executable, "-m", "seasim.cli", "run", "pid_step", "--duration", "0.05", "--out", str(tmp_path)]
    r = subprocess.run(
        [*cmd, "--video", str(tmp_path / "v.mp4")], capture_output=True, text=True, env=env, cwd=ROOT, timeout=120
    )
    assert r.returncode == 2, r.stderr
    err = r.stderr.strip()
    assert len(err.splitlines()) == 1 and "Traceback" not in err, err
    assert "MUJOCO_GL" in err and "no-such-platform" in err and "libegl1" in err and "libosmesa6" in err
    assert not (tmp_path / "v.mp4").exists()
    # the physics does not need OpenGL: the same run without video works
    r = subprocess.run(cmd, capture_output=True, text=True, env=env, cwd=ROOT, timeout=120)
    assert r.returncode == 0, r.stderr


def test_mujoco_imported_first_is_named_as_the_cause(tmp_path):
    env = {k: v for k, v in os.environ.items() if k not in ("MUJOCO_GL", "DISPLAY", "WAYLAND_DISPLAY")}
    env["PYTHONPATH"] = str(ROOT) + os.pathsep + os.environ.get("PYTHONPATH", "")
    code = (
        "import mujoco, sys\n"
        "from seasim.cli import main\n"
        f"sys.exit(main(['run', 'pid_step', '--duration', '0.05', '--out', {str(tmp_path)!r}, "
        f"'--video', {str(tmp_path / 'v.mp4')!r}]))"
    )
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=env, cwd=tmp_path, timeout=120)
    err = r.stderr.strip()
    assert r.returncode == 2 and len(err.splitlines()) == 1, err
    assert "mujoco was imported with MUJOCO_GL unset" in err and "MUJOCO_GL=egl set before mujoco" in err, err
    assert "libegl1" not in err  # not the EGL install
    # imported the other way round, the same process renders (seasim picks the platform first)
    r = subprocess.run(
        [sys.executable, "-c", code.replace("import mujoco, sys", "import seasim, mujoco, sys")],
        capture_output=True,
        text=True,
        env=env,
        cwd=tmp_path,
        timeout=120,
    )
    assert r.returncode == 0 and (tmp_path / "v.mp4").stat().st_size > 0, r.stderr
