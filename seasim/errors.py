"""The exception types seasim raises, and the one place where errors become exit codes.

Every user-mistake message names the offending field, the value given and what is allowed, so
that :func:`guarded` (the handler of ``seasim`` and of the scenario scripts) prints it as a
single line (exit code 2) without a traceback.
"""

from __future__ import annotations

import argparse
import errno
import os
import signal
import sys
import threading
from contextlib import contextmanager
from typing import Callable

from .streams import guard_std_streams, say, silence_stdout, stdout_failed

__all__ = [
    "PicklableError",
    "SeasimError",
    "SimulationDiverged",
    "check",
    "short_repr",
    "guarded",
    "Terminated",
    "OneLineParser",
    "EXIT_USER_ERROR",
    "EXIT_DIVERGED",
    "EXIT_INTERRUPTED",
    "EXIT_TERMINATED",
    "MAX_WORKERS",
    "check_workers",
]

MAX_VALUE_CHARS = 200
"""Longest ``repr`` of a bad value quoted in a message (longer ones are cut, keeping the message one line)."""


def short_repr(value: object, limit: int = MAX_VALUE_CHARS) -> str:
    """``repr(value)``, cut to ``limit`` characters (a file's worth of text stays a one-line message)."""
    try:
        text = repr(value)
    except Exception:  # noqa: BLE001 - a broken __repr__ must not hide the real error
        text = f"<{type(value).__name__}>"
    return text if len(text) <= limit else text[: limit - 12] + f"... ({len(text)} chars)"


def _rebuild(cls, args: tuple, state: dict):
    """Unpickle an exception of ``cls`` without calling its ``__init__`` (see :class:`PicklableError`)."""
    exc = cls.__new__(cls)
    BaseException.__init__(exc, *args)
    exc.__dict__.update(state)
    return exc


class PicklableError(Exception):
    """Mixin: an exception that survives pickling whatever its ``__init__`` takes.

    The default ``BaseException.__reduce__`` calls ``cls(*self.args)`` on unpickling, which fails for
    an ``__init__`` taking other arguments than the message; a process pool's result thread then
    dies and the pool hangs. This rebuilds the object from its message and attributes instead.
    """

    def __reduce__(self):
        return _rebuild, (type(self), self.args, dict(self.__dict__))


class SeasimError(PicklableError, ValueError):
    """A user mistake: bad parameter, option, file or name.

    Parameters
    ----------
    field : str
        Dotted name of the offending field (``"SEAParams.k_s"``, ``"--rate"``).
    value : object
        The value that was given.
    allowed : str
        Human-readable description of what is allowed.
    """

    def __init__(self, field: str, value: object, allowed: str):
        self.field = field
        self.value = value
        self.allowed = allowed
        super().__init__(f"{field} = {short_repr(value)} is invalid: allowed {allowed}")


class SimulationDiverged(PicklableError, RuntimeError):
    """The simulation left the physically meaningful range (NaN, Inf, MuJoCo warning, energy growth).

    The partial trace is attached as :attr:`trace` (marked ``complete = False``) so that
    nothing is lost.

    Parameters
    ----------
    message : str
        The diagnosis (what went wrong, with the offending value).
    time : float
        Simulated time at which the divergence was detected, s.
    trace : seasim.trace.Trace, optional
        The samples recorded up to that time.
    sea : str, optional
        Name of the SEA whose state diverged first (None: not attributable to one SEA).
    quantity : str, optional
        What diverged: ``"qpos[3]"``, ``"mujoco warning mjWARN_BADQACC"``, ``"mechanical energy"``.
    last_state : numpy.ndarray, optional
        MuJoCo's ``mjSTATE_FULLPHYSICS`` state at the last check that passed (``mj_setState``
        restores it), so the run can be replayed from just before the divergence.
    last_good_time : float, optional
        Simulated time of ``last_state``, s.
    """

    def __init__(
        self,
        message: str,
        time: float,
        trace=None,
        sea: str | None = None,
        quantity: str | None = None,
        last_state=None,
        last_good_time: float | None = None,
    ):
        self.time = time
        self.trace = trace
        self.sea = sea
        self.quantity = quantity
        self.last_state = last_state
        self.last_good_time = last_good_time
        where = f" (SEA {sea})" if sea else ""
        good = f"; last good state at t = {last_good_time:.6f} s" if last_good_time is not None else ""
        super().__init__(f"simulation diverged at t = {time:.6f} s{where}: {message}{good}")

    def diagnosis(self) -> dict:
        """The diagnosis as a JSON-ready dict (time, SEA, quantity, message, last good time)."""
        return {
            "time_s": float(self.time),
            "sea": self.sea,
            "quantity": self.quantity,
            "message": str(self),
            "last_good_time_s": self.last_good_time,
        }


def check(ok: bool, field: str, value: object, allowed: str) -> None:
    """Raise :class:`SeasimError` unless ``ok``."""
    if not ok:
        raise SeasimError(field, value, allowed)


EXIT_USER_ERROR = 2
EXIT_DIVERGED = 3
EXIT_INTERRUPTED = 130
EXIT_TERMINATED = 128 + signal.SIGTERM


class Terminated(KeyboardInterrupt):
    """SIGTERM, raised like Ctrl-C so that every ``except KeyboardInterrupt`` keeps its partial results."""


class _StdoutError(OSError):
    """Standard output could not take what was printed."""


MAX_WORKERS = 1024
"""Most worker processes any command may ask for (``--workers``): a work bound, checked when parsed."""


def check_workers(value: object, field: str = "--workers") -> int | None:
    """``value`` if it is None or an integer in [1, :data:`MAX_WORKERS`]; else our error naming ``field``."""
    check(
        value is None or (isinstance(value, int) and not isinstance(value, bool) and 1 <= value <= MAX_WORKERS),
        field,
        value,
        f"an integer in [1, {MAX_WORKERS}] (worker processes)",
    )
    return value  # type: ignore[return-value]


class OneLineParser(argparse.ArgumentParser):
    """argparse, but usage errors use our one-line format and exit code 2.

    Every option named ``--workers`` of every seasim parser (commands, their actions, the scenario
    parsers) is bounded here, when parsed and before any work: :func:`check_workers`.
    """

    def error(self, message):  # noqa: D401 - argparse API
        self.exit(EXIT_USER_ERROR, f"seasim: error: {' '.join(str(message).split())}\n")

    def parse_known_args(self, args=None, namespace=None):  # noqa: D401 - argparse API
        ns, rest = super().parse_known_args(args, namespace)
        for action in self._actions:  # argument groups share this list
            if "--workers" in action.option_strings:
                try:
                    check_workers(vars(ns).get(action.dest))
                except SeasimError as exc:
                    self.error(str(exc))
        return ns, rest


def _raise_terminated(signum, frame):
    raise Terminated()


@contextmanager
def _sigterm_as_interrupt():
    """SIGTERM raises :class:`Terminated` while the block runs (main thread only), then as before."""
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    previous = signal.signal(signal.SIGTERM, _raise_terminated)
    try:
        yield
    finally:
        signal.signal(signal.SIGTERM, previous)


def _os_error_line(exc: OSError) -> str:
    reason = exc.strerror or str(exc) or type(exc).__name__
    names = [str(n) for n in (exc.filename, getattr(exc, "filename2", None)) if n is not None]
    if not names:
        if (
            isinstance(exc, (BrokenPipeError, _StdoutError))
            or exc.errno in (errno.EPIPE, errno.ENOSPC)
            or stdout_failed()
        ):
            silence_stdout()
            names = ["standard output"]
            if exc.errno == errno.EPIPE:
                reason = "the reader closed the pipe (Broken pipe)"
        else:
            names = ["a file or stream being written"]
    return f"seasim: error: {' -> '.join(names)}: {reason}"


def _is_compile_error(exc: BaseException) -> bool:
    """Whether ``exc`` is :class:`seasim.native.build.CompileError` (imported only when one is raised)."""
    build = sys.modules.get("seasim.native.build")
    return build is not None and isinstance(exc, build.CompileError)


def _compile_error_line(exc: BaseException) -> str:
    """One line for a C compiler that failed (``$CC``, ``cc``; ``--native on``, ``export-c``)."""
    lines = [ln.strip() for ln in str(exc).splitlines() if ln.strip()]
    first = lines[0] if lines else type(exc).__name__
    detail = next((ln for ln in lines[1:] if "error" in ln.lower()), lines[1] if len(lines) > 1 else "")
    what = short_repr(os.environ.get("CC") or "cc")
    reason = " ".join(f"{first} {detail}".split())[:300]
    return (
        f"seasim: error: C compiler (CC) = {what} is invalid: allowed a compiler that builds seasim's C "
        f"({reason}); set CC to a working one, or run without native code (--native off)"
    )


def guarded(body: Callable[[], int | None], debug: bool = False) -> int:
    """Run ``body()`` and return its exit code; every error becomes one line and an exit code.

    ============================================  =========  ======================================
    raised                                        exit code  line on standard error
    ============================================  =========  ======================================
    :class:`SeasimError` (user mistake)           2          ``seasim: error: <field> = ...``
    ``OSError`` (file system, standard output)    2          ``seasim: error: <path>: <reason>``
    closed standard output (checked first)        2          ``seasim: error: standard output = ...``
    ``CompileError`` (a C compiler that fails)    2          ``seasim: error: C compiler (CC) = ...``
    :class:`SimulationDiverged`                   3          ``seasim: simulation diverged ...``
    Ctrl-C (SIGINT)                               130        ``seasim: interrupted ...``
    SIGTERM (:class:`Terminated`)                 143        ``seasim: terminated (SIGTERM) ...``
    ============================================  =========  ======================================

    A diverged, interrupted or terminated scenario keeps its partial trace (the line names it).
    ``debug`` re-raises instead (tracebacks).
    """
    try:
        if guard_std_streams():
            raise SeasimError(
                "standard output",
                "closed",
                "an open standard output (redirect it to /dev/null to discard what seasim prints)",
            )
        with _sigterm_as_interrupt():
            code = int(body() or 0)
            try:
                sys.stdout.flush()
            except OSError as exc:
                raise _StdoutError(exc.errno, exc.strerror) from exc
        return code
    except SeasimError as exc:
        if debug:
            raise
        say(f"seasim: error: {exc}")
        return EXIT_USER_ERROR
    except SimulationDiverged as exc:
        if debug:
            raise
        saved = getattr(exc, "partial_path", None)
        say(f"seasim: {exc}" + (f" (partial trace kept: {saved})" if saved else ""))
        return EXIT_DIVERGED
    except KeyboardInterrupt as exc:
        if debug:
            raise
        saved = getattr(exc, "partial_path", None)
        what = "terminated (SIGTERM)" if isinstance(exc, Terminated) else "interrupted"
        say(f"seasim: {what}" + (f" (partial trace kept: {saved})" if saved else ""))
        return EXIT_TERMINATED if isinstance(exc, Terminated) else EXIT_INTERRUPTED
    except OSError as exc:
        if debug:
            raise
        say(_os_error_line(exc))
        return EXIT_USER_ERROR
    except MemoryError as exc:
        if debug:
            raise
        what = " ".join(str(exc).split())[:160] or "out of memory"
        say(
            f"seasim: error: memory = {what!r} is invalid: allowed options whose work fits in memory "
            "(lower a rate, duration, count or size)"
        )
        return EXIT_USER_ERROR
    except RecursionError:
        if debug:
            raise
        say(
            "seasim: error: input = <nested too deeply> is invalid: allowed input nested at most a few "
            "hundred levels deep"
        )
        return EXIT_USER_ERROR
    except RuntimeError as exc:
        if debug or not _is_compile_error(exc):
            raise
        say(_compile_error_line(exc))
        return EXIT_USER_ERROR
