"""The controllers layer's C for the native control loop (:mod:`seasim.native.callback`).

- :func:`linear_group_fields`: a :class:`~seasim.controllers.pid.PIDController` or
  :class:`~seasim.runtime.LinearController` as an ``sl_group`` of the loop core (its ``M @ z``,
  the PID's back-calculation), over the controller's own arrays;
- :func:`faults_update`: :class:`~seasim.controllers.faults.FaultyController` around such a
  controller as a :class:`~seasim.native.callback.NativeUpdate`, the same steps in the same
  arithmetic as :meth:`FaultyController.update`: the deflection F_l / K_s, the ADC (clip to its
  range, round half to even on its step), the extra measurement delay (ring buffer), the dropout
  (the reading held), F_l back, the inner law, the weaker motor's clip. Potentiometer noise is not
  covered (its draws come from numpy's random generator): a run with noise uses the Python path.
"""

from __future__ import annotations

import ctypes
import math
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from ..native.callback import NativeUpdate
from ..native.cstruct import Struct
from ..native.loop_source import GROUP
from ..runtime import Controller, LinearController
from .pid import PIDController

__all__ = ["FAULTS", "linear_group_fields", "faults_update"]

FAULTS = Struct(
    "sl_faults",
    [
        ("n", "i8", "SEAs"),
        ("ni", "i8", "inputs per SEA"),
        ("j", "i8", "index of F_l among the inputs"),
        ("k_s", "pf8", "n: spring stiffness, N/m"),
        ("q", "f8", "ADC step, m (0: ideal)"),
        ("adc_range", "f8", "ADC range, +- m"),
        ("delay", "i8", "extra measurement delay, samples"),
        ("ring", "wf8", "(delay + 1) x n: the delay line"),
        ("held", "wf8", "n: last reading before a dropout, m"),
        ("defl", "wf8", "n: the deflection the controller sees, m"),
        ("k0", "i8", "first dropout sample (-1: none)"),
        ("k1", "i8", "first sample after the dropout"),
        ("k", "i8", "updates since reset"),
        ("f_cap", "f8", "motor force available, N (inf: as designed)"),
        ("group", "ptr", "the inner law (sl_group)"),
    ],
)

SOURCE = r"""
#include <math.h>
#include <string.h>
#include "seasim_loop.h"

@FAULTS@

void seasim_faults_update(void *ctx, mjData *d, int64_t k_loop, const double *v_in, double *u)
{
    sl_faults *f = (sl_faults *)ctx;
    int64_t n = f->n, i, k = f->k, len = f->delay + 1;
    double *v = (double *)v_in;           /* FaultyController writes the corrupted F_l into v */
    (void)d;
    (void)k_loop;
    for (i = 0; i < n; ++i) f->defl[i] = v[i * f->ni + f->j] / f->k_s[i];
    if (f->q != 0.0)
        for (i = 0; i < n; ++i) {
            double x = f->defl[i];
            x = x > -f->adc_range ? x : -f->adc_range;      /* numpy.clip: minimum(maximum(x, lo), hi) */
            x = x < f->adc_range - f->q ? x : f->adc_range - f->q;
            x /= f->q;
            x = nearbyint(x);                               /* numpy.round: half to even */
            x *= f->q;
            f->defl[i] = x;
        }
    if (f->delay) {
        memcpy(f->ring + (k % len) * n, f->defl, (size_t)n * sizeof(double));
        for (i = 0; i < n; ++i) f->defl[i] = k >= f->delay ? f->ring[((k + 1) % len) * n + i] : 0.0;
    }
    if (f->k0 <= k && k < f->k1)
        memcpy(f->defl, f->held, (size_t)n * sizeof(double));
    else
        memcpy(f->held, f->defl, (size_t)n * sizeof(double));
    for (i = 0; i < n; ++i) v[i * f->ni + f->j] = f->defl[i] * f->k_s[i];
    sl_group_update((sl_group *)f->group, v, u);
    if (!isinf(f->f_cap))
        for (i = 0; i < n; ++i) {
            double x = u[i] > -f->f_cap ? u[i] : -f->f_cap;
            u[i] = x < f->f_cap ? x : f->f_cap;
        }
    f->k = k + 1;
}
"""


def linear_group_fields(c: Controller, idx: ArrayLike, out: np.ndarray | None = None) -> dict | None:
    """The ``sl_group`` fields of a PID or linear controller serving the SEAs ``idx``, or None."""
    idx = np.asarray(idx, np.int64)
    n = len(idx)
    base = dict(n=n, idx=idx, out=np.zeros(n) if out is None else out)
    if type(c) is PIDController:
        return dict(
            base,
            kind=0,
            nx=3,
            ni=2,
            M=c.M,
            z=c.z,
            w=c._w,
            vin=c.z[3 * n :],
            u_max=c.u_max,
            limit=c._u_max_min,
            has_aw=1,
            aw_gain=c.aw,
            aw_stride=3,
            aw_offset=0,
        )
    if type(c) is LinearController:
        return dict(base, kind=0, nx=c.nx, ni=len(c.inputs), M=c.M, z=c.z, w=c.w, vin=c.z[n * c.nx :], has_aw=0)
    return None


def faults_update(fc: Any) -> NativeUpdate | str:
    """``fc`` (a FaultyController whose ``update`` is its own) as a :class:`NativeUpdate`, or a
    one-line reason why not."""
    f = fc.faults
    if f.noise_std_m:
        return "sensor noise (numpy's random draws) has no native form"
    fields = linear_group_fields(fc.inner, np.arange(fc.n))
    if fields is None:
        return f"the faulty sensor's inner controller {type(fc.inner).__name__} has no native law"
    if fc.ring.shape != (f.delay_samples + 1, fc.n) or not fc.ring.flags.c_contiguous:
        return "the delay line is not the expected array"
    keep: list = []
    group = GROUP.make(keep, **fields)
    keep.append(group)
    ctx = FAULTS.make(
        keep,
        n=fc.n,
        ni=len(fc.inputs),
        j=fc.j,
        k_s=fc.k_s,
        q=float(fc.q),
        adc_range=float(f.adc_range_m),
        delay=f.delay_samples,
        ring=fc.ring,
        held=fc.held,
        defl=fc.defl,
        k0=fc.k0,
        k1=fc.k1,
        k=fc.k,
        f_cap=float(f.f_max_N) if math.isfinite(f.f_max_N) else math.inf,
        group=ctypes.addressof(group),
    )
    keep.append(ctx)

    def push() -> None:
        ctx.k = fc.k

    def pull() -> None:
        fc.k = int(ctx.k)

    return NativeUpdate(
        {"seasim_faults.c": SOURCE.replace("@FAULTS@", FAULTS.c_typedef())},
        "seasim_faults_update",
        lambda lib: ctypes.addressof(ctx),
        push,
        pull,
        keep,
    )
