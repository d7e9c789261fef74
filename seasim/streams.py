"""The standard streams of a command: one line on stderr, closed descriptors, encodings, a failed stdout.

Used by the one CLI handler (:func:`seasim.errors.guarded`); nothing here raises.
"""

from __future__ import annotations

import os
import sys

__all__ = ["say", "guard_std_streams", "stdout_failed", "silence_stdout"]


def say(line: str) -> None:
    """One line on standard error (newlines inside a message are folded)."""
    if sys.stderr is None:  # closed (2>&-): print(file=None) would write to standard output
        return
    try:
        print(" ".join(line.split("\n")), file=sys.stderr, flush=True)
    except (OSError, ValueError):
        pass


def _fd_open(fd: int) -> bool:
    try:
        os.fstat(fd)
    except OSError:
        return False
    return True


def guard_std_streams() -> bool:
    """The one guard of the standard streams, before any work (:func:`seasim.errors.guarded`).

    - a closed descriptor 0, 1 or 2 (``>&-``) is pointed at ``/dev/null`` first, so that no file
      seasim opens later can get it (a C library's ``printf`` would then write into that file);
    - a closed standard output is reported (returns True): the caller refuses it with one line, exit 2,
      before anything runs (what the command prints would be lost);
    - text that the terminal's encoding cannot show (a non-ASCII path under ``LC_ALL=C`` or
      ``PYTHONIOENCODING=ascii``) is written with backslash escapes instead of raising.
    """
    closed = [fd for fd in (0, 1, 2) if not _fd_open(fd)]
    for fd in closed:
        try:
            devnull = os.open(os.devnull, os.O_RDWR)
            if devnull != fd:
                os.dup2(devnull, fd)
                os.close(devnull)
        except OSError:
            pass
    for stream in (sys.stdout, sys.stderr):
        reconfigure = getattr(stream, "reconfigure", None)
        if reconfigure is not None:
            try:
                reconfigure(errors="backslashreplace")
            except (OSError, ValueError, AttributeError):
                pass
    if sys.stdout is None or 1 in closed:
        try:
            is_fd1 = sys.stdout is None or sys.stdout.fileno() == 1
        except (OSError, ValueError, AttributeError):  # a captured stream (tests): not fd 1
            is_fd1 = False
        return is_fd1
    return False


def stdout_failed() -> bool:
    """Whether standard output cannot take what was printed (closed pipe, full device)."""
    try:
        sys.stdout.flush()
    except (OSError, ValueError):
        return True
    return False


def silence_stdout() -> None:
    """Point a failed standard output at /dev/null so that the exit-time flush does not fail again."""
    try:
        fd = sys.stdout.fileno()
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, fd)
        os.close(devnull)
    except (OSError, ValueError, AttributeError):  # io.UnsupportedOperation is both: captured streams
        pass
