"""The C source of the native control loop: :class:`seasim.runtime.ControlLoop`'s callback, in C.

:data:`LOOP` and :data:`GROUP` are the structs (one field list for C and ctypes, see
:mod:`.cstruct`); :func:`sources` returns the files to compile. The callback ``seasim_ctrl_cb``
reproduces the Python callback step for step: the sample test on ``d->time`` (one update per
sample instant, the skipped RK4 last stage, no update from a renderer's extra ``mj_forward``),
the fused linear step ``[u_k; x_k+1] = M_f [x_k; window_k; r_k]`` written into the same log
table, the anti-windup correction, the clip to +-F_max, the one-sample delay and the zero-order
hold (``d->ctrl`` is written only at sample instants), and the disturbance. A non-fused
controller is an ``update`` function supplied by a higher layer (e.g. the exo cascade,
:mod:`seasim.exo.control.native`), which may use ``sl_group_update``: a block of SEAs running one
linear law (with the PID's back-calculation) or a Hanus-conditioned law.
"""

from __future__ import annotations

from .cstruct import Struct

__all__ = ["LOOP", "GROUP", "HEADER", "sources"]

GROUP = Struct(
    "sl_group",
    [
        ("kind", "i8", "0: linear z -> M z (block diagonal), 1: Hanus-conditioned error law"),
        ("n", "i8", "SEAs in the group"),
        ("nx", "i8", "states per SEA"),
        ("ni", "i8", "inputs per SEA"),
        ("idx", "pi8", "n: the SEA (row of the caller's inputs/outputs) of each group row"),
        ("M", "pf8", "linear: (n nx + n) x n (nx + ni), rows [x'; u]; Hanus: (nx + 1) x nx = [A^T; b^T]"),
        ("z", "wf8", "linear: [x (n nx); v (n ni)]; Hanus: n x (nx + 1) = [x | e_applied]"),
        ("w", "wf8", "scratch: linear n nx + n; Hanus n nx"),
        ("vin", "wf8", "n x ni: the group's inputs (linear: the tail of z)"),
        ("c_ext", "pf8", "Hanus: [c, 0] (nx + 1)"),
        ("d", "f8", "Hanus: feedthrough d of the error"),
        ("u_max", "pf8", "n: command limits, N (Hanus clip; back-calculation)"),
        ("limit", "f8", "min(u_max): commands within +-limit need no correction"),
        ("has_aw", "i8", "linear: 1 = back-calculation on the states offset + stride i"),
        ("aw_gain", "f8", "back-calculation gain dt / t_t"),
        ("aw_stride", "i8", "states per SEA"),
        ("aw_offset", "i8", "index of the integrator in each SEA's states"),
        ("out", "wf8", "n: the group's commands (scratch)"),
        ("cx", "wf8", "Hanus: n scratch (c x)"),
    ],
)

LOOP = Struct(
    "sl_loop",
    [
        ("data", "ptr", "the MjData this loop serves (others are ignored)"),
        ("next", "f8", "next sample instant - tol, s"),
        ("t0", "f8", "time of sample 0, s"),
        ("tol", "f8", "sample-instant tolerance, s"),
        ("period", "f8", "control period, s"),
        ("k", "i8", "next sample"),
        ("updates", "i8", "updates since reset"),
        ("armed", "i8", "RK4 last stage seen"),
        ("rk4", "i8", "integrator is RK4"),
        ("delay", "i8", "computation delay, samples (0 or 1)"),
        ("n", "i8", "SEAs"),
        ("sens_lo", "i8", "first sensordata index of the window"),
        ("ns", "i8", "window length"),
        ("nxz", "i8", "fused state length"),
        ("nr", "i8", "fused reference length"),
        ("L", "i8", "log row length"),
        ("n_log", "i8", "logged samples"),
        ("table", "wf8", "(n_log + 1) x L log [x | window | r | u]"),
        ("log_t", "wf8", "n_log sample times, s"),
        ("scratch", "wf8", "2 x L rows past the log"),
        ("fused", "i8", "1: M_f, 0: update()"),
        ("M_f", "pf8", "(n + nxz) x (nxz + ns + nr), rows [u; x']"),
        ("core_limit", "f8", "fused: |u| beyond it runs the anti-windup"),
        ("has_aw", "i8", "fused: back-calculation x'[offset + stride i] += gain (clip(u_i) - u_i)"),
        ("aw_gain", "f8", "back-calculation gain"),
        ("aw_stride", "i8", "states per SEA"),
        ("aw_offset", "i8", "integrator index"),
        ("aw_umax", "pf8", "n: anti-windup limits, N"),
        ("ref_part", "pf8", "n_ref_rows x (n ni): reference part of the inputs"),
        ("n_ref_rows", "i8", "rows"),
        ("ni", "i8", "inputs per SEA (update path)"),
        ("g_col", "pi8", "n ni: window column of each input (-1: none)"),
        ("g_gain", "pf8", "n ni: gain of each input"),
        ("uses_refs", "i8", "inputs include references"),
        ("v", "wf8", "n x ni inputs handed to update"),
        (
            "update",
            ("fn", "void (*%s)(void *ctx, mjData *d, int64_t k, const double *v, double *u)"),
            "the controller (update path)",
        ),
        ("ctx", "ptr", "its state"),
        ("f_max", "pf8", "n motor limits, N"),
        ("limit", "f8", "min(f_max)"),
        ("motor_ids", "pi8", "n actuator ids"),
        ("dist_ids", "pi8", "n disturbance actuator ids"),
        ("w_table", "pf8", "n_w_rows x n disturbance, N"),
        ("n_w_rows", "i8", "rows"),
        ("has_w", "i8", "given"),
        ("prev", "wf8", "n: the previous sample's saturated command (what the delay applies)"),
        ("sat", "wf8", "n scratch"),
        ("u_scr", "wf8", "2 x n scratch past the log"),
        ("w_scr", "wf8", "ns scratch"),
        ("o_scr", "wf8", "n + nxz scratch"),
    ],
)

HEADER = r"""
#ifndef SEASIM_LOOP_H
#define SEASIM_LOOP_H
#include <stdint.h>
#include <mujoco/mujoco.h>

@GROUP@

@LOOP@

void sl_group_update(sl_group *g, const double *v_all, double *u_all);
void sl_mv(const double *A, int64_t rows, int64_t cols, const double *x, double *out);
#endif
"""

CORE = r"""
#include <math.h>
#include <string.h>
#include "seasim_loop.h"

static sl_loop *active = NULL;

void seasim_set_active(sl_loop *loop) { active = loop; }

/* the MuJoCo header version this library was compiled against (mjData's layout): the loader
   refuses a library whose version is not the running MuJoCo's */
int seasim_mujoco_header_version(void) { return mjVERSION_HEADER; }

/* numpy's own BLAS (set by seasim_set_blas), called as numpy.dot calls it, so that every sum is
   evaluated in the same order as on the Python path; NULL: plain loops (ulp-level differences) */
typedef void (*sl_gemv_t)(int, int, int64_t, int64_t, double, const double *, int64_t, const double *, int64_t,
                          double, double *, int64_t);
typedef double (*sl_dot_t)(int64_t, const double *, int64_t, const double *, int64_t);
typedef void (*sl_gemm_t)(int, int, int, int64_t, int64_t, int64_t, double, const double *, int64_t,
                          const double *, int64_t, double, double *, int64_t);
static sl_gemv_t gemv_fn = NULL;
static sl_dot_t dot_fn = NULL;
static sl_gemm_t gemm_fn = NULL;
enum { ROW_MAJOR = 101, NO_TRANS = 111, TRANS = 112 };

void seasim_set_blas(sl_gemv_t gemv, sl_dot_t dot, sl_gemm_t gemm)
{
    gemv_fn = gemv;
    dot_fn = dot;
    gemm_fn = gemm;
}

static double clip(double u, double lim) { return u > lim ? lim : (u < -lim ? -lim : u); }

/* out = A x, A row-major rows x cols: numpy.dot's dispatch (matrix: gemv; one row: dot) */
void sl_mv(const double *A, int64_t rows, int64_t cols, const double *x, double *out)
{
    int64_t i, j;
    if (gemv_fn != NULL && rows > 1 && cols > 1) {
        gemv_fn(ROW_MAJOR, NO_TRANS, rows, cols, 1.0, A, cols, x, 1, 0.0, out, 1);
        return;
    }
    if (dot_fn != NULL && rows == 1 && cols > 1) {
        out[0] = dot_fn(cols, A, 1, x, 1);
        return;
    }
    for (i = 0; i < rows; ++i) {
        double acc = 0.0;
        const double *m = A + i * cols;
        for (j = 0; j < cols; ++j) acc += m[j] * x[j];
        out[i] = acc;
    }
}

/* out (r x c) = Z (r x k) B (k x c), row-major: numpy.dot's dispatch (gemm; one row: gemv T) */
static void sl_mm(const double *Z, int64_t r, int64_t k, const double *B, int64_t c, double *out)
{
    int64_t i, j, l;
    if (gemm_fn != NULL && r > 1 && c > 1 && k > 1) {
        gemm_fn(ROW_MAJOR, NO_TRANS, NO_TRANS, r, c, k, 1.0, Z, k, B, c, 0.0, out, c);
        return;
    }
    if (gemv_fn != NULL && r == 1 && c > 1 && k > 1) {
        gemv_fn(ROW_MAJOR, TRANS, k, c, 1.0, B, c, Z, 1, 0.0, out, 1);
        return;
    }
    for (i = 0; i < r; ++i)
        for (j = 0; j < c; ++j) {
            double acc = 0.0;
            for (l = 0; l < k; ++l) acc += Z[i * k + l] * B[l * c + j];
            out[i * c + j] = acc;
        }
}

void sl_group_update(sl_group *g, const double *v_all, double *u_all)
{
    int64_t n = g->n, nx = g->nx, ni = g->ni, i, c;
    for (i = 0; i < n; ++i)
        for (c = 0; c < ni; ++c)
            g->vin[i * ni + c] = v_all[g->idx[i] * ni + c];
    if (g->kind == 0) {                      /* w = M z; x = w_x; u = w_u (LinearController, PID) */
        double hi = -INFINITY, lo = INFINITY;
        sl_mv(g->M, n * nx + n, n * (nx + ni), g->z, g->w);
        memcpy(g->z, g->w, (size_t)(n * nx) * sizeof(double));
        for (i = 0; i < n; ++i) {
            double u = g->w[n * nx + i];
            g->out[i] = u;
            hi = u > hi ? u : hi;
            lo = u < lo ? u : lo;
        }
        if (g->has_aw && (hi > g->limit || lo < -g->limit))
            for (i = 0; i < n; ++i) {
                double s = (clip(g->out[i], g->u_max[i]) - g->out[i]) * g->aw_gain;
                g->z[i * g->aw_stride + g->aw_offset] += s;
            }
    } else {                                 /* Hanus: u = c x + d e, clip, x+ = A x + b (u_s - c x) / d */
        int64_t w1 = nx + 1;
        sl_mv(g->z, n, w1, g->c_ext, g->cx);
        for (i = 0; i < n; ++i) {
            double u = (g->vin[i * 2] - g->vin[i * 2 + 1]) * g->d;
            u += g->cx[i];
            u = u < g->u_max[i] ? u : g->u_max[i];
            u = u > -g->u_max[i] ? u : -g->u_max[i];
            g->out[i] = u;
            g->z[i * w1 + nx] = (u - g->cx[i]) / g->d;       /* the error that gives the applied command */
        }
        sl_mm(g->z, n, w1, g->M, nx, g->w);
        for (i = 0; i < n; ++i) memcpy(g->z + i * w1, g->w + i * nx, (size_t)nx * sizeof(double));
    }
    for (i = 0; i < n; ++i) u_all[g->idx[i]] = g->out[i];
}

void seasim_ctrl_cb(const mjModel *m, mjData *d)
{
    sl_loop *L = active;
    double t, *u, *sat;
    int64_t k, n, i, nxz, ns, nr, Lr;
    double hi = -INFINITY, lo = INFINITY;
    (void)m;
    if (L == NULL || (void *)d != L->data) return;
    t = d->time;
    if (t < L->next) return;                          /* between sample instants */
    k = L->k;
    if (t > L->next + 2 * L->tol) {                   /* not the expected instant: which one, if any? */
        double x = (t - L->t0) / L->period;
        k = (int64_t)(x + 0.5);
        if (fabs(x - (double)k) * L->period > L->tol || k < L->k) return;
    }
    if (L->rk4 && k && !L->armed) { L->armed = 1; return; }   /* RK4's last stage: skip */
    L->armed = 0;
    n = L->n; nxz = L->nxz; ns = L->ns; nr = L->nr; Lr = L->L;
    if (L->fused) {
        double *xn;
        if (k < L->n_log) {
            double *row = L->table + k * Lr;
            memcpy(row + nxz, d->sensordata + L->sens_lo, (size_t)ns * sizeof(double));
            sl_mv(L->M_f, n + nxz, nxz + ns + nr, row, row + Lr - n);   /* [u_k | x_k+1] */
            u = row + Lr - n;
            xn = row + Lr;
            L->log_t[k] = t;
        } else {                                      /* past the log: two scratch rows */
            double *row = L->scratch + (k & 1) * Lr, *nxt = L->scratch + ((k + 1) & 1) * Lr;
            if (k == L->n_log) memcpy(row, L->table + L->n_log * Lr, (size_t)nxz * sizeof(double));
            memcpy(row + nxz, d->sensordata + L->sens_lo, (size_t)ns * sizeof(double));
            if (nr) memcpy(row + nxz + ns, L->ref_part + (k < L->n_ref_rows ? k : L->n_ref_rows - 1) * nr,
                           (size_t)nr * sizeof(double));
            sl_mv(L->M_f, n + nxz, nxz + ns + nr, row, L->o_scr);
            u = row + Lr - n;
            memcpy(u, L->o_scr, (size_t)n * sizeof(double));
            memcpy(nxt, L->o_scr + n, (size_t)nxz * sizeof(double));
            xn = nxt;
        }
        for (i = 0; i < n; ++i) { hi = u[i] > hi ? u[i] : hi; lo = u[i] < lo ? u[i] : lo; }
        if (L->has_aw && (hi > L->core_limit || lo < -L->core_limit))
            for (i = 0; i < n; ++i) {
                double s = (clip(u[i], L->aw_umax[i]) - u[i]) * L->aw_gain;
                xn[i * L->aw_stride + L->aw_offset] += s;
            }
    } else {
        double *w_row;
        int64_t ni = L->ni, r;
        if (k < L->n_log) {
            w_row = L->table + k * Lr;
            u = w_row + Lr - n;
            L->log_t[k] = t;
        } else {
            w_row = L->w_scr;
            u = L->u_scr + (k & 1) * n;
        }
        memcpy(w_row, d->sensordata + L->sens_lo, (size_t)ns * sizeof(double));
        for (r = 0; r < n * ni; ++r) {
            L->v[r] = L->g_col[r] >= 0 ? L->g_gain[r] * w_row[L->g_col[r]] : 0.0;
            if (L->uses_refs) L->v[r] += L->ref_part[(k < L->n_ref_rows ? k : L->n_ref_rows - 1) * n * ni + r];
        }
        L->update(L->ctx, d, k, L->v, u);
        for (i = 0; i < n; ++i) { hi = u[i] > hi ? u[i] : hi; lo = u[i] < lo ? u[i] : lo; }
    }
    if (hi > L->limit || lo < -L->limit) {
        sat = L->sat;
        for (i = 0; i < n; ++i) sat[i] = clip(u[i], L->f_max[i]);
    } else {
        sat = u;
    }
    for (i = 0; i < n; ++i) d->ctrl[L->motor_ids[i]] = L->delay ? L->prev[i] : sat[i];
    memcpy(L->prev, sat, (size_t)n * sizeof(double));
    if (L->has_w || !k) {
        const double *w = L->w_table + (k < L->n_w_rows ? k : L->n_w_rows - 1) * n;
        for (i = 0; i < n; ++i) d->ctrl[L->dist_ids[i]] = w[i];
    }
    L->next = L->t0 + (double)(k + 1) * L->period - L->tol;
    L->k = k + 1;
    L->updates += 1;
}
"""


def header() -> str:
    """``seasim_loop.h``: the structs and ``sl_group_update`` (for the update functions of higher layers)."""
    return HEADER.replace("@GROUP@", GROUP.c_typedef()).replace("@LOOP@", LOOP.c_typedef())


def sources(extra: dict | None = None) -> dict:
    """The files of one native loop library: the core, its header and ``extra`` (``{name: C text}``)."""
    return {"seasim_loop.h": header(), "seasim_loop.c": CORE, **(extra or {})}
