"""Compile C with the system compiler, cached by content hash in the user's cache folder.

:func:`find_compiler` looks for ``$CC``, then ``cc``, ``gcc`` and ``clang`` on ``PATH``.
:func:`build` compiles a set of sources into a shared library (``kind="shared"``) or a program
(``kind="program"``) and returns its path. The output lives in
``$XDG_CACHE_HOME/seasim/native/<hash>/`` (``~/.cache`` when ``XDG_CACHE_HOME`` is unset, or
``$SEASIM_CACHE`` when set), where ``<hash>`` is the SHA-256 of the compiler's identity, the flags,
every source's name and text and the text of every header under the ``-I`` folders: the same
sources are compiled once per machine, a changed source, flag or included header (a new MuJoCo
wheel in the same venv path) gets a new folder. The compiler writes into a temporary file in that folder, which
is renamed onto the final name only when the compiler succeeded, so a crash never leaves a
half-written library that a later run would load.

The cache is trusted only as far as it is private (see ``docs/reliability.md``, "Native build
cache"): the folders seasim creates are made ``0700``; before a cached entry is used or a build is
written, every folder from the filesystem root down to the entry is checked with ``lstat`` (the
levels seasim creates: real folders, not symbolic links, owned by the effective user, not writable
by group or others; the folders above them: owned by the user or root, not writable by others
unless sticky) and so is the entry (a regular file, not a symbolic link, one link, owned by the
user, not writable by group or others). A cache that fails a check is not used: the code is built
in a fresh private temporary folder instead, with one ``seasim: note:`` line on standard error.
Sources and outputs are written to new temporary files (``O_CREAT | O_EXCL``: never through a
planted name or symbolic link) and renamed onto their names; the returned path holds no symbolic
link.
"""

from __future__ import annotations

import atexit
import hashlib
import os
import shutil
import stat
import subprocess
import sys
import tempfile
from functools import lru_cache
from pathlib import Path

from ..errors import SeasimError

__all__ = ["STRICT_FLAGS", "CompileError", "find_compiler", "compiler_identity", "cache_dir", "build"]

STRICT_FLAGS = ("-std=c99", "-Wall", "-Wextra", "-Werror", "-pedantic")
"""The flags every generated module must compile with (issue 16)."""

_EXACT_FLAGS = ("-O2", "-ffp-contract=off", "-fno-fast-math")
"""Optimise, but keep IEEE double semantics: no fused multiply-add, no reassociation."""


class CompileError(RuntimeError):
    """The C compiler rejected a source; the message has the compiler's own output."""


def find_compiler() -> str | None:
    """Path of the C compiler to use (``$CC``, ``cc``, ``gcc``, ``clang``), or None if there is none."""
    for name in (os.environ.get("CC"), "cc", "gcc", "clang"):
        if name:
            path = shutil.which(name)
            if path:
                return path
    return None


@lru_cache(maxsize=8)
def compiler_identity(cc: str) -> str:
    """The first line of ``cc --version`` (part of the cache key: another compiler, another build)."""
    try:
        out = subprocess.run([cc, "--version"], capture_output=True, text=True, timeout=30)
    except (OSError, subprocess.SubprocessError) as exc:
        raise CompileError(f"{cc} --version failed: {exc}") from None
    return (out.stdout or out.stderr).splitlines()[0] if (out.stdout or out.stderr) else cc


def _headers_digest(folder: str) -> str:
    """SHA-256 of the names and texts of every ``.h`` file under ``folder`` (part of the cache key).

    The folder's path alone is not enough: a venv upgraded from one MuJoCo to another keeps the
    path of ``mujoco/include`` and changes ``mjData``'s layout (a CI run loaded a library compiled
    against MuJoCo 4.0.1 headers into 4.2.0 and every native run stopped after its first sample).
    """
    h = hashlib.sha256()
    root = Path(folder)
    for path in sorted(root.rglob("*.h")) if root.is_dir() else ():
        h.update(str(path.relative_to(root)).encode() + b"\0" + path.read_bytes() + b"\0")
    return h.hexdigest()


def _cache_base() -> tuple:
    """``(folder given by the user or the default, names of the levels seasim adds under it)``."""
    root = os.environ.get("SEASIM_CACHE")
    if root:
        return Path(root), ("native",)
    base = os.environ.get("XDG_CACHE_HOME") or os.path.join(os.path.expanduser("~"), ".cache")
    return Path(base), ("seasim", "native")


def cache_dir() -> Path:
    """The folder compiled code is cached in (see module docstring)."""
    base, levels = _cache_base()
    return base.joinpath(*levels)


class _Untrusted(Exception):
    """A cache folder or entry that fails a check (the message says which and why)."""


_NOTED: set = set()
_PRIVATE: list = []
_PRIVATE_BUILDS: dict = {}
"""``{(digest, name): path}`` of this process's private builds (compiled once per process, not per call)."""


def _note(message: str) -> None:
    if message not in _NOTED:
        _NOTED.add(message)
        print(f"seasim: note: {message}", file=sys.stderr)


def _check_owned(path: Path, what: str, regular: bool) -> os.stat_result:
    """``lstat(path)`` if it is the user's own private folder (or regular file), else :class:`_Untrusted`."""
    st = os.lstat(path)
    if stat.S_ISLNK(st.st_mode):
        raise _Untrusted(f"{what} {path} is a symbolic link")
    if regular and not stat.S_ISREG(st.st_mode):
        raise _Untrusted(f"{what} {path} is not a regular file")
    if not regular and not stat.S_ISDIR(st.st_mode):
        raise _Untrusted(f"{what} {path} is not a folder")
    if st.st_uid != os.geteuid():
        raise _Untrusted(f"{what} {path} is owned by uid {st.st_uid}, not by this user (uid {os.geteuid()})")
    if st.st_mode & (stat.S_IWGRP | stat.S_IWOTH):
        raise _Untrusted(f"{what} {path} is writable by group or others (mode {stat.S_IMODE(st.st_mode):o})")
    if regular and st.st_nlink != 1:
        raise _Untrusted(f"{what} {path} has {st.st_nlink} hard links")
    return st


def _check_ancestors(base: Path) -> Path:
    """``base`` without symbolic links, if no other user can replace anything in or above it.

    Every folder from the root down to ``base`` must be owned by this user or root and writable by
    nobody else unless sticky (a sticky, world-writable folder such as the system's temporary one
    is fine: nobody may rename what is not theirs there).
    """
    real = Path(os.path.realpath(base))
    for folder in (*reversed(real.parents), real):
        st = os.lstat(folder)
        if not stat.S_ISDIR(st.st_mode):
            raise _Untrusted(f"cache folder {folder} is not a folder")
        if st.st_uid not in (0, os.geteuid()):
            raise _Untrusted(f"cache folder {folder} is owned by uid {st.st_uid}, not by this user or root")
        if st.st_mode & (stat.S_IWGRP | stat.S_IWOTH) and not st.st_mode & stat.S_ISVTX:
            raise _Untrusted(
                f"cache folder {folder} is writable by group or others (mode {stat.S_IMODE(st.st_mode):o})"
            )
    return real


def _mkdir_private(path: Path) -> None:
    try:
        os.mkdir(path, 0o700)
    except FileExistsError:
        pass


def _trusted_folder(digest: str) -> Path:
    """The cache folder of ``digest``, created ``0700`` where missing and checked (:class:`_Untrusted`)."""
    base, levels = _cache_base()
    missing = []
    top = Path(os.path.abspath(base))
    while not os.path.lexists(top):
        missing.append(top)
        top = top.parent
    _check_ancestors(top)  # nothing is created under a folder someone else could change
    for folder in reversed(missing):  # created by seasim: private from the start
        _mkdir_private(folder)
        _check_owned(folder, "cache folder", regular=False)
    folder = _check_ancestors(base)
    for name in (*levels, digest):
        folder = folder / name
        _mkdir_private(folder)
        _check_owned(folder, "cache folder", regular=False)
    return folder


def _private_folder() -> Path:
    """A fresh folder only this process uses (``mkdtemp``: ``0700``, a new name), removed at exit."""
    folder = Path(os.path.realpath(tempfile.mkdtemp(prefix="seasim-native-")))
    if not _PRIVATE:
        atexit.register(lambda: [shutil.rmtree(f, ignore_errors=True) for f in _PRIVATE])
    _PRIVATE.append(folder)
    return folder


def _write_new(folder: Path, name: str, text: str) -> None:
    """``folder/name`` := ``text`` through a new temporary file (``O_EXCL``) renamed onto the name."""
    fd, tmp = tempfile.mkstemp(prefix=f".{name}.", dir=folder)
    try:
        with os.fdopen(fd, "w") as f:
            f.write(text)
        os.replace(tmp, folder / name)
    except BaseException:
        if os.path.lexists(tmp):
            os.unlink(tmp)
        raise


def build(
    sources: dict,
    name: str,
    kind: str = "shared",
    flags=(),
    include_dirs=(),
    libs=("-lm",),
    cc: str | None = None,
    out_dir: os.PathLike | None = None,
) -> Path:
    """Compile ``sources`` (``{file name: C text}``; headers are written beside, only ``.c`` compiled).

    Parameters
    ----------
    sources : dict of str to str
        File names and their text.
    name : str
        File name of the result (``libx.so``, ``x_test``).
    kind : str
        ``"shared"`` (``-shared -fPIC``) or ``"program"``.
    flags : sequence of str
        Further compiler flags (e.g. :data:`STRICT_FLAGS`); :data:`_EXACT_FLAGS` are always added.
    include_dirs : sequence of path
        ``-I`` folders (their paths are part of the cache key).
    out_dir : path, optional
        Build here instead of the cache (no caching: always compiled).

    Returns
    -------
    pathlib.Path
        The library or program.
    """
    if kind not in ("shared", "program"):
        raise SeasimError("kind", kind, "'shared' or 'program'")
    for fname in (name, *sources):
        if not isinstance(fname, str) or os.path.basename(fname) != fname or fname in ("", ".", ".."):
            raise SeasimError("build file name", fname, "a plain file name (no folder)")
    cc = cc or find_compiler()
    if cc is None:
        raise SeasimError("C compiler", None, "a C compiler on PATH (cc, gcc or clang, or $CC)")
    all_flags = list(_EXACT_FLAGS) + list(flags) + (["-shared", "-fPIC"] if kind == "shared" else [])
    all_flags += [f"-I{d}" for d in include_dirs]
    key = hashlib.sha256()
    for part in [compiler_identity(cc), *all_flags, *libs, name]:
        key.update(part.encode() + b"\0")
    for fname in sorted(sources):
        key.update(fname.encode() + b"\0" + sources[fname].encode() + b"\0")
    for d in include_dirs:
        key.update(_headers_digest(str(d)).encode() + b"\0")
    digest = key.hexdigest()[:24]
    if out_dir is not None:
        folder = Path(out_dir)
        folder.mkdir(parents=True, exist_ok=True)
    else:
        try:
            folder = _trusted_folder(digest)
            target = folder / name
            if os.path.lexists(target):
                _check_owned(target, "cached build", regular=True)
                return target
        except (_Untrusted, OSError) as exc:
            why = str(exc) if isinstance(exc, _Untrusted) else f"{exc.filename or cache_dir()}: {exc.strerror or exc}"
            _note(f"native build cache not used: {why}; building in a private temporary folder")
            done = _PRIVATE_BUILDS.get((digest, name))
            if done is not None:
                return done
            folder = _private_folder()
    target = folder / name
    for fname, text in sources.items():
        path = folder / fname
        if os.path.islink(path) or not path.is_file() or path.read_text() != text:
            _write_new(folder, fname, text)
    c_files = [str(folder / f) for f in sorted(sources) if f.endswith(".c")]
    fd, tmp = tempfile.mkstemp(prefix=f".{name}.", dir=folder)
    os.close(fd)
    try:
        cmd = [cc, *all_flags, *c_files, "-o", tmp, *libs]
        res = subprocess.run(cmd, capture_output=True, text=True, timeout=300)
        if res.returncode != 0:
            raise CompileError(
                f"{os.path.basename(cc)} failed ({res.returncode}) on {', '.join(sorted(sources))}:\n"
                + (res.stderr or res.stdout).strip()
            )
        os.chmod(tmp, 0o755)
        os.replace(tmp, target)
    finally:
        if os.path.lexists(tmp):
            os.unlink(tmp)
    if folder in _PRIVATE:
        _PRIVATE_BUILDS[(digest, name)] = target
    return target
