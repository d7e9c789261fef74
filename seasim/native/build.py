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
"""

from __future__ import annotations

import hashlib
import os
import shutil
import subprocess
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


def cache_dir() -> Path:
    """The folder compiled code is cached in (see module docstring)."""
    root = os.environ.get("SEASIM_CACHE")
    if root:
        return Path(root) / "native"
    base = os.environ.get("XDG_CACHE_HOME") or os.path.join(os.path.expanduser("~"), ".cache")
    return Path(base) / "seasim" / "native"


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
    folder = Path(out_dir) if out_dir is not None else cache_dir() / digest
    target = folder / name
    if out_dir is None and target.exists():
        return target
    folder.mkdir(parents=True, exist_ok=True)
    for fname, text in sources.items():
        path = folder / fname
        if not path.exists() or path.read_text() != text:
            tmp = folder / f".{fname}.{os.getpid()}"
            tmp.write_text(text)
            os.replace(tmp, path)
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
        if os.path.exists(tmp):
            os.unlink(tmp)
    return target
