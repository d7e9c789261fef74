"""Matplotlib figures written atomically, as PNG, PDF or SVG.

Importing this module chooses no backend: a backend the user chose (``matplotlib.use``,
``MPLBACKEND``, a notebook's inline backend) is kept. With none chosen, matplotlib resolves its own
default at the first figure, Agg where there is no display; :func:`save_figure` chooses Agg itself
only when it is about to save and no backend has been chosen and no display is set up. The ``seasim``
command (which only writes files) defaults ``MPLBACKEND`` to Agg for its own process.
"""

from __future__ import annotations

import contextlib
import contextvars
import os
import sys
from pathlib import Path

import matplotlib
import matplotlib.pyplot as plt

from ..atomic import atomic_path
from ..errors import SeasimError, check

__all__ = ["plt", "save_figure", "figure_format", "plain_texts", "FIGURE_FORMATS"]

FIGURE_FORMATS = ("png", "pdf", "svg")
"""Figure file formats (``--figure-format``); PDF and SVG are vector output."""

_FORMAT = contextvars.ContextVar("seasim_figure_format", default=None)


@contextlib.contextmanager
def figure_format(fmt: str | None):
    """Within the block, :func:`save_figure` calls that name no ``fmt`` write ``fmt`` (None: the path's
    suffix); how a scenario's ``--figure-format`` reaches every figure it writes."""
    check(fmt is None or fmt in FIGURE_FORMATS, "--figure-format", fmt, "one of " + ", ".join(FIGURE_FORMATS))
    token = _FORMAT.set(fmt)
    try:
        yield
    finally:
        _FORMAT.reset(token)


def _mathtext_ok(text: str, parser) -> bool:
    try:
        parser.parse(text, dpi=72)
    except Exception:  # noqa: BLE001 - pyparsing and matplotlib raise several kinds
        return False
    return True


def plain_texts(fig) -> int:
    """The one sanitiser of figure text: make every text of ``fig`` drawable; returns how many changed.

    Titles, labels and legends may hold text from input files (a motor name, a column name, a file
    name). Characters that are not printable become ``?``; a text with ``$`` that matplotlib's
    mathtext cannot parse (``$\\frac{$``) has its ``$`` escaped, so it is drawn as written instead
    of failing the save. seasim's own mathtext labels (``$W_e^{-1}$``) parse and are kept.
    """
    from matplotlib.mathtext import MathTextParser
    from matplotlib.text import Text

    parser = MathTextParser("path")
    changed = 0
    for artist in fig.findobj(Text):
        text = artist.get_text()
        if not isinstance(text, str) or not text:
            continue
        new = "".join(c if c.isprintable() or c == "\n" else "?" for c in text)
        if "$" in new and not _mathtext_ok(new, parser):
            new = new.replace("\\$", "$").replace("$", "\\$")
        if new != text:
            artist.set_text(new)
            changed += 1
    return changed


def _has_display() -> bool:
    if sys.platform.startswith("linux"):
        return bool(os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY"))
    return True  # macOS and Windows always have a window system


def _headless_backend() -> None:
    """Choose Agg if no backend has been chosen (by the user or by a first pyplot figure) and there is
    no display. Never replaces a backend that is already chosen."""
    if matplotlib.rcParams._get_backend_or_none() is None and not _has_display():  # type: ignore[attr-defined]
        matplotlib.use("Agg")


def save_figure(fig, path: os.PathLike, dpi: int = 120, fmt: str | None = None) -> Path:
    """Save ``fig`` atomically in ``fmt`` (default: the path's suffix, else PNG) and close it.

    With ``fmt`` given (or set by :func:`figure_format`), the path's suffix is replaced by ``.fmt``
    (a scenario names its figures ``*.png``; ``--figure-format pdf`` makes them PDFs). Returns the path.
    """
    path = Path(path)
    fmt = fmt or _FORMAT.get() or (path.suffix[1:].lower() if path.suffix[1:].lower() in FIGURE_FORMATS else "png")
    check(fmt in FIGURE_FORMATS, "--figure-format", fmt, "one of " + ", ".join(FIGURE_FORMATS))
    path = path.with_suffix("." + fmt)
    plain_texts(fig)
    _headless_backend()
    try:
        with atomic_path(path, suffix="." + fmt) as tmp:
            fig.savefig(tmp, dpi=dpi, bbox_inches="tight", format=fmt)
    except (ValueError, OverflowError) as exc:  # values beyond what matplotlib can lay out (1e308, inf)
        raise SeasimError(
            f"figure {path.name}",
            " ".join(str(exc).split())[:120],
            "data that matplotlib can draw (finite values of moderate magnitude in the input)",
        ) from None
    finally:
        plt.close(fig)
    return path
