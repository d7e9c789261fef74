"""Run the small dense linear algebra of a design on one BLAS thread.

The matrices of these designs are tiny (at most ~10 x 10), yet OpenBLAS (bundled separately
with numpy, scipy and slycot) starts worker threads for them. On this project's 2-core machines,
with another process busy, slycot's sb10ad gamma search was measured 8-30x slower that way
(the synthesis tests: 31 s against 3.7 s with OPENBLAS_NUM_THREADS=1). :func:`single_thread`
sets every loaded OpenBLAS to one thread for the duration of a block and restores the previous
counts. It is a no-op where no OpenBLAS with the ``*openblas*_set_num_threads*`` API is loaded.
"""

from __future__ import annotations

import contextlib
import ctypes
import functools
import sys
from collections.abc import Callable, Iterator
from pathlib import Path
from typing import ParamSpec, TypeVar

__all__ = ["single_thread", "single_threaded"]

_NAMES = (
    ("scipy_openblas_get_num_threads64_", "scipy_openblas_set_num_threads64_"),
    ("scipy_openblas_get_num_threads", "scipy_openblas_set_num_threads"),
    ("openblas_get_num_threads64_", "openblas_set_num_threads64_"),
    ("openblas_get_num_threads", "openblas_set_num_threads"),
)
_handles: list | None = None

_P = ParamSpec("_P")
_R = TypeVar("_R")


def _find() -> list:
    """(get, set) function pairs of the OpenBLAS libraries bundled with numpy, scipy and slycot."""
    found = []
    seen = set()
    for mod in ("numpy", "scipy", "slycot"):
        m = sys.modules.get(mod)
        file = getattr(m, "__file__", None) if m is not None else None
        if not file:
            continue
        libs = Path(file).resolve().parent.parent / f"{mod}.libs"
        for lib in sorted(libs.glob("*openblas*.so*")) if libs.is_dir() else []:
            if lib in seen:
                continue
            seen.add(lib)
            try:
                cdll = ctypes.CDLL(str(lib))
            except OSError:
                continue
            for get_name, set_name in _NAMES:
                get_f, set_f = getattr(cdll, get_name, None), getattr(cdll, set_name, None)
                if get_f is not None and set_f is not None:
                    get_f.restype = ctypes.c_int
                    set_f.argtypes = [ctypes.c_int]
                    found.append((get_f, set_f))
                    break
    return found


@contextlib.contextmanager
def single_thread() -> Iterator[None]:
    """Context manager: one BLAS thread inside, previous thread counts restored after."""
    global _handles
    if _handles is None:
        import slycot  # noqa: F401  (load it so that its bundled OpenBLAS is found)

        _handles = _find()
    old = []
    for get_f, set_f in _handles:
        try:
            old.append((set_f, int(get_f())))
            set_f(1)
        except Exception:  # pragma: no cover - exotic BLAS builds
            pass
    try:
        yield
    finally:
        for set_f, n in old:
            try:
                set_f(n)
            except Exception:  # pragma: no cover
                pass


def single_threaded(func: Callable[_P, _R]) -> Callable[_P, _R]:
    """Decorator: run ``func`` inside :func:`single_thread`."""

    @functools.wraps(func)
    def wrapper(*args: _P.args, **kw: _P.kwargs) -> _R:
        with single_thread():
            return func(*args, **kw)

    return wrapper
