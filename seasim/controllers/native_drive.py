"""The motor drive (:class:`~seasim.controllers.drive.DriveController`) as C for the native control loop.

:func:`drive_update` wraps the inner controller's native form (its own ``native_update()``, e.g.
the exo cascade or the faulty sensor, or a PID / linear law as an ``sl_group``) in the C function
``seasim_drive_update``, which does per sample, in the same order and arithmetic as
:meth:`DriveController.update`: the inner law on the inputs without ``v_m``; then, powered, the
voltage-mode current limit (the command narrowed to ``b_el v_m +- F(I_peak)`` and +-F_max) or the
current-mode demand (clip to +-I_peak, the current loop's lag, the supply's force-speed line), the
voltage-mode winding lag (``winding_lag``: the sample's mean current through L / R) and the Coulomb
friction; with ``condition=True``, where the drive limited the command, the
anti-windup of the inner force laws conditioned on the command it delivers
(:class:`~seasim.controllers.windup.DriveConditioning`, on the laws' own state arrays, and the
loop's state log rewritten for those rows); unpowered, the terminal condition (shorted, open,
disabled); and the logs (current, nut speed, drive-limited flags). The thermal model runs after the run, from those logs,
as on the Python path.

Not covered (a one-line reason instead, the loop then runs on the Python path): an inner
controller without a native form, or one that can trip (``tripped``: the safety layer's safe
torque off is decided per sample in Python).
"""

from __future__ import annotations

import ctypes
from typing import Any

import numpy as np

from ..drive.model import TERMINALS
from ..native.callback import NativeUpdate
from ..native.cstruct import Struct
from ..native.loop_source import GROUP
from ..runtime import Controller
from .native import linear_group_fields

__all__ = ["DRIVE", "drive_update"]

DRIVE = Struct(
    "sl_drive",
    [
        ("n", "i8", "SEAs"),
        ("ni", "i8", "inputs per SEA (the drive's: the inner's, then v_m)"),
        ("n_inner", "i8", "inputs per SEA of the inner controller"),
        ("i_vm", "i8", "index of v_m among the inputs"),
        (
            "inner_fn",
            ("fn", "void (*%s)(void *ctx, mjData *d, int64_t k, const double *v, double *u)"),
            "the inner controller's update",
        ),
        ("inner_ctx", "ptr", "its context"),
        ("vin", "wf8", "n x n_inner: the inner controller's inputs"),
        ("powered", "i8", "0: the terminal condition (safe torque off, unpowered)"),
        ("all_voltage", "i8", "every SEA's drive is in voltage mode"),
        ("has_fc", "i8", "some Coulomb friction > 0"),
        ("vmode", "pi8", "n: 1 voltage mode, 0 current mode"),
        ("term", "pi8", "n: index in TERMINALS"),
        ("fpa", "pf8", "n: force per ampere eta k_t / c, N/A"),
        ("b_el", "pf8", "n: electrical damping, N s/m"),
        ("f_max", "pf8", "n: actuator force limit, N"),
        ("f_i", "pf8", "n: force at the peak current, N"),
        ("f_c", "pf8", "n: Coulomb friction, N"),
        ("U", "pf8", "n: supply voltage, V"),
        ("R", "pf8", "n: winding resistance, ohm"),
        ("ke_c", "pf8", "n: back-EMF per nut speed, V s/m"),
        ("i_max", "pf8", "n: peak current, A"),
        ("lag", "pf8", "n: current loop's step per sample (1: none)"),
        ("i_prev", "wf8", "n: the current of the last sample, A"),
        ("cmd", "wf8", "n scratch: the inner command, N"),
        ("lim", "wf8", "n scratch: drive-limited flags"),
        ("n_log", "i8", "logged samples"),
        ("log_i", "wf8", "n_log x n, A"),
        ("log_v", "wf8", "n_log x n: nut speed, m/s"),
        ("log_lim", "wf8", "n_log x n: 1 where the drive limited the command"),
        ("k", "i8", "updates since reset"),
        ("log_s", "wf8", "n_log_s x n x ns_log: a group inner's states per sample (NULL: not logged)"),
        ("n_log_s", "i8", "rows of log_s"),
        ("ns_log", "i8", "states per SEA in log_s"),
        ("has_cond", "i8", "1: condition the laws' anti-windup on the delivered command (DriveConditioning)"),
        ("c_adr", "pi8", "n: address of each SEA's first conditioned state (0: none)"),
        ("c_m", "pi8", "n: states conditioned per SEA"),
        ("c_mmax", "i8", "row length of c_g"),
        ("c_g", "pf8", "n x c_mmax: their gains per newton"),
        ("c_a", "pf8", "n: the law's own limit, N (inf: none)"),
        ("target", "wf8", "n scratch: the command the laws are conditioned on, N"),
        ("delta", "wf8", "n scratch: delivered - the law's own clip, N"),
        ("c_log", "wf8", "n_c_log x n x ns_c_log: the loop's state log, rewritten where conditioned (NULL: none)"),
        ("n_c_log", "i8", "rows of c_log"),
        ("ns_c_log", "i8", "states per SEA in c_log"),
        ("wlag", "pi8", "n: 1 where the voltage-mode current lags through the winding's L / R"),
        ("wl_a", "pf8", "n: exp(-dt R / L), the lag's decay over a sample"),
        ("wl_b", "pf8", "n: (1 - wl_a) L / (R dt), the mean of the decay over a sample"),
        ("i_end", "wf8", "n: the winding's current at the end of the last sample, A"),
    ],
)

SOURCE = r"""
#include <math.h>
#include <stdint.h>
#include <string.h>
#include "seasim_loop.h"

@DRIVE@

static double nmin(double a, double b) { return a != a ? a : (b != b ? b : (a < b ? a : b)); }  /* numpy.minimum */
static double nmax(double a, double b) { return a != a ? a : (b != b ? b : (a > b ? a : b)); }  /* numpy.maximum */
static double pmin(double a, double b) { return b < a ? b : a; }                                 /* Python min */
static double pmax(double a, double b) { return b > a ? b : a; }                                 /* Python max */
static double nsign(double x) { return x > 0 ? 1.0 : (x < 0 ? -1.0 : (x != x ? x : 0.0)); }     /* numpy.sign */

/* a PID or linear law (sl_group) as the inner controller */
void seasim_drive_group(void *ctx, mjData *d, int64_t k_loop, const double *v, double *u)
{
    (void)d;
    (void)k_loop;
    sl_group_update((sl_group *)ctx, v, u);
}

/* DriveConditioning.apply: the laws asked for cmd, the drive delivers target: X += g (target - clip(cmd, +-a)) */
static void condition(sl_drive *s, const double *cmd, int64_t k_loop)
{
    int64_t n = s->n, i, t;
    for (i = 0; i < n; ++i) {
        double r = nmin(nmax(cmd[i], -s->c_a[i]), s->c_a[i]);
        s->delta[i] = s->target[i] - r;
    }
    for (i = 0; i < n; ++i) {
        double *x = (double *)(intptr_t)s->c_adr[i];
        for (t = 0; t < s->c_m[i]; ++t) x[t] += s->c_g[i * s->c_mmax + t] * s->delta[i];
    }
    if (s->c_log != NULL && k_loop < s->n_c_log)            /* the loop logged the states before: rewrite */
        for (i = 0; i < n; ++i) {
            const double *x = (const double *)(intptr_t)s->c_adr[i];
            double *dst = s->c_log + (k_loop * n + i) * s->ns_c_log;
            for (t = 0; t < s->c_m[i] && t < s->ns_c_log; ++t) dst[t] = x[t];
        }
}

void seasim_drive_update(void *ctx, mjData *d, int64_t k_loop, const double *v, double *u)
{
    sl_drive *s = (sl_drive *)ctx;
    int64_t n = s->n, ni = s->ni, i, c, k = s->k;
    int logged = k < s->n_log, limited = 0;
    double *cur = logged ? s->log_i + k * n : s->i_prev;
    for (i = 0; i < n; ++i)
        for (c = 0; c < s->n_inner; ++c) s->vin[i * s->n_inner + c] = v[i * ni + c];
    s->inner_fn(s->inner_ctx, d, k_loop, s->vin, u);
    if (!s->powered) {                                      /* the terminal condition */
        for (i = 0; i < n; ++i) {
            double vm = v[i * ni + s->i_vm], e = s->b_el[i] * vm, braking = -e, F;
            if (s->term[i] == 1) {                          /* open */
                braking = 0.0;
            } else if (s->term[i] == 2) {                   /* disabled: the diodes conduct past the supply */
                double over = fabs(vm) * s->ke_c[i] - s->U[i];
                braking = over > 0 ? -copysign(over / s->R[i] * s->fpa[i], vm) : 0.0;
            }
            F = s->vmode[i] ? braking + e : braking;
            u[i] = F;
            cur[i] = (F - e * (s->vmode[i] ? 1.0 : 0.0)) / s->fpa[i];
            s->i_end[i] = cur[i];
        }
    } else if (s->all_voltage) {
        for (i = 0; i < n; ++i) {
            double bv = s->b_el[i] * v[i * ni + s->i_vm], lo = bv - s->f_i[i], hi = bv + s->f_i[i];
            s->lim[i] = (u[i] < lo || u[i] > hi) ? 1.0 : 0.0;
            limited |= s->lim[i] != 0.0;
        }
        if (limited && s->has_cond) memcpy(s->cmd, u, (size_t)n * sizeof(double));
        for (i = 0; i < n; ++i) {
            double bv = s->b_el[i] * v[i * ni + s->i_vm];
            if (limited) {
                double lo = nmax(bv - s->f_i[i], -s->f_max[i]), hi = nmin(bv + s->f_i[i], s->f_max[i]);
                u[i] = nmin(nmax(u[i], lo), hi);            /* numpy.clip */
            }
            cur[i] = (u[i] - bv) / s->fpa[i];
        }
        if (limited && s->has_cond) {
            memcpy(s->target, u, (size_t)n * sizeof(double));
            condition(s, s->cmd, k_loop);
        }
    } else {
        memcpy(s->cmd, u, (size_t)n * sizeof(double));
        for (i = 0; i < n; ++i) {
            double vm = v[i * ni + s->i_vm], cmd = s->cmd[i];
            if (s->vmode[i]) {
                double bv = s->b_el[i] * vm;
                double lo = pmax(bv - s->f_i[i], -s->f_max[i]), hi = pmin(bv + s->f_i[i], s->f_max[i]);
                if (!(lo <= cmd && cmd <= hi)) u[i] = pmin(pmax(cmd, lo), hi);
                s->target[i] = u[i];
                cur[i] = (u[i] - bv) / s->fpa[i];
                if (s->wlag[i]) {                           /* the winding's L / R: the sample's mean current */
                    double i_ss = cur[i], i0 = s->i_end[i];
                    cur[i] = i_ss + (i0 - i_ss) * s->wl_b[i];
                    s->i_end[i] = i_ss + (i0 - i_ss) * s->wl_a[i];
                    u[i] = bv + cur[i] * s->fpa[i];
                }
            } else {
                double dem = pmin(pmax(cmd / s->fpa[i], -s->i_max[i]), s->i_max[i]), emf, ij, i_lo, i_hi, t_lo, t_hi;
                ij = s->i_prev[i] + s->lag[i] * (dem - s->i_prev[i]);
                emf = s->ke_c[i] * vm;
                i_lo = (-s->U[i] - emf) / s->R[i];
                i_hi = (s->U[i] - emf) / s->R[i];
                ij = pmin(pmax(ij, i_lo), i_hi);
                cur[i] = ij;
                u[i] = ij * s->fpa[i];
                t_lo = pmax(pmax(-s->i_max[i], i_lo) * s->fpa[i], -s->f_max[i]);
                t_hi = pmin(pmin(s->i_max[i], i_hi) * s->fpa[i], s->f_max[i]);
                s->target[i] = (t_lo <= cmd && cmd <= t_hi) ? cmd : pmin(pmax(cmd, t_lo), t_hi);
            }
        }
        for (i = 0; i < n; ++i) {
            s->lim[i] = s->target[i] != s->cmd[i] ? 1.0 : 0.0;  /* a static limit, not the lag or an ulp */
            limited |= s->lim[i] != 0.0;
        }
        if (limited && s->has_cond) condition(s, s->cmd, k_loop);
    }
    if (s->log_s != NULL && k_loop < s->n_log_s) {          /* a group inner's states (state_vector) */
        const sl_group *g = (const sl_group *)s->inner_ctx;
        for (i = 0; i < g->n; ++i) {
            double *dst = s->log_s + (k_loop * n + g->idx[i]) * s->ns_log;
            for (c = 0; c < s->ns_log; ++c) dst[c] = c < g->nx ? g->z[i * g->nx + c] : 0.0;
        }
    }
    if (s->powered && s->has_fc)
        for (i = 0; i < n; ++i) u[i] -= s->f_c[i] * nsign(v[i * ni + s->i_vm]);
    if (logged) {
        memcpy(s->i_prev, cur, (size_t)n * sizeof(double));
        for (i = 0; i < n; ++i) s->log_v[k * n + i] = v[i * ni + s->i_vm];
        if (limited) memcpy(s->log_lim + k * n, s->lim, (size_t)n * sizeof(double));
    }
    s->k = k + 1;
}
"""


def _inner_update(inner: Controller, n: int) -> tuple[NativeUpdate, Any] | str:
    """``(NativeUpdate, group struct or None)`` of the inner controller, or a one-line reason why not."""
    fields = linear_group_fields(inner, np.arange(n))
    if fields is None:
        upd = inner.native_update()
        if isinstance(upd, NativeUpdate):
            return upd, None
        return upd or f"the drive's inner controller {type(inner).__name__} has no native law"
    keep: list = []
    group = GROUP.make(keep, **fields)
    keep.append(group)
    return NativeUpdate({}, "seasim_drive_group", lambda lib: ctypes.addressof(group), keep=keep), group


def drive_update(dc: Any) -> NativeUpdate | str:
    """``dc`` (a :class:`~seasim.controllers.drive.DriveController` whose ``update`` is its own) as a :class:`NativeUpdate`, or a one-line
    reason why not."""
    if dc.inner.can_trip:
        return (
            f"the drive's inner controller {type(dc.inner).__name__} can trip (safe torque off), "
            f"which the native drive does not follow"
        )
    got = _inner_update(dc.inner, dc.n)
    if isinstance(got, str):
        return got
    inner, group = got
    n = dc.n
    keep: list = [inner]
    i_prev = np.array(dc.i, float)
    vals = dict(
        n=n,
        ni=len(dc.inputs),
        n_inner=dc.n_inner,
        i_vm=dc.i_vm,
        vin=dc.v_inner,
        powered=int(dc.powered),
        all_voltage=int(dc.all_voltage),
        has_fc=int(bool(dc.f_c.any())),
        vmode=dc.voltage_mode.astype(np.int64),
        term=np.array([TERMINALS.index(t) for t in dc.term], np.int64),
        fpa=dc.fpa,
        b_el=dc.b_el,
        f_max=dc.f_max,
        f_i=dc.f_i,
        f_c=dc.f_c,
        U=dc.U,
        R=dc.R,
        ke_c=dc.ke_c,
        i_max=dc.i_max,
        lag=dc.lag,
        i_prev=i_prev,
        cmd=np.zeros(n),
        lim=np.zeros(n),
        n_log=dc.n_log,
        log_i=dc.log_i,
        log_v=dc.log_v,
        log_lim=dc.log_lim,
        k=dc.k,
        target=dc._target,
        wlag=dc.winding_lag.astype(np.int64),
        wl_a=dc.wl_a,
        wl_b=dc.wl_b,
        i_end=dc.i_end,
    )
    cond = dc.cond
    if cond is not None:
        vals.update(
            has_cond=1,
            c_adr=cond.addresses(),
            c_m=cond.m,
            c_mmax=cond.g.shape[1],
            c_g=cond.g,
            c_a=cond.a,
            delta=cond.delta,
        )
        keep.append(cond)
    ctx = DRIVE.make(keep, **vals)
    keep.append(ctx)

    def make_ctx(lib: ctypes.CDLL) -> int:
        ctx.inner_ctx = inner.make_ctx(lib)
        ctx.inner_fn = ctypes.cast(getattr(lib, inner.symbol), ctypes.c_void_p).value
        return ctypes.addressof(ctx)

    def push() -> None:
        inner.push()
        ctx.k = dc.k
        i_prev[:] = dc.i
        ctx.powered = int(dc.powered)

    def pull() -> None:
        inner.pull()
        dc.k = int(ctx.k)
        dc.i = dc.log_i[dc.k - 1] if 0 < dc.k <= dc.n_log else i_prev.copy()

    log_states = inner.log_states
    if group is None and cond is not None and log_states is not None:
        inner_log = log_states

        def log_states(log_x: np.ndarray) -> None:
            """The inner's state log, and the same table for the rows the conditioning rewrites."""
            inner_log(log_x)
            keep.append(log_x)
            ctx.c_log = log_x.ctypes.data if log_x.size else None
            ctx.n_c_log, ctx.ns_c_log = log_x.shape[0], log_x.shape[2]

    if group is not None:

        def log_states(log_x: np.ndarray) -> None:
            """Record the group's states into the loop's ``log_x`` (n_log, n, n_states), as ``state_vector``."""
            if not (log_x.dtype == np.float64 and log_x.flags.c_contiguous and log_x.ndim == 3):
                raise TypeError("log_x: a C-contiguous (n_log, n, n_states) float64 array")
            keep.append(log_x)
            ctx.log_s = log_x.ctypes.data if log_x.size else None
            ctx.n_log_s, ctx.ns_log = log_x.shape[0], log_x.shape[2]

    sources = {**inner.sources, "seasim_drive.c": SOURCE.replace("@DRIVE@", DRIVE.c_typedef())}
    return NativeUpdate(sources, "seasim_drive_update", make_ctx, push, pull, keep, log_states)
