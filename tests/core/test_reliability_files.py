"""Outputs: never a special file replaced, never an incomplete file under its final name (full disk included)."""

from __future__ import annotations

import errno
import os
import subprocess
from pathlib import Path

import pytest

from seasim import atomic, cli
from seasim.errors import SeasimError


def _tiny_tmpfs(path: Path, size: str) -> Path:
    """A tmpfs of ``size`` at ``path`` (root only); skip the test where mounting is not allowed."""
    path.mkdir()
    if os.geteuid() != 0:
        pytest.skip("mounting a tmpfs needs root")
    res = subprocess.run(["mount", "-t", "tmpfs", "-o", f"size={size}", "tmpfs", str(path)], capture_output=True)
    if res.returncode != 0:
        pytest.skip("mount not allowed here")
    return path


@pytest.fixture
def tiny_disk(tmp_path):
    d = _tiny_tmpfs(tmp_path / "tiny", "16k")
    yield d
    subprocess.run(["umount", "-l", str(d)], capture_output=True)


def test_regular_file_is_replaced_atomically(tmp_path):
    p = tmp_path / "a.txt"
    p.write_text("old")
    atomic.write_text(p, "new")
    assert p.read_text() == "new" and sorted(x.name for x in tmp_path.iterdir()) == ["a.txt"]


@pytest.mark.parametrize("kind", ["fifo", "symlink", "dangling", "directory"])
def test_special_targets_are_refused_and_kept(tmp_path, kind):
    target = tmp_path / "out.json"
    real = tmp_path / "real.json"
    real.write_text("keep")
    if kind == "fifo":
        os.mkfifo(target)
    elif kind == "symlink":
        target.symlink_to(real)
    elif kind == "dangling":
        target.symlink_to(tmp_path / "nowhere")
    else:
        target.mkdir()
    with pytest.raises(SeasimError, match="out.json"):
        atomic.write_json(target, {"a": 1})
    assert real.read_text() == "keep"
    assert (kind == "fifo") == target.is_fifo() and (kind in ("symlink", "dangling")) == target.is_symlink()
    assert not [p for p in tmp_path.iterdir() if atomic.TEMP_TAG in p.name]


def test_failed_verification_leaves_no_file(tmp_path):
    def bad(tmp):
        raise SeasimError("--out", "x", "complete")

    with pytest.raises(SeasimError):
        with atomic.atomic_path(tmp_path / "a.bin", verify=bad) as tmp:
            tmp.write_bytes(b"123")
    assert list(tmp_path.iterdir()) == []


def test_disk_full_during_fsync_is_our_error_naming_the_final_path(tmp_path, monkeypatch):
    def full(path, directory=False):
        raise OSError(errno.ENOSPC, "No space left on device")

    monkeypatch.setattr(atomic, "fsync_path", full)
    with pytest.raises(SeasimError, match=r"a\.json.*No space left"):
        atomic.write_json(tmp_path / "a.json", {"x": 1})
    assert list(tmp_path.iterdir()) == []


def test_stale_temporary_of_a_killed_process_is_cleaned(tmp_path):
    proc = subprocess.Popen(["true"])
    proc.wait()  # a pid that no longer runs
    stale = tmp_path / f".v.mp4{atomic.TEMP_TAG}{proc.pid}-abc.mp4"
    live = tmp_path / f".v.mp4{atomic.TEMP_TAG}{os.getpid()}-abc.mp4"
    stale.write_bytes(b"x")
    live.write_bytes(b"x")
    assert atomic.stale_temporaries(tmp_path / "v.mp4") == [stale]
    atomic.write_bytes(tmp_path / "v.mp4", b"data")
    assert not stale.exists() and live.exists()


def test_full_disk_json_write_exits_2_no_file(tiny_disk, capsys):
    (tiny_disk / "filler").write_bytes(b"x" * 12_000)
    assert cli.guarded(lambda: atomic.write_bytes(tiny_disk / "big.bin", b"y" * 64_000)) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "big.bin" in err and "No space left" in err
    assert sorted(p.name for p in tiny_disk.iterdir()) == ["filler"]


@pytest.mark.parametrize("option, name", [("--video", "v.mp4"), ("--rerun-save", "r.rrd")])
def test_full_disk_video_and_rerun_exit_2_no_file(tiny_disk, tmp_path, capsys, option, name):
    (tiny_disk / "filler").write_bytes(b"x" * 13_000)  # every page of the disk
    rc = cli.main(
        [
            "run",
            "pid_step",
            "--duration",
            "0.1",
            "--size",
            "64x48",
            "--out",
            str(tmp_path / "o"),
            option,
            str(tiny_disk / name),
        ]
    )
    err = capsys.readouterr().err.strip().split("\n")[-1]
    assert rc == 2 and option in err and "Traceback" not in err, err
    assert sorted(p.name for p in tiny_disk.iterdir()) == ["filler"]


def test_unreadable_video_is_refused_before_its_name(tmp_path, capsys, monkeypatch):
    import imageio_ffmpeg

    def broken(path):
        raise RuntimeError("moov atom not found")

    monkeypatch.setattr(imageio_ffmpeg, "count_frames_and_secs", broken)
    rc = cli.main(
        [
            "run",
            "pid_step",
            "--duration",
            "0.1",
            "--size",
            "64x48",
            "--out",
            str(tmp_path / "o"),
            "--video",
            str(tmp_path / "v.mp4"),
        ]
    )
    err = capsys.readouterr().err.strip().split("\n")
    assert rc == 2 and "--video" in err[-1] and "read back" in err[-1]
    assert not (tmp_path / "v.mp4").exists() and not list(tmp_path.glob(".v.mp4*"))


def test_truncated_rerun_recording_is_refused(tmp_path):
    from seasim.viz.rerun_log import verify_recording

    bad = tmp_path / "x.rrd"
    bad.write_bytes(b"RRF2" + b"\0" * 40)
    with pytest.raises(SeasimError, match="--rerun-save"):
        verify_recording(bad)


def test_mujoco_log_goes_to_the_run_folder(tmp_path, monkeypatch):
    import mujoco
    import numpy as np

    from seasim.runtime.mjlog import log_into

    monkeypatch.chdir(tmp_path)
    m = mujoco.MjModel.from_xml_string(
        '<mujoco><worldbody><body><joint type="slide"/><geom size="1"/></body></worldbody></mujoco>'
    )
    d = mujoco.MjData(m)
    d.qvel[:] = np.nan
    (tmp_path / "run").mkdir()
    with log_into(tmp_path / "run"):
        mujoco.mj_step(m, d)
    assert not (tmp_path / "MUJOCO_LOG.TXT").exists()
    assert "QVEL" in (tmp_path / "run" / "MUJOCO_LOG.TXT").read_text()


def test_read_only_folder_is_one_line_naming_the_path(tmp_path, capsys):
    d = tmp_path / "ro"
    d.mkdir()
    if (
        os.geteuid() != 0
        or subprocess.run(
            ["mount", "-t", "tmpfs", "-o", "ro,size=16k", "tmpfs", str(d)], capture_output=True
        ).returncode
        != 0
    ):
        pytest.skip("mounting a read-only tmpfs needs root")
    try:
        rc = cli.main(["design", "force", "--order", "2", "--out", str(d / "c.json")])  # refused before designing
        err = capsys.readouterr().err.strip().split("\n")
        assert rc == 2 and len(err) == 1 and "--out" in err[0] and "c.json" in err[0] and "writable" in err[0], err
        assert cli.guarded(lambda: atomic.write_json(d / "m.json", {})) == 2
        err = capsys.readouterr().err.strip().split("\n")
        assert len(err) == 1 and "m.json" in err[0] and "Read-only" in err[0], err
        assert list(d.iterdir()) == []
    finally:
        subprocess.run(["umount", "-l", str(d)], capture_output=True)
