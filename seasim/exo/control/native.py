"""The exo's cascade as C for the native control loop (:mod:`seasim.native.callback`).

:func:`exo_update` turns an :class:`~seasim.exo.control.cascade.ExoController` into a
:class:`~seasim.native.callback.NativeUpdate`: the C function ``seasim_exo_update`` does, per
sample and in the same order and arithmetic as :meth:`ExoController.update`, the world's step
(:class:`~seasim.exo.control.world.HumanDriver`'s servo references or the
:class:`~seasim.exo.control.world.JointDisturbance` torque r(q) w), the joint encoders, the joint
impedance ``tau = K (q_ref - q) + B (qd_ref - qd) + tau_ff``, the moment arm r(q) in closed form,
``F_ref = clip(tau / r, +-F_max)``, the mode (impedance, zero_force, unpowered, sea_impedance),
the inner force loops (PID with back-calculation, H-infinity with or without Hanus conditioning,
one group per distinct SEA) and the logs. It works on the Python objects' own arrays (states,
logs), so after a run the objects hold what the Python path would have left there.

Returns a one-line reason instead when something is not covered (another world object, an
inner controller of another type, a subclass that redefines ``update``): the loop then runs on
the Python path.
"""

from __future__ import annotations

import ctypes

import numpy as np

from ...controllers.native import linear_group_fields
from ...native.callback import NativeUpdate
from ...native.cstruct import Struct
from ...native.loop_source import GROUP
from .loops import ConditionedForceLoop, GroupedController

__all__ = ["EXO", "exo_update", "group_fields"]

EXO = Struct(
    "sl_exo",
    [
        ("mode", "i8", "0 impedance, 1 zero_force, 2 unpowered, 3 sea_impedance"),
        ("n", "i8", "SEAs"),
        ("q_adr", "pi8", "n: sensordata of the joint encoders"),
        ("qd_adr", "pi8", "n: of the tachometers"),
        ("K", "pf8", "n: joint stiffness, N m/rad"),
        ("B", "pf8", "n: joint damping, N m s/rad"),
        ("f_max", "pf8", "n: force reference limit, N"),
        ("q_ref", "pf8", "rows x n, rad"),
        ("n_q_ref", "i8", "rows"),
        ("qd_ref", "pf8", "rows x n, rad/s"),
        ("n_qd_ref", "i8", "rows"),
        ("tau_ff", "pf8", "rows x n, N m"),
        ("n_tau_ff", "i8", "rows"),
        ("x_ref", "pf8", "rows x n, m (sea_impedance)"),
        ("n_x_ref", "i8", "rows"),
        ("c13", "pf8", "n: c1 - c3, m^2"),
        ("c2", "pf8", "n, m^2"),
        ("c3", "pf8", "n, m^2"),
        ("s", "pf8", "n, m^2"),
        ("q", "wf8", "n, rad"),
        ("qd", "wf8", "n, rad/s"),
        ("tau", "wf8", "n, N m"),
        ("F", "wf8", "n: F_ref, N"),
        ("r", "wf8", "n: moment arm, m/rad"),
        ("Lq", "wf8", "n: actuator length, m"),
        ("iv", "wf8", "n x ni: the inner loop's inputs"),
        ("ni", "i8", "inner inputs per SEA"),
        ("groups", "ptr", "n_groups sl_group"),
        ("n_groups", "i8", "groups"),
        ("n_log", "i8", "logged samples"),
        ("log_q", "wf8", "n_log x n"),
        ("log_qd", "wf8", "n_log x n"),
        ("log_tau", "wf8", "n_log x n"),
        ("log_F", "wf8", "n_log x n"),
        ("n_lsens", "i8", "logged sensors"),
        ("x_adr", "pi8", "their sensordata"),
        ("log_x", "wf8", "n_log x n_lsens"),
        ("k", "i8", "updates since reset"),
        ("world", "i8", "0 none, 1 HumanDriver, 2 JointDisturbance"),
        ("h_n", "i8", "human servos"),
        ("h_ids", "pi8", "their actuators"),
        ("h_q_ref", "pf8", "rows x h_n, rad (NULL: relaxed)"),
        ("h_rows", "i8", "rows"),
        ("j_n", "i8", "disturbed joints"),
        ("j_sea", "pi8", "their SEA"),
        ("j_dofs", "pi8", "their dof"),
        ("j_w", "pf8", "rows x j_n, N"),
        ("j_rows", "i8", "rows"),
        ("j_q", "wf8", "n scratch"),
        ("j_r", "wf8", "n scratch"),
        ("j_tau", "wf8", "j_n: the torques applied, N m"),
        ("log_s", "wf8", "n_log_s x n x ns_log: the inner loops' states per sample (NULL: not logged)"),
        ("n_log_s", "i8", "rows of log_s"),
        ("ns_log", "i8", "states per SEA in log_s"),
    ],
)

SOURCE = r"""
#include <math.h>
#include <string.h>
#include "seasim_loop.h"

@EXO@

#define ROW(tab, rows, k, n) ((tab) + ((k) < (rows) ? (k) : (rows) - 1) * (n))

static double vmin(double a, double b) { return a != a ? a : (a < b ? a : b); }   /* numpy.minimum */
static double vmax(double a, double b) { return a != a ? a : (a > b ? a : b); }   /* numpy.maximum */

void seasim_exo_update(void *ctx, mjData *d, int64_t k_loop, const double *v, double *u)
{
    sl_exo *e = (sl_exo *)ctx;
    int64_t n = e->n, ni = e->ni, k = e->k, i, g;
    const double *row;
    sl_group *groups = (sl_group *)e->groups;
    if (e->world == 1 && e->h_q_ref != NULL) {             /* HumanDriver.update(k) */
        row = ROW(e->h_q_ref, e->h_rows, k, e->h_n);
        for (i = 0; i < e->h_n; ++i) d->ctrl[e->h_ids[i]] = row[i];
    } else if (e->world == 2) {                             /* JointDisturbance.update(k): MomentArm.r_into */
        for (i = 0; i < n; ++i) {
            double q = d->sensordata[e->q_adr[i]], w1 = cos(q), w2 = sin(q), out;
            out = e->c13[i] * w1;
            out += e->c3[i];
            w1 = e->c2[i] * w2;
            out += w1;
            out *= -2.0;
            out += e->s[i];
            out = sqrt(out);
            w2 = e->c13[i] * w2;
            w1 = cos(q);
            w1 *= e->c2[i];
            w2 -= w1;
            e->j_q[i] = q;
            e->j_r[i] = w2 / out;
        }
        row = ROW(e->j_w, e->j_rows, k, e->j_n);
        for (i = 0; i < e->j_n; ++i) {
            e->j_tau[i] = e->j_r[e->j_sea[i]] * row[i];
            d->qfrc_applied[e->j_dofs[i]] = e->j_tau[i];
        }
    }
    for (i = 0; i < n; ++i) {
        e->q[i] = d->sensordata[e->q_adr[i]];
        e->qd[i] = d->sensordata[e->qd_adr[i]];
    }
    if (e->mode == 0) {                                     /* joint impedance -> r(q) -> F_ref */
        const double *qr = ROW(e->q_ref, e->n_q_ref, k, n), *qdr = ROW(e->qd_ref, e->n_qd_ref, k, n);
        const double *ff = ROW(e->tau_ff, e->n_tau_ff, k, n);
        for (i = 0; i < n; ++i) {
            double tau = qr[i] - e->q[i], w1 = qdr[i] - e->qd[i], c = cos(e->q[i]), sn = sin(e->q[i]), L, r, F;
            tau *= e->K[i];
            w1 *= e->B[i];
            tau += w1;
            tau += ff[i];
            L = e->c13[i] * c;
            r = e->c2[i] * sn;
            L += r;
            L += e->c3[i];
            L *= -2.0;
            L += e->s[i];
            L = sqrt(L);
            r = e->c13[i] * sn;
            c *= e->c2[i];
            r -= c;
            r /= L;
            F = tau / r;
            F = vmin(F, e->f_max[i]);
            F = vmax(F, -e->f_max[i]);
            e->tau[i] = tau;
            e->Lq[i] = L;
            e->r[i] = r;
            e->F[i] = F;
        }
    } else {
        for (i = 0; i < n; ++i) e->tau[i] = e->F[i] = 0.0;
    }
    if (e->mode == 2) {
        for (i = 0; i < n; ++i) u[i] = 0.0;                 /* unpowered: the motors are off */
    } else {
        if (e->mode == 3) {
            const double *xr = ROW(e->x_ref, e->n_x_ref, k, n);
            for (i = 0; i < n; ++i) {
                e->iv[i * ni] = xr[i];
                e->iv[i * ni + 1] = v[i * 2 + 1];
                e->iv[i * ni + ni - 1] = v[i * 2];
            }
        } else {
            for (i = 0; i < n; ++i) {
                e->iv[i * ni] = e->F[i];
                e->iv[i * ni + ni - 1] = v[i];
            }
        }
        for (g = 0; g < e->n_groups; ++g) sl_group_update(&groups[g], e->iv, u);
    }
    if (e->log_s != NULL && k_loop < e->n_log_s) {          /* the loop's state log (state_vector) */
        for (g = 0; g < e->n_groups; ++g) {
            const sl_group *gr = &groups[g];
            int64_t j, c, stride = gr->kind == 0 ? gr->nx : gr->nx + 1;
            for (j = 0; j < gr->n; ++j) {
                double *dst = e->log_s + (k_loop * n + gr->idx[j]) * e->ns_log;
                for (c = 0; c < e->ns_log; ++c) dst[c] = c < gr->nx ? gr->z[j * stride + c] : 0.0;
            }
        }
    }
    if (k < e->n_log) {
        memcpy(e->log_q + k * n, e->q, (size_t)n * sizeof(double));
        memcpy(e->log_qd + k * n, e->qd, (size_t)n * sizeof(double));
        memcpy(e->log_tau + k * n, e->tau, (size_t)n * sizeof(double));
        memcpy(e->log_F + k * n, e->F, (size_t)n * sizeof(double));
        for (i = 0; i < e->n_lsens; ++i) e->log_x[k * e->n_lsens + i] = d->sensordata[e->x_adr[i]];
    }
    e->k = k + 1;
}
"""


def group_fields(c, idx, out: np.ndarray | None = None):
    """The :data:`~seasim.native.loop_source.GROUP` fields of one inner controller, or None if not covered."""
    if type(c) is ConditionedForceLoop:
        return dict(
            n=len(idx),
            idx=np.asarray(idx, np.int64),
            kind=1,
            nx=c.nx,
            ni=2,
            M=c._M,
            z=c.z,
            w=c._x2,
            vin=c.v,
            c_ext=c._c_ext,
            d=c.d,
            u_max=c.f_max,
            cx=c._cx,
            out=c._u,
        )
    return linear_group_fields(c, idx, out)


def exo_update(ctrl, world_kind: str | None, mode: int):
    """``ctrl`` (an ExoController whose ``update`` is its own) as a :class:`NativeUpdate`, or a one-line
    reason why not; ``world_kind`` is ``None``, ``"human"`` (HumanDriver) or ``"disturbance"``
    (JointDisturbance), ``mode`` the index of ``ctrl.mode`` in :data:`~seasim.exo.control.cascade.MODES`."""
    inner = ctrl.inner
    parts = (
        [(c, idx, o) for c, idx, o, _ in inner.parts]
        if type(inner) is GroupedController
        else [(inner, np.arange(ctrl.n), None)]
    )
    if type(inner) is GroupedController and ctrl._iv is not inner.v:
        return "the grouped inner loop does not read the exo's input array"
    groups = []
    for c, idx, o in parts:
        f = group_fields(c, idx, o)
        if f is None:
            return f"inner force loop {type(c).__name__} has no native law"
        groups.append(f)
    world = ctrl.world
    keep: list = []
    structs = [GROUP.make(keep, **f) for f in groups]
    garr = (GROUP.ctype * len(structs))(*structs)
    keep.append(garr)
    vals = dict(
        mode=mode,
        n=ctrl.n,
        q_adr=ctrl.q_adr.astype(np.int64),
        qd_adr=ctrl.qd_adr.astype(np.int64),
        K=ctrl.K,
        B=ctrl.B,
        f_max=ctrl.f_max,
        q_ref=ctrl.q_ref,
        n_q_ref=len(ctrl.q_ref),
        qd_ref=ctrl.qd_ref,
        n_qd_ref=len(ctrl.qd_ref),
        tau_ff=ctrl.tau_ff,
        n_tau_ff=len(ctrl.tau_ff),
        c13=ctrl._c13,
        c2=ctrl._c2,
        c3=ctrl._c3,
        s=ctrl._s,
        q=ctrl.q,
        qd=ctrl.qd,
        tau=ctrl.tau,
        F=ctrl.F_ref,
        r=ctrl.r,
        Lq=ctrl._L,
        iv=ctrl._iv,
        ni=ctrl._iv.shape[1],
        groups=ctypes.addressof(garr),
        n_groups=len(structs),
        n_log=ctrl.n_log,
        log_q=ctrl.log_q,
        log_qd=ctrl.log_qd,
        log_tau=ctrl.log_tau,
        log_F=ctrl.log_F_ref,
        n_lsens=len(ctrl.log_names),
        x_adr=ctrl.x_adr.astype(np.int64),
        log_x=ctrl.log_x,
        k=ctrl.k,
    )
    if ctrl.x_ref is not None:
        vals.update(x_ref=ctrl.x_ref, n_x_ref=len(ctrl.x_ref))
    if world_kind == "human":
        vals.update(world=1, h_n=len(world.ids), h_ids=np.asarray(world.ids, np.int64))
        if world.q_ref is not None:
            vals.update(h_q_ref=world.q_ref, h_rows=len(world.q_ref))
    elif world_kind == "disturbance":
        a = world.exo.arms
        if not all(
            np.array_equal(x, y) for x, y in ((a.c13, ctrl._c13), (a.c2, ctrl._c2), (a.c3, ctrl._c3), (a.s, ctrl._s))
        ):
            return "the disturbance's moment arms differ from the controller's"
        vals.update(
            world=2,
            j_n=len(world.sea),
            j_sea=world.sea.astype(np.int64),
            j_dofs=world.dofs.astype(np.int64),
            j_w=world.w,
            j_rows=len(world.w),
            j_q=world.q,
            j_r=world.r,
            j_tau=world.tau,
        )
        if not np.array_equal(world.q_adr, ctrl.q_adr):
            return "the disturbance reads other encoders than the controller"
    ex = EXO.make(keep, **vals)
    keep.append(ex)

    def push():
        ex.k = ctrl.k

    def pull():
        ctrl.k = int(ex.k)

    def log_states(log_x: np.ndarray) -> None:
        """Record the inner loops' states into the loop's ``log_x`` (n_log, n, n_states) as ``state_vector`` does."""
        if not (log_x.dtype == np.float64 and log_x.flags.c_contiguous and log_x.ndim == 3):
            raise TypeError("log_x: a C-contiguous (n_log, n, n_states) float64 array")
        keep.append(log_x)
        ex.log_s = log_x.ctypes.data if log_x.size else None
        ex.n_log_s, ex.ns_log = log_x.shape[0], log_x.shape[2]

    return NativeUpdate(
        {"seasim_exo.c": SOURCE.replace("@EXO@", EXO.c_typedef())},
        "seasim_exo_update",
        lambda lib: ctypes.addressof(ex),
        push,
        pull,
        keep,
        log_states,
    )
