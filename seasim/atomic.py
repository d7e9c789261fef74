"""Atomic file output: write to a temporary file in the same folder, verify it, then rename.

A crash, Ctrl-C or a full disk never leaves a half-written file under the final name:

- the target must be a regular file or not exist yet: a directory, a symlink (dangling or not),
  a device, a FIFO or a socket is refused with a one-line :class:`~seasim.errors.SeasimError`
  naming the path, so ``--out /dev/null`` never replaces ``/dev/null``;
- the temporary file is flushed to disk (``fsync``) and optionally checked by a ``verify``
  function before ``os.replace`` gives it its name; the folder is fsynced after the rename;
- temporary files are named ``.<name>.seasim-<pid>-<random><suffix>``: one left behind by a
  killed process (its pid no longer runs) is deleted by the next write of the same target.
"""

from __future__ import annotations

import errno
import json
import os
import stat
import tempfile
from contextlib import contextmanager
from pathlib import Path
from typing import Callable

from .errors import SeasimError

__all__ = [
    "atomic_path",
    "write_text",
    "write_bytes",
    "write_json",
    "check_target",
    "fsync_path",
    "read_limited",
    "stale_temporaries",
    "TEMP_TAG",
    "make_out_folder",
]

TEMP_TAG = ".seasim-"
"""Marker in the names of temporary files (``.<name>.seasim-<pid>-<random><suffix>``)."""

_UMASK = os.umask(0)
os.umask(_UMASK)

_KINDS = (
    (stat.S_ISDIR, "a directory"),
    (stat.S_ISLNK, "a symbolic link"),
    (stat.S_ISCHR, "a character device"),
    (stat.S_ISBLK, "a block device"),
    (stat.S_ISFIFO, "a FIFO"),
    (stat.S_ISSOCK, "a socket"),
)


def _kind(mode: int) -> str:
    for test, name in _KINDS:
        if test(mode):
            return name
    return "not a regular file"


def check_target(path: os.PathLike, field: str = "output file") -> Path:
    """``path`` if it is a regular file or does not exist; else our error naming ``field`` and the path.

    Symbolic links are refused even when they point to a regular file: the rename would replace
    the link, not the file it points to.
    """
    path = Path(path)
    try:
        st = os.lstat(path)
    except FileNotFoundError:
        return path
    except OSError as exc:
        raise SeasimError(field, str(path), f"a writable path ({exc.strerror})") from None
    if not stat.S_ISREG(st.st_mode):
        raise SeasimError(
            field, str(path), f"a regular file or a new name (it is {_kind(st.st_mode)}; seasim never replaces one)"
        )
    return path


def read_limited(path: os.PathLike, field: str, limit: int, what: str = "a readable file") -> bytes:
    """The bytes of the regular file ``path`` (at most ``limit``); our error naming ``field`` otherwise.

    Opened without blocking and checked with ``fstat`` before any read, so that a FIFO, a device
    (``/dev/zero``) or a folder is refused at once instead of hanging or filling the memory.
    """
    path = Path(path)
    try:
        fd = os.open(path, os.O_RDONLY | getattr(os, "O_NONBLOCK", 0))
    except FileNotFoundError:
        raise SeasimError(field, str(path), f"{what} (no such file)") from None
    except OSError as exc:
        raise SeasimError(field, str(path), f"{what} ({exc.strerror})") from None
    try:
        mode = os.fstat(fd).st_mode
        if not stat.S_ISREG(mode):
            raise SeasimError(field, str(path), f"{what} (it is {_kind(mode)})")
        with os.fdopen(fd, "rb", closefd=False) as f:
            data = f.read(limit + 1)
    except OSError as exc:
        raise SeasimError(field, str(path), f"{what} ({exc.strerror})") from None
    finally:
        os.close(fd)
    if len(data) > limit:
        raise SeasimError(field, str(path), f"{what} of at most {limit} bytes")
    return data


def _pid_alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:
        return True
    return True


def stale_temporaries(path: os.PathLike) -> list[Path]:
    """Temporary files of ``path`` left by processes that no longer run (a kill during a write)."""
    path = Path(path)
    prefix = f".{path.name}{TEMP_TAG}"
    stale = []
    try:
        entries = list(os.scandir(path.parent))
    except OSError:
        return []
    for entry in entries:
        if not entry.name.startswith(prefix):
            continue
        pid_text = entry.name[len(prefix) :].split("-", 1)[0]
        if (
            pid_text.isdigit()
            and int(pid_text) != os.getpid()
            and not _pid_alive(int(pid_text))
            and entry.is_file(follow_symlinks=False)
        ):
            stale.append(Path(entry.path))
    return stale


def fsync_path(path: os.PathLike, directory: bool = False) -> None:
    """Flush ``path`` (a file, or a folder's entries with ``directory``) to disk."""
    flags = os.O_RDONLY | (getattr(os, "O_DIRECTORY", 0) if directory else 0)
    try:
        fd = os.open(path, flags)
    except OSError:
        if directory:  # some file systems cannot open folders: the rename is then as durable as it gets
            return
        raise
    try:
        os.fsync(fd)
    except OSError as exc:
        if not (directory and exc.errno in (errno.EINVAL, errno.EBADF)):
            raise
    finally:
        os.close(fd)


def _make_parent(path: Path, field: str) -> None:
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise SeasimError(
            field,
            str(path),
            f"a path whose folder exists or can be made ({exc.strerror}: {exc.filename or path.parent})",
        ) from None
    if not path.parent.is_dir():
        raise SeasimError(field, str(path), f"a path whose folder is a directory ({path.parent} is not)")


@contextmanager
def atomic_path(
    path: os.PathLike,
    suffix: str | None = None,
    verify: Callable[[Path], None] | None = None,
    field: str = "output file",
):
    """Yield a temporary path next to ``path``; rename it onto ``path`` if the block succeeds.

    Parameters
    ----------
    path : path
        The final name: a regular file or a new name (see :func:`check_target`).
    suffix : str, optional
        Suffix of the temporary name (default: that of ``path``), for writers that pick a format
        from the file name (numpy, matplotlib, imageio).
    verify : callable, optional
        ``verify(tmp)`` runs after the block and the fsync, before the rename; it raises (our
        error) if the file is not complete. The temporary file is then deleted.
    field : str
        The option or role named in errors (``"--video"``, ``"--out"``).
    """
    path = check_target(path, field)
    _make_parent(path, field)
    for old in stale_temporaries(path):
        try:
            old.unlink()
        except OSError:
            pass
    sfx = suffix if suffix is not None else path.suffix
    try:
        fd, tmp = tempfile.mkstemp(prefix=f".{path.name}{TEMP_TAG}{os.getpid()}-", suffix=sfx, dir=path.parent)
    except OSError as exc:
        raise SeasimError(field, str(path), f"a path in a writable folder ({exc.strerror})") from None
    os.close(fd)
    try:
        yield Path(tmp)
        fsync_path(tmp)
        if verify is not None:
            verify(Path(tmp))
        os.chmod(tmp, 0o666 & ~_UMASK)  # mkstemp makes 0600; give the file the usual mode
        check_target(path, field)  # it may have become something else while we wrote
        os.replace(tmp, path)
        fsync_path(path.parent, directory=True)
    except BaseException as exc:
        try:
            os.unlink(tmp)
        except OSError:
            pass
        if isinstance(exc, OSError):  # full disk, file too large, I/O error: name the final path
            raise SeasimError(
                field, str(path), f"a path that can be written completely ({exc.strerror or exc})"
            ) from exc
        raise


def write_bytes(path: os.PathLike, data: bytes, field: str = "output file") -> Path:
    """Atomically write ``data`` to ``path``; a short write (full disk) raises and leaves no file."""
    with atomic_path(path, field=field) as tmp:
        with open(tmp, "wb") as f:
            f.write(data)
    return Path(path)


def write_text(path: os.PathLike, text: str, field: str = "output file") -> Path:
    """Atomically write ``text`` (UTF-8) to ``path``."""
    return write_bytes(path, text.encode("utf-8"), field)


def write_json(path: os.PathLike, obj, field: str = "output file") -> Path:
    """Atomically write ``obj`` as indented JSON."""
    return write_text(path, json.dumps(obj, indent=2, sort_keys=False) + "\n", field)


def make_out_folder(out: Path, option: str = "--out") -> Path:
    """Create the output folder ``out``; a path that is a file or cannot be made is our one-line error naming ``option``."""
    out = Path(out)
    try:
        out.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise SeasimError(option, str(out), f"a folder that exists or can be made ({exc.strerror})") from None
    if not out.is_dir():
        raise SeasimError(option, str(out), "a folder (it is a file)")
    return out
