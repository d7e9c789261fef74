"""Where MuJoCo's warnings go: the run's output folder, never ``MUJOCO_LOG.TXT`` in the working folder.

Without a handler MuJoCo appends every warning (a diverging simulation's "Nan, Inf or huge value
in QACC") to ``MUJOCO_LOG.TXT`` in the current folder and prints it. :func:`log_into` installs a
handler (``mujoco.set_mju_user_warning``, process-global; forked workers inherit it) that appends
them to ``<folder>/MUJOCO_LOG.TXT`` instead, or prints them as one ``seasim: warning:`` line each
on standard error when no folder is given. seasim's own divergence checks read ``d.warning``, so
nothing is lost for the diagnosis.
"""

from __future__ import annotations

import os
import sys
import time
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path

import mujoco

__all__ = ["log_into", "LOG_NAME", "current_target"]

LOG_NAME = "MUJOCO_LOG.TXT"
"""File name of the log, as MuJoCo names it."""

_STACK: list = []


def current_target() -> Path | None:
    """The log file warnings go to now (None: standard error, or no handler installed)."""
    return _STACK[-1] if _STACK else None


def _warning(message: str) -> None:
    target = current_target()
    text = " ".join(str(message).split())
    try:
        if target is None:
            print(f"seasim: warning: MuJoCo: {text}", file=sys.stderr, flush=True)
            return
        with open(target, "a", encoding="utf-8") as f:
            f.write(f"WARNING {time.ctime()}: {text}\n")
    except (OSError, ValueError):  # a warning must never break the run
        pass


@contextmanager
def log_into(folder: os.PathLike | None) -> Iterator[None]:
    """Send MuJoCo's warnings to ``folder/MUJOCO_LOG.TXT`` (None: standard error) inside the block."""
    previous = mujoco.get_mju_user_warning()
    _STACK.append(None if folder is None else Path(folder) / LOG_NAME)
    mujoco.set_mju_user_warning(_warning)
    try:
        yield
    finally:
        _STACK.pop()
        mujoco.set_mju_user_warning(previous)
