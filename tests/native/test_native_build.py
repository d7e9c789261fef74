"""The native build cache: keyed by what the C includes, not only by where it lives."""

import shutil

import mujoco
import pytest

from seasim.native.build import CompileError, build, find_compiler
from seasim.native.callback import load_library, mujoco_include

pytestmark = pytest.mark.skipif(find_compiler() is None, reason="no C compiler")

SRC = {"x.c": '#include "v.h"\nint seasim_v(void) { return V; }\n'}


def test_a_changed_header_in_the_same_folder_is_a_new_build(tmp_path, monkeypatch):
    monkeypatch.setenv("SEASIM_CACHE", str(tmp_path / "cache"))
    inc = tmp_path / "inc"
    inc.mkdir()
    (inc / "v.h").write_text("#define V 1\n")
    first = build(SRC, "libv.so", include_dirs=(str(inc),))
    assert build(SRC, "libv.so", include_dirs=(str(inc),)) == first
    (inc / "v.h").write_text("#define V 2\n")  # a new wheel behind the same venv path
    second = build(SRC, "libv.so", include_dirs=(str(inc),))
    assert second != first
    import ctypes

    assert ctypes.CDLL(str(first)).seasim_v() == 1 and ctypes.CDLL(str(second)).seasim_v() == 2


def test_a_loop_library_built_for_another_mujoco_is_refused(tmp_path, monkeypatch):
    monkeypatch.setenv("SEASIM_CACHE", str(tmp_path / "cache"))
    inc = tmp_path / "include"
    shutil.copytree(mujoco_include(), inc)
    header = inc / "mujoco" / "mujoco.h"
    text = header.read_text()
    running = mujoco.mj_version()
    assert f"#define mjVERSION_HEADER {running}" in text
    header.write_text(text.replace(f"#define mjVERSION_HEADER {running}", f"#define mjVERSION_HEADER {running - 1}"))
    with pytest.raises(CompileError, match=f"compiled against MuJoCo headers {running - 1}, this is MuJoCo {running}"):
        load_library(include_dir=str(inc))
    assert load_library().seasim_mujoco_header_version() == running
