"""The control loop's callback in C, installed with :func:`mujoco.set_mjcb_control` (no Python per sample).

:func:`attach` is the runtime's hook: given a :class:`seasim.runtime.ControlLoop` (read by duck
typing: this package sits below the runtime) and the mode ``"auto" | "on" | "off"``, it returns a
:class:`NativeLoop` or ``None`` with a one-line note saying why the Python path runs instead.
Covered: every fused linear controller (:class:`~seasim.runtime.LinearController`, and the PID
whose :class:`~seasim.runtime.LinearCore` describes its back-calculation as ``native_anti_windup``),
and any controller whose ``native_update()`` returns a :class:`NativeUpdate` (the exo cascade,
:mod:`seasim.exo.control.native`; deterministic sensor faults, :mod:`seasim.controllers.native`). Not covered
(Python path, with the note): wrappers without a native law (the safety layer, sensor noise), and
state logging of a non-fused controller whose :class:`NativeUpdate` cannot record states.

MuJoCo 4.0.1 (checked): ``set_mjcb_control`` accepts a ctypes function of a loaded library
(``CDLL(path).seasim_ctrl_cb``) and then calls it from C; a bare address or ``c_void_p`` is refused.
The library is compiled against the headers in the wheel (``mujoco/include``) and needs no link
against libmujoco: it reads ``d->time``, ``d->sensordata`` and writes ``d->ctrl`` (and, for the exo's
world, ``d->qfrc_applied``). The loaded library and every array it points to are kept alive by the
:class:`NativeLoop` for as long as it exists.
"""

from __future__ import annotations

import ctypes
import os
import sys
from dataclasses import dataclass, field
from typing import Callable

import mujoco
import numpy as np

from ..errors import SeasimError, check
from .build import CompileError, build, find_compiler
from .loop_source import LOOP, sources

__all__ = ["MODES", "NativeUpdate", "NativeLoop", "attach", "mujoco_include", "available"]

MODES = ("auto", "on", "off")

_LIBS: dict = {}
_NOTED: set = set()


@dataclass
class NativeUpdate:
    """A controller's update as C, from a higher layer (plain arrays only cross this boundary).

    ``sources`` are C files (they may ``#include "seasim_loop.h"``) defining ``symbol`` with the
    signature ``void f(void *ctx, mjData *d, int64_t k, const double *v, double *u)``: at sample
    ``k``, the inputs ``v`` (n x n_inputs, as the Python ``update`` gets them) -> the commands ``u``
    (n). ``make_ctx(lib)`` returns the address of its context struct (keeping what it points to
    alive); ``push()`` copies Python-side state into the context after a reset, ``pull()`` copies
    the context back (counters) after each stretch of steps; ``log_states(log_x)``, if given, makes
    the C record the controller's states into the loop's ``log_x`` (n_log, n, n_states) after every
    logged sample, as the Python loop's ``state_vector(log_x[k])``.
    """

    sources: dict
    symbol: str
    make_ctx: Callable
    push: Callable = lambda: None
    pull: Callable = lambda: None
    keep: list = field(default_factory=list)
    log_states: Callable | None = None


def mujoco_include() -> str:
    """The MuJoCo C headers shipped in the Python wheel."""
    return os.path.join(os.path.dirname(mujoco.__file__), "include")


def available() -> str | None:
    """None if native loops can be built here, else why not (one line)."""
    if find_compiler() is None:
        return "no C compiler found (cc, gcc, clang or $CC)"
    if not os.path.exists(os.path.join(mujoco_include(), "mujoco", "mujoco.h")):
        return "the mujoco wheel has no C headers"
    return None


_BLAS_NAMES = ("scipy_cblas_dgemv64_", "scipy_cblas_ddot64_", "scipy_cblas_dgemm64_")


def numpy_blas():
    """``(gemv, dot, gemm)`` addresses of the 64-bit-integer CBLAS numpy itself calls, or None.

    The C loop calls them exactly as ``numpy.dot`` does (row-major gemv for a matrix times a
    vector, dot for one row, gemm for two matrices), so its sums are the Python path's, bit for bit.
    """
    import glob

    for path in sorted(glob.glob(os.path.join(os.path.dirname(np.__file__), os.pardir, "numpy.libs", "*openblas*"))):
        try:
            lib = ctypes.CDLL(path)
            fns = [getattr(lib, name) for name in _BLAS_NAMES]
        except (OSError, AttributeError):
            continue
        _LIBS[path] = lib
        return tuple(ctypes.cast(f, ctypes.c_void_p).value for f in fns)
    return None


def load_library(extra: dict | None = None, include_dir: str | None = None) -> ctypes.CDLL:
    """Compile (cached by content) and load the loop core with ``extra`` sources, wired to numpy's BLAS.

    ``include_dir`` (default: the wheel's, :func:`mujoco_include`) holds the MuJoCo headers; a
    library whose ``mjVERSION_HEADER`` is not the running ``mujoco.mj_version()`` is refused
    (:class:`CompileError`) rather than loaded with another ``mjData`` layout.
    """
    srcs = sources(extra)
    path = build(
        srcs,
        "libseasim_loop.so",
        "shared",
        flags=("-std=c99", "-Wall", "-Wextra", "-Werror"),
        include_dirs=(include_dir or mujoco_include(),),
    )
    key = str(path)
    if key not in _LIBS:
        lib = ctypes.CDLL(key)
        compiled, running = lib.seasim_mujoco_header_version(), mujoco.mj_version()
        if compiled != running:
            raise CompileError(
                f"{key} was compiled against MuJoCo headers {compiled}, this is MuJoCo "
                f"{running}: delete {path.parent} and run again"
            )
        lib.seasim_set_blas.argtypes = [ctypes.c_void_p] * 3
        lib.seasim_set_active.argtypes = [ctypes.c_void_p]
        blas = numpy_blas()
        lib.seasim_set_blas(*(blas or (None, None, None)))
        lib.seasim_blas = blas is not None
        _LIBS[key] = lib
    return _LIBS[key]


def _note(message: str) -> str:
    if message not in _NOTED:
        _NOTED.add(message)
        print(f"seasim: {message}", file=sys.stderr)
    return message


def attach(loop, mode: str):
    """``(NativeLoop or None, note)`` for ``loop`` in ``mode`` (see module docstring)."""
    check(mode in MODES, "native", mode, "one of " + ", ".join(MODES))
    if mode == "off":
        return None, "native off (requested)"
    why = available()
    if why is not None:
        if mode == "on":
            raise SeasimError("native", mode, f"auto or off ({why})")
        return None, f"native off: {why}"
    ctrl = loop.ctrl
    update = None
    if loop.core is None:
        update = ctrl.native_update()
        if update is None:
            update = f"{type(ctrl).__name__} has no native law"
        if not isinstance(update, NativeUpdate):
            return None, _note(f"native control loop: {update or 'no native law'}, this run uses the Python path")
        if loop.log_states and update.log_states is None:
            return None, _note(f"native control loop: state logging of {type(ctrl).__name__} runs on the Python path")
    elif loop.core.on_saturation is not None and loop.core.native_anti_windup is None:
        return None, _note(
            f"native control loop: {type(ctrl).__name__}'s saturation handling has no "
            f"native form, this run uses the Python path"
        )
    try:
        nat = NativeLoop(loop, update)
        return nat, "native on" + (
            "" if nat.lib.seasim_blas else " (numpy's BLAS not found: sums in plain loops, ulp-level differences)"
        )
    except (CompileError, OSError) as exc:
        if mode == "on":
            raise
        return None, _note(f"native control loop: build failed, Python path ({str(exc).splitlines()[0]})")


class NativeLoop:
    """The C callback of one :class:`~seasim.runtime.ControlLoop`, over the loop's own arrays."""

    def __init__(self, loop, update: NativeUpdate | None = None):
        self.loop, self.update_spec = loop, update
        self.lib = load_library(update.sources if update is not None else None)
        self.cb = self.lib.seasim_ctrl_cb
        self.keep: list = []
        n = loop.ch.n
        core = loop.core
        self.prev = np.zeros(n)
        vals = dict(
            data=loop.data._address,
            tol=loop.tol,
            period=loop.period,
            rk4=int(loop.rk4),
            delay=loop.delay,
            n=n,
            sens_lo=loop.sens_lo,
            ns=loop.ns,
            nxz=loop.nxz,
            nr=loop.nr,
            L=loop.row_len,
            n_log=loop.n_log,
            table=loop.table,
            log_t=loop.log_t,
            scratch=loop._scratch,
            fused=int(core is not None),
            ref_part=np.ascontiguousarray(loop.ref_part),
            n_ref_rows=len(loop.ref_part),
            f_max=loop.f_max,
            limit=float(loop.f_max.min()),
            motor_ids=loop.motor_ids.astype(np.int64),
            dist_ids=loop.dist_ids.astype(np.int64),
            w_table=np.ascontiguousarray(loop.w_table, float),
            n_w_rows=len(loop.w_table),
            has_w=int(loop.has_disturbance),
            prev=self.prev,
            sat=np.zeros(n),
            u_scr=np.zeros(2 * n),
            w_scr=np.zeros(max(loop.ns, 1)),
            o_scr=np.zeros(n + loop.nxz),
            uses_refs=int(loop.uses_refs),
        )
        if core is not None:
            aw = core.native_anti_windup
            vals.update(M_f=loop.M_f, core_limit=float(core.limit))
            if aw is not None:
                vals.update(
                    has_aw=1,
                    aw_offset=int(aw["offset"]),
                    aw_stride=int(aw["stride"]),
                    aw_gain=float(aw["gain"]),
                    aw_umax=np.asarray(aw["u_max"], float),
                )
        else:
            ni = loop.v.shape[1]
            cols = np.full(n * ni, -1, np.int64)
            gains = np.zeros(n * ni)
            for r in range(n * ni):
                nz = np.flatnonzero(loop.G[r])
                check(len(nz) <= 1, "G", r, "one nonzero per row")
                if len(nz):
                    cols[r], gains[r] = nz[0], loop.G[r, nz[0]]
            fn = getattr(self.lib, update.symbol)
            vals.update(
                ni=ni,
                g_col=cols,
                g_gain=gains,
                v=loop.v_flat,
                update=ctypes.cast(fn, ctypes.c_void_p).value,
                ctx=update.make_ctx(self.lib),
            )
            if loop.log_states:
                update.log_states(loop.log_x)
        self.struct = LOOP.make(self.keep, **vals)
        self.addr = ctypes.addressof(self.struct)

    # state sync: the ControlLoop's _state list <-> the struct
    def push(self) -> None:
        """After :meth:`ControlLoop.reset`: the loop's state into C."""
        st, s = self.loop._state, self.struct
        s.next, s.k, s.updates, s.armed, s.t0 = st[0], st[1], st[2], int(st[3]), st[4]
        self.prev[:] = st[5]
        if self.update_spec is not None:
            self.update_spec.push()

    def pull(self) -> None:
        """After steps: C's state into the loop (what ``k_next``, ``updates`` and ``trace`` read)."""
        st, s = self.loop._state, self.struct
        st[0], st[1], st[2], st[3] = s.next, s.k, s.updates, bool(s.armed)
        st[5] = self.prev.copy()
        if self.update_spec is not None:
            self.update_spec.pull()

    def install(self) -> None:
        self.lib.seasim_set_active(self.addr)
        mujoco.set_mjcb_control(self.cb)

    def uninstall(self) -> None:
        mujoco.set_mjcb_control(None)
        self.lib.seasim_set_active(None)
        self.pull()

    def step(self, nstep: int) -> None:
        """``mj_step`` with the C callback installed throughout (it returns at once between samples)."""
        mujoco.mj_step(self.loop.model, self.loop.data, nstep)
        self.pull()
