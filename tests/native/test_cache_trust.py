"""The native build cache trusts only what this user alone can have written (issue 29).

Each test plants something at the cache's predictable path (a library or program that is
group-writable, owned by another user, a symbolic link, or a folder writable by others) and
checks that seasim never loads or runs it: it builds privately instead, with one note line.
"""

import ctypes
import importlib
import os
import stat
import subprocess

import pytest

from seasim.native.build import build, find_compiler

build_mod = importlib.import_module("seasim.native.build")

pytestmark = pytest.mark.skipif(find_compiler() is None, reason="no C compiler")

GOOD = {"v.c": "int seasim_v(void) { return 1; }\n"}
PLANTED = {"v.c": "int seasim_v(void) { return 666; }\n"}
PROGRAM = {"p.c": '#include <stdio.h>\nint main(void) { puts("good"); return 0; }\n'}
EVIL_PROGRAM = {"p.c": '#include <stdio.h>\nint main(void) { puts("planted"); return 0; }\n'}
OTHER_UID = 65534  # nobody


@pytest.fixture
def cache(tmp_path, monkeypatch):
    monkeypatch.setenv("SEASIM_CACHE", str(tmp_path / "cache"))
    monkeypatch.setattr(build_mod, "_NOTED", set())
    return tmp_path / "cache"


def _planted_library(tmp_path, sources=PLANTED, name="libv.so", kind="shared"):
    """A real library (or program) outside the cache, built in its own folder."""
    return build(sources, name, kind, out_dir=tmp_path / f"planted-{name}")


def _value(path):
    return ctypes.CDLL(str(path)).seasim_v()


def test_cache_folders_are_private_and_the_good_path_caches(cache, capfd):
    first = build(GOOD, "libv.so")
    assert first.parent.parent == (cache / "native").resolve()
    for folder in (cache, cache / "native", first.parent):
        assert stat.S_IMODE(os.lstat(folder).st_mode) & 0o077 == 0, folder  # 0700
    mtime = first.stat().st_mtime_ns
    assert build(GOOD, "libv.so") == first and first.stat().st_mtime_ns == mtime  # a cache hit
    assert _value(first) == 1
    assert "note" not in capfd.readouterr().err


@pytest.mark.parametrize("bits", [stat.S_IWGRP, stat.S_IWOTH])
def test_a_group_or_other_writable_entry_is_never_loaded(cache, tmp_path, bits, capfd):
    entry = build(GOOD, "libv.so")
    os.replace(_planted_library(tmp_path), entry)  # someone wrote their code into it
    os.chmod(entry, 0o755 | bits)
    got = build(GOOD, "libv.so")
    assert got != entry and _value(got) == 1
    err = capfd.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "writable by group or others" in err[0] and str(entry) in err[0]


def test_a_symlinked_entry_is_not_followed(cache, tmp_path, capfd):
    entry = build(GOOD, "libv.so")
    entry.unlink()
    entry.symlink_to(_planted_library(tmp_path))
    got = build(GOOD, "libv.so")
    assert got != entry and not got.is_symlink() and _value(got) == 1
    assert "symbolic link" in capfd.readouterr().err


def test_a_symlinked_cache_folder_is_not_followed(cache, tmp_path, capfd):
    entry = build(GOOD, "libv.so")
    planted = _planted_library(tmp_path)
    folder = entry.parent
    os.replace(planted, folder / "x")
    elsewhere = tmp_path / "elsewhere"
    folder.rename(elsewhere)
    os.replace(elsewhere / "x", elsewhere / "libv.so")  # the planted library under the entry's name
    folder.symlink_to(elsewhere)
    got = build(GOOD, "libv.so")
    assert _value(got) == 1 and elsewhere not in got.parents and folder not in got.parents
    assert "symbolic link" in capfd.readouterr().err


def test_an_entry_owned_by_another_user_is_never_loaded(cache, tmp_path, capfd):
    if os.geteuid() != 0:
        pytest.skip("chown to another user needs root")
    entry = build(GOOD, "libv.so")
    os.replace(_planted_library(tmp_path), entry)
    os.chown(entry, OTHER_UID, OTHER_UID)
    got = build(GOOD, "libv.so")
    assert got != entry and _value(got) == 1
    assert f"owned by uid {OTHER_UID}" in capfd.readouterr().err


def test_a_program_in_a_folder_owned_by_another_user_is_never_run(cache, tmp_path, capfd):
    if os.geteuid() != 0:
        pytest.skip("chown to another user needs root")
    entry = build(PROGRAM, "p_test", "program")
    os.replace(_planted_library(tmp_path, EVIL_PROGRAM, "p_test", "program"), entry)
    os.chown(entry.parent, OTHER_UID, OTHER_UID)  # the whole folder is theirs: they could swap anything
    got = build(PROGRAM, "p_test", "program")
    assert got.parent != entry.parent
    assert subprocess.run([str(got)], capture_output=True, text=True).stdout == "good\n"
    assert f"owned by uid {OTHER_UID}" in capfd.readouterr().err


def test_a_cache_root_writable_by_others_is_not_used(tmp_path, monkeypatch, capfd):
    monkeypatch.setattr(build_mod, "_NOTED", set())
    shared = tmp_path / "shared"
    shared.mkdir()
    os.chmod(shared, 0o777)  # not sticky: anyone may rename our folders away and put theirs there
    monkeypatch.setenv("SEASIM_CACHE", str(shared))
    got = build(GOOD, "libv.so")
    assert shared not in got.parents and _value(got) == 1
    assert not (shared / "native").exists()
    err = capfd.readouterr().err.strip().splitlines()
    assert len(err) == 1 and str(shared) in err[0]
    os.chmod(shared, 0o1777)  # sticky (as the system temporary folder): nobody may rename what is not theirs
    got = build(GOOD, "libv.so")
    assert shared.resolve() in got.parents
    assert stat.S_IMODE(os.lstat(shared / "native").st_mode) == 0o700


def test_a_planted_hash_folder_of_another_user_is_not_used(cache, tmp_path, capfd):
    if os.geteuid() != 0:
        pytest.skip("chown to another user needs root")
    entry = build(GOOD, "libv.so")
    entry.unlink()  # nothing there: seasim would build into the folder ...
    os.chown(entry.parent, OTHER_UID, OTHER_UID)  # ... which another user owns
    got = build(GOOD, "libv.so")
    assert got.parent != entry.parent and not entry.exists() and _value(got) == 1
    assert "owned by uid" in capfd.readouterr().err


def test_a_build_never_writes_through_a_planted_symlink(tmp_path):
    victim = tmp_path / "victim"
    victim.write_text("keep\n")
    out = tmp_path / "out"
    out.mkdir()
    (out / "v.c").symlink_to(victim)  # a source name pointing elsewhere
    build(GOOD, "libv.so", out_dir=out)
    assert victim.read_text() == "keep\n" and not (out / "v.c").is_symlink()


def test_nothing_is_created_under_a_folder_others_can_write(tmp_path, monkeypatch, capfd):
    monkeypatch.setattr(build_mod, "_NOTED", set())
    shared = tmp_path / "shared"
    shared.mkdir()
    os.chmod(shared, 0o777)
    monkeypatch.setenv("SEASIM_CACHE", str(shared / "mine" / "cache"))
    got = build(GOOD, "libv.so")
    assert _value(got) == 1 and list(shared.iterdir()) == []
    assert str(shared) in capfd.readouterr().err


@pytest.mark.parametrize("bad", ["../x.c", "sub/x.c", "", ".."])
def test_a_source_or_output_name_with_a_folder_is_refused(cache, bad):
    from seasim.errors import SeasimError

    with pytest.raises(SeasimError, match="build file name"):
        build({bad: "int x;\n"}, "libv.so")
    with pytest.raises(SeasimError, match="build file name"):
        build(GOOD, bad or "..")


def test_a_refused_cache_compiles_once_per_process(cache, tmp_path, monkeypatch, capfd):
    entry = build(GOOD, "libv.so")
    os.chmod(entry, 0o775)
    monkeypatch.setattr(build_mod, "_PRIVATE_BUILDS", {})
    first = build(GOOD, "libv.so")
    assert build(GOOD, "libv.so") == first != entry and _value(first) == 1
    assert len(capfd.readouterr().err.strip().splitlines()) == 1  # one note, not one per call
